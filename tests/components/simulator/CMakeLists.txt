exabot_add_gtest(test_sim_camera SOURCES test_camera.cpp
  LIBS exabot_testkit_core exabot_sim_core ${OpenCV_LIBS} TIMEOUT 60)
exabot_add_gtest(test_sim_world SOURCES test_world.cpp
  LIBS exabot_sim_core ${OpenCV_LIBS} TIMEOUT 60)
exabot_add_gtest(test_sim_renderer SOURCES test_renderer.cpp
  LIBS exabot_sim_core ${OpenCV_LIBS} TIMEOUT 120)
# The simulator component (lock-step time, camera, embedded ExaBot firmware) with robot_io.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell/CMakeLists.txt AND TARGET exabot_simulator_component)
  add_subdirectory(shell)
endif()
