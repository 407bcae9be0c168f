exabot_add_gtest(test_path_follower_core
  SOURCES test_steps.cpp test_path_detector.cpp
  LIBS exabot_path_follower_core
  TIMEOUT 120)

# The component with a real participant (needs the runtime).
if(TARGET exabot_path_follower_component)
  exabot_add_gtest(test_path_follower_component SOURCES test_path_follower_component.cpp
    LIBS exabot_runtime ${OpenCV_LIBS} TIMEOUT 120)
  target_compile_definitions(test_path_follower_component PRIVATE
    EXABOT_PATH_FOLLOWER_LIB="$<TARGET_FILE:exabot_path_follower_component>")
  add_dependencies(test_path_follower_component exabot_path_follower_component)
endif()
