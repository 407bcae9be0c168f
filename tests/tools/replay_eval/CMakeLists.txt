# Tests of the replay_eval tool's shared code (parameter profiles through the components' tables).
exabot_add_gtest(exabot_replay_eval_test
  SOURCES test_replay_common.cpp
  LIBS exabot_replay_eval_common
  TIMEOUT 60)

# Options measured and removed (923cdb5 had them; numbers in tools/replay_eval/README.md).
foreach(_removed chance-votes lower-rows-from lower-rows-weight weight-scale-bits describe-blur star-threshold
                 star-max-size star-line-projected star-line-binarized)
  add_test(NAME replay_eval_removed_${_removed} COMMAND exabot_replay_eval --${_removed} 1)
  set_tests_properties(replay_eval_removed_${_removed} PROPERTIES
                       PASS_REGULAR_EXPRESSION "not expected:.*--${_removed}" TIMEOUT 30)
endforeach()
add_test(NAME replay_eval_removed_distance_weight COMMAND exabot_replay_eval --vote-weight distance)
set_tests_properties(replay_eval_removed_distance_weight PROPERTIES
                     PASS_REGULAR_EXPRESSION "--vote-weight: 'distance' is not one of none, ratio" TIMEOUT 30)
