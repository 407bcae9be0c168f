exabot_add_library(exabot_maps
  SOURCES src/topological_map.cpp src/landmark_file.cpp src/map_storage.cpp src/route_planner.cpp
  PRIVATE_LIBS yaml-cpp exabot_atomic_file)
