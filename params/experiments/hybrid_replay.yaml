# Replay phase of the hybrid experiments (thesis 7.3-7.4; tools/experiment/README.md), run after
# robot.yaml's simulator and robot_io: the mission replays the hybrid map (START_REPLAY, `loops`
# times for a loop) or goes to a place (/mission/goal: planned route, replanned when an edge
# fails); landmark_navigator drives landmark edges (autostart off: the mission's START_REPLAY on
# /mission/navigator_command, edge_ids and azimuth offset), path_follower path edges (seeded with
# the taught appearance), cmd_mux forwards the active primitive x /mission/speed_scale. The scorer
# starts the mission, watches /mission/status and the true pose, and applies the scenario's
# camera fault in its camera relay (/experiment/camera/image_raw).
# Set per run by exabot_experiment: the simulator's cmd_topic and lockstep_wait_cmd_after_odom,
# the mission's map_path and loops, the scorer's paths, mode/goal, target, fault and path scoring,
# max_sim_time_s; --speed overrides forward_speed_mps and max_linear_m_s, --steering-gain
# steering_gain_radps_per_px.
name: exabot_experiment_hybrid_replay
components:
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      autostart: false
      max_features: 1000
      odom_wait_ms: 0.0
      forward_speed_mps: 0.3
      # As replay.yaml: c = 0.03 rad/s per px; turn gain 10/s with the drive's 0.22 rad/s floor.
      steering_gain_radps_per_px: 0.03
      turn_gain_per_s: 10.0
      min_turn_speed_radps: 0.22
    remappings: {image_raw: /experiment/camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel,
                 /teach/command: /mission/navigator_command}
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
      model.classify_min_variance: [400.0, 400.0, 12000]
    remappings: {image_raw: /experiment/camera/image_raw, cmd_vel: /path_follower/cmd_vel}
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      primitives: [path_follower, landmark_navigator]
      teleop_timeout_s: 0.1
      primitive_timeout_s: 0.5
      rate_hz: 20
    remappings: {cmd_vel: /cmd_vel}
  - name: mission
    plugin: {library: exabot_mission_component, class: exabot::mission::Mission}
    parameters:
      autostart: none
      map_path: hybrid_map
      loops: 1
      # A blocked edge fails while slowed (0.15 m/s) for lost_timeout_s: up to ~0.5 m from its
      # start; 1 m leaves room to replan from its start place.
      replan_max_progress_m: 1.0
  - name: operator
    plugin: {library: exabot_experiment_component, class: exabot::experiment::HybridScorer}
    parameters:
      result_path: ""
      truth_csv: ""
      odom_csv: ""
      mission_csv: ""
      mode: replay
      max_sim_time_s: 1500
