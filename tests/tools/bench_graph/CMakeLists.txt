# exabot_bench_graph: the datagram <-> frame matching core (plain unit tests) and a smoke run of
# the program for each primitive (a few frames; checks the JSON, no timing assertion).
exabot_add_gtest(test_bench_graph_matching SOURCES test_matching.cpp LIBS exabot_bench_graph_core TIMEOUT 30)
exabot_add_gtest(test_bench_graph_smoke SOURCES test_smoke.cpp LIBS exabot_testkit_core exabot_cli TIMEOUT 120)
target_compile_definitions(test_bench_graph_smoke PRIVATE EXABOT_BENCH_GRAPH="$<TARGET_FILE:exabot_bench_graph>")
add_dependencies(test_bench_graph_smoke exabot_bench_graph)
