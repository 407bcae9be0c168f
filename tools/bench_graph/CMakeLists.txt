# exabot_bench_graph: latency through the whole component graph, camera frame stamp -> the UDP
# datagram robot_io sends for it (README.md). The core (datagram <-> frame matching, the
# loopback robot) is middleware-free; the program runs the compositions beside this file.
exabot_add_library(exabot_bench_graph_core
  SOURCES src/matching.cpp src/loopback_robot.cpp
  PUBLIC_LIBS exabot_robot_drive exabot_robot_transport
  PRIVATE_LIBS exabot_bench_transport_core)
exabot_add_benchmark(exabot_bench_graph
  SOURCES src/bench_graph_main.cpp src/graph_probe.cpp src/frame_sets.cpp
  LIBS exabot_bench_graph_core exabot_cli exabot_runtime exabot_path_follower_core exabot_landmark_input_config
       exabot_teach_replay exabot_maps exabot_features exabot_image_source_core opencv_imgcodecs opencv_imgproc)
target_compile_definitions(exabot_bench_graph PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The executor loads these by name at run time.
add_dependencies(exabot_bench_graph exabot_image_source_component exabot_path_follower_component
  exabot_landmark_navigator_component exabot_cmd_mux_component exabot_robot_io_component)
