# exabot_mission: the operator's command line of the hybrid mission (goals, replay, stop, place
# names, status). A one-component executor of its own in this process talks to the mission over DDS.
exabot_add_executable(exabot_mission SOURCES exabot_mission_main.cpp LIBS exabot_runtime exabot_cli)
