# exabot_sim_robot as a user runs it (exit statuses of bad flags: tests/tools/cli).
add_test(NAME exabot_sim_robot_help COMMAND exabot_sim_robot --help)
add_test(NAME exabot_sim_robot_pid_report COMMAND exabot_sim_robot --pid-step-test)
set_tests_properties(exabot_sim_robot_pid_report PROPERTIES PASS_REGULAR_EXPRESSION "\"all_under_100\": true")
add_test(NAME exabot_sim_robot_bad_argument COMMAND exabot_sim_robot --slip 7)
set_tests_properties(exabot_sim_robot_bad_argument PROPERTIES WILL_FAIL TRUE)
add_test(NAME exabot_sim_robot_short_udp_run
         COMMAND exabot_sim_robot --udp 0 --bind 127.0.0.1 --duration-s 1 --time-scale 10)
set_tests_properties(exabot_sim_robot_help exabot_sim_robot_pid_report exabot_sim_robot_bad_argument
                     exabot_sim_robot_short_udp_run PROPERTIES TIMEOUT 30)
add_test(NAME exabot_sim_robot_short_pty_run COMMAND exabot_sim_robot --pty --duration-s 1 --time-scale 10)
set_tests_properties(exabot_sim_robot_short_pty_run PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION "pty: /dev/")
add_test(NAME exabot_sim_robot_world_run
         COMMAND exabot_sim_robot --udp 0 --bind 127.0.0.1
                 --world ${PROJECT_SOURCE_DIR}/tools/exabot_sim_robot/example_world.yaml
                 --duration-s 0.5 --time-scale 10 --print-truth)
set_tests_properties(exabot_sim_robot_world_run PROPERTIES TIMEOUT 30)
add_test(NAME exabot_sim_robot_missing_world COMMAND exabot_sim_robot --world /nonexistent.yaml)
set_tests_properties(exabot_sim_robot_missing_world PROPERTIES WILL_FAIL TRUE TIMEOUT 30)
