# Path follower room (thesis Ch. 4). The middleware-free core lives in core/; the DDS
# component shell in shell/ (subscribe /camera/image_raw, publish /cmd_vel, detection, debug image).
add_subdirectory(core)
# The DDS shell: subscribes image_raw, publishes cmd_vel, ~/detection, ~/debug_image.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell/CMakeLists.txt)
  add_subdirectory(shell)
endif()
# What ~/debug_image costs per frame, with and without a subscriber (bench/bench_debug_image.cpp).
if(benchmark_FOUND AND TARGET exabot_path_follower_component AND TARGET exabot_testkit)
  exabot_add_benchmark(exabot_bench_path_follower_debug_image SOURCES bench/bench_debug_image.cpp
    LIBS exabot_testkit exabot_runtime exabot_path_follower_core benchmark::benchmark ${OpenCV_LIBS})
  target_compile_definitions(exabot_bench_path_follower_debug_image PRIVATE
    EXABOT_PATH_FOLLOWER_LIB="$<TARGET_FILE:exabot_path_follower_component>")
  add_dependencies(exabot_bench_path_follower_debug_image exabot_path_follower_component)
endif()
