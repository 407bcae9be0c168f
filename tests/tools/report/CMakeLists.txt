# The run-report writer (tools/report): plain unit tests, and the reports of both tools loaded in
# headless Chromium (report_browser_check.mjs through tests/web/cdp.mjs, fixture web_node).
exabot_add_gtest(test_report SOURCES test_report.cpp LIBS exabot_report opencv_imgcodecs opencv_imgproc TIMEOUT 30)

# The screenshot of a report read back with OpenCV (not blank).
add_executable(report_png_check report_png_check.cpp)
target_link_libraries(report_png_check PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
set_target_properties(report_png_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
exabot_target_defaults(report_png_check)

# Each tool's report in headless Chromium: written with --report, loaded from file:// (no console
# error, nothing loaded from elsewhere, six sections, plots with lines, decoded frames, parameter
# rows), screenshot not blank. Short runs: path_recovery for 12 simulated s (~6 s wall), the
# 101-frame season pair (~4 s).
configure_file(report_browser_check.mjs ${EXABOT_NODE_WEB_DIR}/report_browser_check.mjs COPYONLY)
set(_check sh ${CMAKE_CURRENT_SOURCE_DIR}/run_report_check.sh ${EXABOT_NODE_WEB_DIR})
if(TARGET exabot_experiment)
  add_test(NAME report_experiment_browser
    COMMAND ${_check} ${CMAKE_CURRENT_BINARY_DIR}/experiment $<TARGET_FILE:report_png_check> 2 --
            $<TARGET_FILE:exabot_with_test_domain> $<TARGET_FILE:exabot_experiment> --scenario path_recovery
            --duration-s 12 --json ${CMAKE_CURRENT_BINARY_DIR}/experiment_result.json)
  set_tests_properties(report_experiment_browser PROPERTIES FIXTURES_REQUIRED web_node TIMEOUT 120 LABELS "experiment;web")
endif()
if(TARGET exabot_replay_eval AND EXISTS ${EXABOT_SHARED_DIR}/data/season_pair/season_01)
  add_test(NAME report_replay_eval_browser
    COMMAND ${_check} ${CMAKE_CURRENT_BINARY_DIR}/replay_eval $<TARGET_FILE:report_png_check> 6 --
            $<TARGET_FILE:exabot_replay_eval> --teach ${EXABOT_SHARED_DIR}/data/season_pair/season_00
            --repeat ${EXABOT_SHARED_DIR}/data/season_pair/season_01)
  set_tests_properties(report_replay_eval_browser PROPERTIES FIXTURES_REQUIRED web_node TIMEOUT 120 LABELS web)
endif()

# --report is one run's page: with --check-rerun (two runs) or --stromovka (no route) it is bad
# usage, exit 2 before anything runs, with the reason on stderr.
set(_usage [=[out=$("$0" "$@" 2>&1); rc=$?; echo "$out"; [ $rc -eq 2 ] && echo "$out" | grep -q -- "$REASON"]=])
if(TARGET exabot_experiment)
  add_test(NAME report_experiment_not_with_check_rerun
    COMMAND sh -c "${_usage}" $<TARGET_FILE:exabot_experiment>
            --scenario path_recovery --json /dev/null --check-rerun --report /tmp/unused)
  set_tests_properties(report_experiment_not_with_check_rerun PROPERTIES
    ENVIRONMENT "REASON=--report: not with --check-rerun" TIMEOUT 30)
endif()
if(TARGET exabot_replay_eval)
  add_test(NAME report_replay_eval_not_with_stromovka
    COMMAND sh -c "${_usage}" $<TARGET_FILE:exabot_replay_eval> --stromovka /nonexistent --report /tmp/unused)
  set_tests_properties(report_replay_eval_not_with_stromovka PROPERTIES
    ENVIRONMENT "REASON=--report: not with --stromovka" TIMEOUT 30)
endif()
