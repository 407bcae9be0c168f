# teleop: turn-move teleoperation for teaching (keyboard and topic) over exabot_teach_replay's logic.
exabot_add_component(exabot_teleop_component
  SOURCES shell/teleop_component.cpp
  LIBS exabot_teach_replay Threads::Threads)
