# The simulator's DDS shell: owns simulated time (/clock, lock-step with the controller), renders
# /camera/image_raw and /sim/path_mask from the true pose of an embedded ExaBot firmware emulator
# that answers robot_io over UDP like the PC104. Cores: ../core (rendering), robot_io/sim (firmware).
exabot_add_component(exabot_simulator_component
  SOURCES src/simulator_component.cpp src/step_schedule.cpp
  LIBS exabot_sim_core exabot_robot_sim)
target_include_directories(exabot_simulator_component PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
