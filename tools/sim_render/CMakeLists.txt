# Programs around the simulator core: render a frame to PNG, benchmark the renderer, and cut
# the world textures out of the shared photographs. Flags: tools/cli (see tools/README.md).
exabot_add_executable(exabot_sim_render
  SOURCES sim_render_main.cpp
  LIBS exabot_sim_core exabot_cli ${OpenCV_LIBS})

exabot_add_benchmark(exabot_bench_sim_render
  SOURCES bench_sim_render_main.cpp
  LIBS exabot_sim_core exabot_cli ${OpenCV_LIBS})
target_compile_definitions(exabot_bench_sim_render PRIVATE
  EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

exabot_add_executable(exabot_sim_crop_texture
  SOURCES crop_texture_main.cpp
  LIBS exabot_cli ${OpenCV_LIBS})
