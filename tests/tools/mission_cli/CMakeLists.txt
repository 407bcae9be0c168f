# exabot_mission against the real mission component (in this test's executor, a claimed domain):
# the tool runs as a child process, as the operator runs it.
exabot_add_gtest(test_exabot_mission SOURCES test_exabot_mission.cpp LIBS exabot_testkit_core exabot_runtime exabot_maps TIMEOUT 90)
target_compile_definitions(test_exabot_mission PRIVATE
  EXABOT_MISSION_TOOL="$<TARGET_FILE:exabot_mission>"
  EXABOT_MISSION_LIB="$<TARGET_FILE:exabot_mission_component>")
add_dependencies(test_exabot_mission exabot_mission exabot_mission_component)
