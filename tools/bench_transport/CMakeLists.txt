# exabot_bench_transport: latency / loss / CPU of camera frames through the component runtime,
# in one process and between two processes (camera profile, Fast DDS defaults).
exabot_add_library(exabot_bench_transport_core SOURCES src/latency_stats.cpp)
exabot_add_component(exabot_bench_transport_component
  SOURCES src/bench_components.cpp
  LIBS exabot_bench_transport_core exabot_atomic_file)
exabot_add_benchmark(exabot_bench_transport
  SOURCES src/bench_transport_main.cpp
  LIBS exabot_runtime exabot_bench_transport_core exabot_cli)
# It loads the components and starts exabot_executor from the build tree.
add_dependencies(exabot_bench_transport exabot_bench_transport_component exabot_executor)
