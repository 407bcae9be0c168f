# teleop over real Fast DDS (a claimed domain: exabot/testkit/test_domain.hpp; the probe:
# exabot/testkit/dds_probe.hpp).
exabot_add_gtest(test_teleop_component SOURCES test_teleop_component.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 60)
target_compile_definitions(test_teleop_component PRIVATE EXABOT_TELEOP_LIB="$<TARGET_FILE:exabot_teleop_component>")
add_dependencies(test_teleop_component exabot_teleop_component)
target_compile_definitions(test_teleop_component PRIVATE EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>")
target_link_libraries(test_teleop_component PRIVATE util)
add_dependencies(test_teleop_component exabot_executor)
# The core's parameter table (teach_replay's TeleopConfig), without DDS.
exabot_add_gtest(test_teleop_core SOURCES test_teleop_core.cpp LIBS exabot_testkit_core exabot_teach_replay TIMEOUT 30)
