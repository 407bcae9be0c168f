exabot_add_library(exabot_sim_core
  SOURCES
    src/camera.cpp
    src/world.cpp
    src/renderer.cpp
  PUBLIC_LIBS ${OpenCV_LIBS} exabot_config
  PRIVATE_LIBS yaml-cpp)
