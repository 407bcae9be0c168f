# Component tests: the simulator and robot_io loaded as real component libraries with a test
# controller (SimProbe) in one executor. ROS_DOMAIN_ID 90..94 only.
add_library(exabot_sim_probe_component SHARED sim_probe.cpp)
target_link_libraries(exabot_sim_probe_component PUBLIC exabot_runtime)
target_include_directories(exabot_sim_probe_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(exabot_sim_probe_component PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/lib)
exabot_target_defaults(exabot_sim_probe_component)

exabot_add_gtest(test_simulator_component SOURCES test_simulator_component.cpp
  LIBS exabot_runtime exabot_sim_probe_component TIMEOUT 120)
target_compile_definitions(test_simulator_component PRIVATE
  EXABOT_SIM_PROBE_LIB="$<TARGET_FILE:exabot_sim_probe_component>")
add_dependencies(test_simulator_component exabot_simulator_component exabot_robot_io_component)

exabot_add_gtest(test_sim_step_schedule SOURCES test_step_schedule.cpp
  ${PROJECT_SOURCE_DIR}/components/simulator/component/src/step_schedule.cpp TIMEOUT 30)
target_include_directories(test_sim_step_schedule PRIVATE ${PROJECT_SOURCE_DIR}/components/simulator/component/src)
