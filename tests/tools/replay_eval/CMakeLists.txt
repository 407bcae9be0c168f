# Tests of the replay_eval tool's shared code (feature extraction options, multi-channel mode).
exabot_add_gtest(exabot_replay_eval_test
  SOURCES test_replay_common.cpp
  LIBS exabot_replay_eval_common exabot_teach_replay exabot_maps opencv_imgcodecs opencv_imgproc
  TIMEOUT 120)
if(TARGET exabot_features)
  target_compile_definitions(exabot_replay_eval_test PRIVATE EXABOT_HAVE_FEATURES=1)
else()
  target_compile_definitions(exabot_replay_eval_test PRIVATE EXABOT_HAVE_FEATURES=0)
endif()
