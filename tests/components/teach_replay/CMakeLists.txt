set(_tr_feature_libs opencv_imgcodecs opencv_imgproc)
if(TARGET exabot_features)
  list(APPEND _tr_feature_libs exabot_features)
  set(_tr_have_features 1)
else()
  list(APPEND _tr_feature_libs opencv_features2d)
  set(_tr_have_features 0)
endif()
exabot_add_gtest(exabot_teach_replay_test
  SOURCES test_hamming_histogram.cpp test_teach_replay.cpp test_navigator_teleop.cpp
  LIBS exabot_teach_replay exabot_teach_replay_debug exabot_maps ${_tr_feature_libs}
  TIMEOUT 60)
target_compile_definitions(exabot_teach_replay_test PRIVATE EXABOT_HAVE_FEATURES=${_tr_have_features})
