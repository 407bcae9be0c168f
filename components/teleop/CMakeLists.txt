# teleop: turn-move teleoperation for teaching (keyboard and topic) over exabot_teach_replay's logic.
exabot_add_component(exabot_teleop_component
  SOURCES src/teleop_component.cpp
  LIBS exabot_teach_replay Threads::Threads)
