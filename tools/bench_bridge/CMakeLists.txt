# exabot_bench_bridge: latency added, CPU and drops of the Foxglove bridge for camera frames to 1
# and 3 WebSocket clients, raw and JPEG (README.md). The clients are websocketpp on standalone
# Asio (Debian libwebsocketpp-dev, libasio-dev), as the bridge itself; the baseline reader is
# bench_transport's FrameReceiver in an exabot_executor child; child processes through the test
# kit's header child_process.hpp (header only, no GoogleTest).
find_package(websocketpp CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
exabot_add_benchmark(exabot_bench_bridge
  SOURCES src/bench_bridge_main.cpp src/bench_camera.cpp src/ws_client.cpp src/foxglove_frame.cpp
  LIBS exabot_runtime exabot_cli exabot_bench_transport_core nlohmann_json::nlohmann_json
       opencv_imgcodecs opencv_imgproc Threads::Threads)
target_compile_definitions(exabot_bench_bridge PRIVATE ASIO_STANDALONE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(exabot_bench_bridge PRIVATE ${WEBSOCKETPP_INCLUDE_DIR}
  ${PROJECT_SOURCE_DIR}/executor/testkit/include)
# It starts exabot_executor with these components from the build tree.
add_dependencies(exabot_bench_bridge exabot_executor exabot_bench_transport_component)
if(TARGET exabot_foxglove_bridge_component)
  add_dependencies(exabot_bench_bridge exabot_foxglove_bridge_component)
endif()
# websocketpp 0.8.2 (Debian) declares template-id constructors and destructors, which C++20
# rejects: its one translation unit is compiled as C++17 (it includes nothing of ours).
set_source_files_properties(src/ws_client.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

# Smoke run (1 s per scenario, both channels, one client): the benchmark still runs end to end
# against the bridge (exit 0: every client got frames it could parse). No number is checked.
if(TARGET exabot_foxglove_bridge_component)
  add_test(NAME bench_bridge_smoke
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_bench_bridge> --duration-s 1 --warmup-s 0.5
            --clients 1 --channels raw,compressed --json ${CMAKE_CURRENT_BINARY_DIR}/bench_bridge_smoke.json)
  set_tests_properties(bench_bridge_smoke PROPERTIES TIMEOUT 120)
endif()
