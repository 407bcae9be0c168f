# exabot_map run as a program on map directories written in a temporary folder.
find_package(nlohmann_json 3 CONFIG REQUIRED)
exabot_add_gtest(test_exabot_map SOURCES test_exabot_map.cpp LIBS exabot_testkit_core exabot_maps nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(test_exabot_map PRIVATE EXABOT_MAP="$<TARGET_FILE:exabot_map>")
add_dependencies(test_exabot_map exabot_map)
