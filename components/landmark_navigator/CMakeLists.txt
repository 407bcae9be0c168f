# landmark_navigator: the DDS shell of the replay step (thesis Algorithm 5) over exabot_teach_replay.
# The debug overlay (thesis Fig. 5.2 with legend and numbers): a DDS-free library of its own.
exabot_add_library(exabot_landmark_navigator_overlay
  SOURCES overlay/src/overlay.cpp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/overlay/include
  PUBLIC_LIBS exabot_teach_replay opencv_core
  PRIVATE_LIBS opencv_imgproc)
exabot_add_component(exabot_landmark_navigator_component
  SOURCES shell/landmark_navigator_component.cpp
  LIBS exabot_landmark_shell exabot_teach_replay exabot_landmark_navigator_overlay exabot_maps exabot_features exabot_image_conversion opencv_imgproc)
# What ~/debug_image adds per frame: the frame path against the overlay (bench/bench_debug_image.cpp).
if(benchmark_FOUND AND TARGET exabot_testkit)
  exabot_add_benchmark(exabot_bench_landmark_navigator_debug_image SOURCES bench/bench_debug_image.cpp
    LIBS exabot_testkit exabot_runtime exabot_landmark_navigator_overlay exabot_teach_replay exabot_maps exabot_features
         benchmark::benchmark opencv_imgcodecs opencv_imgproc)
  target_compile_definitions(exabot_bench_landmark_navigator_debug_image PRIVATE
    EXABOT_NAVIGATOR_LIB="$<TARGET_FILE:exabot_landmark_navigator_component>")
  add_dependencies(exabot_bench_landmark_navigator_debug_image exabot_landmark_navigator_component)
endif()
