# Tests of tools/feature_eval's voting, confidence scores and per-fold threshold calibration.
exabot_add_gtest(test_feature_eval_voting SOURCES test_voting.cpp LIBS exabot_feature_eval_voting TIMEOUT 60)
