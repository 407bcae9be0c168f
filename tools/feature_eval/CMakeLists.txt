# Voting with a calibrated confidence (teach_replay's histogram); a library so tests link it.
exabot_add_library(exabot_feature_eval_voting SOURCES voting.cpp INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_LIBS exabot_teach_replay opencv_core)
# The landmark confidence threshold: the pre-registered rule, its tallies, the YAML file (issue 13).
exabot_add_library(exabot_feature_eval_threshold SOURCES threshold.cpp INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_LIBS exabot_atomic_file PRIVATE_LIBS yaml-cpp)
# Leave-one-location-out fold selection (unit-tested on its own).
exabot_add_library(exabot_feature_eval_folds SOURCES folds.cpp INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_LIBS exabot_features)
exabot_add_executable(exabot_feature_eval
  SOURCES feature_eval_main.cpp options.cpp common.cpp thesis.cpp vote.cpp vote_grid.cpp vote_cv.cpp report.cpp
          dataset.cpp grief_training.cpp
  LIBS exabot_features exabot_feature_eval_voting exabot_feature_eval_folds exabot_feature_eval_threshold exabot_cli
       opencv_imgproc Threads::Threads)
exabot_add_executable(exabot_train_grief SOURCES train_grief_main.cpp dataset.cpp grief_training.cpp
  LIBS exabot_features exabot_feature_eval_folds exabot_cli Threads::Threads)
exabot_add_benchmark(exabot_bench_features SOURCES bench_features_main.cpp LIBS exabot_features exabot_cli)
