# mission: the hybrid sequencer (thesis Ch. 7) — teach, replay, go to a place, lost handling.
exabot_add_library(exabot_mission_core
  SOURCES core/src/config.cpp core/src/types.cpp core/src/hybrid_map.cpp core/src/mission.cpp
  PUBLIC_LIBS exabot_config exabot_maps
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
exabot_add_component(exabot_mission_component
  SOURCES shell/mission_component.cpp
  LIBS exabot_mission_core exabot_maps)
