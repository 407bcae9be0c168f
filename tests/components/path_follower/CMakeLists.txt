exabot_add_gtest(test_path_follower_core
  SOURCES test_steps.cpp test_path_detector.cpp test_param_table.cpp test_overlay.cpp
  LIBS exabot_path_follower_core
  TIMEOUT 120)

# Path entrances (issue 13) on frames rendered by the simulator core (park.yaml): only the test
# links exabot_sim_core, never the path_follower core.
exabot_add_gtest(test_path_entrance
  SOURCES test_path_entrance.cpp
  LIBS exabot_path_follower_core exabot_sim_core ${OpenCV_LIBS}
  TIMEOUT 120)

# The component with a real participant (needs the runtime).
if(TARGET exabot_path_follower_component)
  exabot_add_gtest(test_path_follower_component SOURCES test_path_follower_component.cpp
    LIBS exabot_testkit exabot_runtime exabot_path_follower_core exabot_sim_core ${OpenCV_LIBS} TIMEOUT 120)
  target_compile_definitions(test_path_follower_component PRIVATE
    EXABOT_PATH_FOLLOWER_LIB="$<TARGET_FILE:exabot_path_follower_component>")
  # The shell's PathModel conversion (path_model_message.hpp) is checked directly.
  target_include_directories(test_path_follower_component PRIVATE
    ${PROJECT_SOURCE_DIR}/components/path_follower/shell)
  add_dependencies(test_path_follower_component exabot_path_follower_component)
endif()

# ---- Optional CUDA Quick shift: only when components/path_follower/core/cuda built its library.
# The GPU cases skip (GTEST_SKIP with the runtime's reason) where no device is present; the
# device code is also checked on the host against the CPU oracle, which needs no GPU.
if(TARGET exabot_path_follower_cuda)
  exabot_add_gtest(test_quick_shift_cuda SOURCES test_quick_shift_cuda.cpp
    LIBS exabot_path_follower_cuda exabot_path_follower_core ${OpenCV_LIBS} TIMEOUT 120)
endif()
# ---- end of the optional CUDA block
