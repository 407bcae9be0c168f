exabot_add_gtest(exabot_maps_test
  SOURCES test_topological_map.cpp test_map_storage.cpp test_route_planner.cpp
  LIBS exabot_maps
  TIMEOUT 60)
