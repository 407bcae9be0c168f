# Voting with a calibrated confidence (teach_replay's histogram); a library so tests link it.
exabot_add_library(exabot_feature_eval_voting SOURCES voting.cpp INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_LIBS exabot_teach_replay opencv_core)
exabot_add_executable(exabot_feature_eval SOURCES feature_eval_main.cpp dataset.cpp grief_training.cpp LIBS exabot_features exabot_feature_eval_voting exabot_atomic_file opencv_imgproc Threads::Threads)
exabot_add_executable(exabot_train_grief SOURCES train_grief_main.cpp dataset.cpp grief_training.cpp LIBS exabot_features Threads::Threads)
exabot_add_benchmark(exabot_bench_features SOURCES bench_features_main.cpp LIBS exabot_features exabot_atomic_file)
