# cmd_mux: picks one velocity command source (teleop > the mission's active primitive).
exabot_add_library(exabot_cmd_mux_core SOURCES core/src/cmd_mux.cpp PUBLIC_LIBS exabot_config
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
exabot_add_component(exabot_cmd_mux_component
  SOURCES shell/cmd_mux_component.cpp
  LIBS exabot_cmd_mux_core)
