# The DDS shells: robot_io (drives a real or simulated ExaBot) and sim_exabot (the firmware
# emulator answering on UDP or a pseudo-terminal). Cores: ../drive, ../transport, ../sim.
exabot_add_component(exabot_robot_io_component
  SOURCES src/robot_io_component.cpp
  LIBS exabot_robot_drive exabot_robot_transport)
exabot_add_component(exabot_sim_exabot_component
  SOURCES src/sim_exabot_component.cpp
  LIBS exabot_robot_sim util)
