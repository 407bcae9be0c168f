# exabot_experiment: its middleware-free core, and each scenario as a ctest of bounded size
# (label `experiment`; each in a claimed DDS domain). The bounds test the thesis claims in a shorter
# form and can fail: see tools/experiment/README.md for the full-size numbers.
exabot_add_gtest(test_experiment_core SOURCES test_scenario_core.cpp test_hybrid_core.cpp LIBS exabot_experiment_core TIMEOUT 30)

if(TARGET exabot_experiment)
  set(_out ${CMAKE_CURRENT_BINARY_DIR})
  # 5.5.3 with one loop: started 1 m to the right, the replay must have removed at least half of
  # the offset at the first loop's end (no correction keeps ~1 m plus the odometry drift).
  add_test(NAME experiment_square_convergence
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario square_convergence --loops 1 --max-error 0.5
            --json ${_out}/square_convergence.json --out ${_out}/square_convergence)
  # 4.9.2 full size: 0.5 m off and 30 degrees away, path_follower driving for the whole 40 s;
  # the robot must come within 0.25 m of the centreline and then stay on the 1.6 m wide path
  # (|lateral| < 0.8 m) to the end; heading away without recovery never gets within 0.25 m,
  # and leaving the path at any time after recovering fails.
  add_test(NAME experiment_path_recovery
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario path_recovery --max-error 0.8
            --json ${_out}/path_recovery.json --out ${_out}/path_recovery)
  # 5.5.1 full size (32 m indoor route, teach + replays from the start and from 0.3 m right,
  # ~35 s wall): worst end error below the issue's 1 % target (0.32 m; thesis 1.4 % / 2.9 %).
  # (A scaled-down route would cut through the world's corridor walls.)
  add_test(NAME experiment_long_route
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario long_route --max-error 0.32
            --json ${_out}/long_route.json --out ${_out}/long_route)
  # Repeatability: lock-step simulated time (simulator gates, robot_io on the context clock)
  # makes two runs of one scenario identical; the square's teach (scripted driver +
  # landmark_mapper) and 1-loop replay (landmark_navigator) twice, every true and odometric
  # trajectory compared byte for byte (any wall-clock dependence shows as a difference).
  add_test(NAME experiment_repeatability
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario square_convergence --loops 1 --check-rerun
            --json ${_out}/repeatability.json --out ${_out}/repeatability)
  # Hybrid navigation (thesis Ch. 7; hybrid_teach.yaml / hybrid_replay.yaml, the mission, cmd_mux).
  # 7.4 with one loop: the 68 m loop taught, replayed once from 0.6 m right; the loop must end
  # within 0.3 m of its start (~1 min wall; no landmark-only teach).
  add_test(NAME experiment_hybrid_loop
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario hybrid_loop --loops 1 --skip-landmark-only
            --max-error 0.3 --json ${_out}/hybrid_loop.json --out ${_out}/hybrid_loop)
  # The shortcut across the plaza is blocked (camera dark on it): the robot must arrive at the goal
  # after a replan (checked error 1e9 otherwise), within 0.6 m of the taught place.
  add_test(NAME experiment_route
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario route --max-error 0.6
            --json ${_out}/route.json --out ${_out}/route)
  # Path A entered 0.5 m aside and 30 deg off: it must come within 0.25 m of the centreline and
  # then stay on the 1.6 m wide path (|lateral| < 0.8 m) until the edge ends.
  add_test(NAME experiment_path_entrance
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario path_entrance --max-error 0.8
            --json ${_out}/path_entrance.json --out ${_out}/path_entrance)
  # The camera goes dark in the middle of a landmark edge: the mission must end lost with the
  # robot stopped, less than 1 m (true) after the fault; driving on fails.
  add_test(NAME experiment_lost
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario lost --max-error 1.0
            --json ${_out}/lost.json --out ${_out}/lost)
  # The same on a path edge (9 m into path A): the path follower's frame check rejects the dark
  # frames, so the mission stops; without it the robot drove 10.5 m blind.
  add_test(NAME experiment_lost_path
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario lost --lost-on path --max-error 1.0
            --json ${_out}/lost_path.json --out ${_out}/lost_path)
  # `make demo`'s scenario: teach, replay from 0.3 m right, go to plaza_se; both within 0.3 m.
  add_test(NAME experiment_hybrid_demo
    COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_experiment> --scenario hybrid_demo --max-error 0.3
            --json ${_out}/hybrid_demo.json --out ${_out}/hybrid_demo)
  set_tests_properties(experiment_hybrid_loop experiment_route experiment_path_entrance experiment_lost
    experiment_lost_path experiment_hybrid_demo PROPERTIES TIMEOUT 400 LABELS experiment)
  set_tests_properties(experiment_repeatability PROPERTIES TIMEOUT 240 LABELS experiment)
  set_tests_properties(experiment_square_convergence PROPERTIES TIMEOUT 240 LABELS experiment)
  set_tests_properties(experiment_path_recovery PROPERTIES TIMEOUT 240 LABELS experiment)
  set_tests_properties(experiment_long_route PROPERTIES TIMEOUT 240 LABELS experiment)
  # The experiments must not share UDP ports or DDS traffic when ctest runs them in parallel:
  # each claims its own domain (exabot_with_test_domain, exabot/testkit/test_domain.hpp), and
  # ports derive from the process id.
endif()
