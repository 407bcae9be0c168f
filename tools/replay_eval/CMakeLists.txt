# exabot_replay_eval (teach/repeat evaluation on real images) and exabot_bench_replay.
add_library(exabot_replay_eval_common STATIC replay_common.cpp)
target_include_directories(exabot_replay_eval_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
exabot_target_defaults(exabot_replay_eval_common)
# Profiles are set through the components' parameter tables (exabot_landmark_input_config,
# exabot_teach_replay), the same keys the landmark_mapper / landmark_navigator declare.
target_link_libraries(exabot_replay_eval_common PUBLIC exabot_cli exabot_atomic_file exabot_landmark_input_config
                      exabot_teach_replay exabot_features opencv_core PRIVATE yaml-cpp)
# Profiles are looked up in <source>/params/profiles/ (--profile NAME).
target_compile_definitions(exabot_replay_eval_common PUBLIC EXABOT_PROFILE_DIR="${PROJECT_SOURCE_DIR}/params/profiles")

# --report DIR: replay_report.cpp over tools/report's exabot_report.
exabot_add_executable(exabot_replay_eval
  SOURCES replay_eval.cpp replay_report.cpp
  LIBS exabot_replay_eval_common exabot_cli exabot_teach_replay exabot_teach_replay_debug exabot_maps exabot_report
       opencv_imgcodecs opencv_imgproc)

exabot_add_benchmark(exabot_bench_replay
  SOURCES bench_replay.cpp
  LIBS exabot_replay_eval_common exabot_cli exabot_teach_replay opencv_imgcodecs)
