# Tests of tools/feature_eval's voting, confidence scores and per-fold threshold calibration.
exabot_add_gtest(test_feature_eval_voting SOURCES test_voting.cpp LIBS exabot_feature_eval_voting TIMEOUT 60)
# Which locations and comparisons train and which are scored in each leave-one-location-out fold.
exabot_add_gtest(test_feature_eval_folds SOURCES test_folds.cpp LIBS exabot_feature_eval_folds TIMEOUT 30)

# Options that only make sense in one protocol are refused with a message naming them.
# Options measured and removed (923cdb5 had them; numbers in tools/feature_eval/README.md).
foreach(_removed nested-threshold chance-votes)
  add_test(NAME feature_eval_removed_${_removed}
           COMMAND exabot_feature_eval --dataset ${PROJECT_SOURCE_DIR}/../shared/data/stromovka --method vote
                   --cross-validate --extractor brief --${_removed})
  set_tests_properties(feature_eval_removed_${_removed} PROPERTIES
                       PASS_REGULAR_EXPRESSION "not expected: .*--${_removed}" TIMEOUT 30)
endforeach()
add_test(NAME feature_eval_two_way_usage
         COMMAND exabot_feature_eval --dataset ${PROJECT_SOURCE_DIR}/../shared/data/stromovka
                 --method histogram --extractor brief --two-way 35)
set_tests_properties(feature_eval_two_way_usage PROPERTIES
                     PASS_REGULAR_EXPRESSION "--two-way needs --method vote" TIMEOUT 30)
