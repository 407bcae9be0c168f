# exabot_path_eval: path detection quality on labelled images (issue 4).
# exabot_bench_path: whole-iteration speed at 320x240 and 640x480 (issue 4).
add_library(exabot_path_eval_common STATIC common.cpp)
target_include_directories(exabot_path_eval_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(exabot_path_eval_common PUBLIC exabot_path_follower_core exabot_atomic_file exabot_cli)
exabot_target_defaults(exabot_path_eval_common)

exabot_add_executable(exabot_path_eval SOURCES path_eval.cpp LIBS exabot_path_eval_common)
exabot_add_benchmark(exabot_bench_path SOURCES bench_path.cpp LIBS exabot_path_eval_common)
