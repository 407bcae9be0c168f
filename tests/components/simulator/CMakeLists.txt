exabot_add_gtest(test_sim_camera SOURCES test_camera.cpp
  LIBS exabot_sim_core ${OpenCV_LIBS} TIMEOUT 60)
exabot_add_gtest(test_sim_world SOURCES test_world.cpp
  LIBS exabot_sim_core ${OpenCV_LIBS} TIMEOUT 60)
exabot_add_gtest(test_sim_renderer SOURCES test_renderer.cpp
  LIBS exabot_sim_core ${OpenCV_LIBS} TIMEOUT 120)
