# Component tests: the simulator and robot_io loaded as real component libraries with a test
# controller (the DDS probe of the test kit, exabot/testkit/dds_probe.hpp) in one executor, in a
# claimed DDS domain (exabot/testkit/test_domain.hpp).
exabot_add_gtest(test_simulator_component SOURCES test_simulator_component.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 120)
add_dependencies(test_simulator_component exabot_simulator_component exabot_robot_io_component)

exabot_add_gtest(test_sim_step_schedule SOURCES test_step_schedule.cpp
  ${PROJECT_SOURCE_DIR}/components/simulator/shell/src/step_schedule.cpp TIMEOUT 30)
target_include_directories(test_sim_step_schedule PRIVATE ${PROJECT_SOURCE_DIR}/components/simulator/shell/src)
