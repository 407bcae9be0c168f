# exabot_sim_robot: the simulated ExaBot firmware as a standalone program (UDP or pty).
# Its tests: tests/tools/exabot_sim_robot.
exabot_add_executable(exabot_sim_robot SOURCES exabot_sim_robot.cpp LIBS exabot_robot_sim exabot_cli util)
