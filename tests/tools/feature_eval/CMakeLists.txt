# Tests of tools/feature_eval's voting, confidence scores and per-fold threshold calibration.
exabot_add_gtest(test_feature_eval_voting SOURCES test_voting.cpp LIBS exabot_feature_eval_voting TIMEOUT 60)
# The landmark confidence threshold: the pre-registered rule, tallies, the YAML file (issue 13).
exabot_add_gtest(test_feature_eval_threshold SOURCES test_threshold.cpp LIBS exabot_feature_eval_threshold TIMEOUT 30)
# The shipped params/calibration/landmark_confidence.yaml: its structure, value range, rule and the
# navigator configuration of params/replay.yaml (the mission's landmark_min_confidence = its value).
exabot_add_gtest(test_landmark_confidence_file SOURCES test_landmark_confidence_file.cpp
  LIBS exabot_feature_eval_threshold exabot_teach_replay yaml-cpp TIMEOUT 30)
target_compile_definitions(test_landmark_confidence_file PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# --calibrate-threshold and --threshold-file run on 8 stromovka images (reads ../shared).
exabot_add_gtest(test_feature_eval_threshold_flags SOURCES test_threshold_flags.cpp
  LIBS exabot_testkit_core exabot_feature_eval_threshold exabot_cli TIMEOUT 90)
target_compile_definitions(test_feature_eval_threshold_flags PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EXABOT_FEATURE_EVAL="$<TARGET_FILE:exabot_feature_eval>")
add_dependencies(test_feature_eval_threshold_flags exabot_feature_eval)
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
# The voting configuration is the teach_replay core's replay_table(): an unknown --set key is a
# usage error (exit 2) naming the key.
add_test(NAME feature_eval_set_unknown_key
         COMMAND sh -c "\"$0\" --dataset \"$1\" --method vote --set no_such_key=1 2>&1; echo \"exit $?\""
                 $<TARGET_FILE:exabot_feature_eval> ${PROJECT_SOURCE_DIR}/../shared/data/stromovka)
set_tests_properties(feature_eval_set_unknown_key PROPERTIES
                     PASS_REGULAR_EXPRESSION "--set no_such_key: unknown parameter.*exit 2" TIMEOUT 30)
