# Teach phase of the hybrid experiments (thesis 7.2; tools/experiment/README.md), run after
# robot.yaml's simulator and robot_io: the mission sequences the teach (hybrid map: landmark
# segments from landmark_mapper, path edges by odometry with the path's appearance), cmd_mux
# gives /cmd_vel to teleop (the scripted operator on landmark legs) or the active primitive
# (path_follower on path legs), the operator is a person who sees the marked route.
# Topics as the hybrid contract (/work/notes/hybrid_contract.md): the mapper's /teach/command is
# the mission's /mission/mapper_command; the components see the camera through the operator
# (/experiment/camera/image_raw: its camera-fault relay).
# Set per run by exabot_experiment: the simulator's cmd_topic (the operator's
# /experiment/lockstep) and lockstep_wait_cmd_after_odom, the mission's map_path, the operator's
# paths, map_dir (= map_path) and route (route_x_m, route_y_m, leg_kinds, place_names);
# --speed overrides forward_speed_mps and path_follower's max_linear_m_s.
name: exabot_experiment_hybrid_teach
components:
  - name: landmark_mapper
    plugin: {library: exabot_landmark_mapper_component, class: exabot::landmark_mapper::LandmarkMapper}
    parameters:
      save_on_stop: false
      max_features: 1000
      # Lock-step: the latest /odom is the frame's pose (time stands still until the frame is
      # answered), so waiting for a newer one would only wait for the wall clock.
      odom_wait_ms: 0.0
    remappings: {image_raw: /experiment/camera/image_raw, odom: /odom, /teach/command: /mission/mapper_command}
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
      # V floor 12000 grey levels^2: sun shadows of the trees darken the paths by 35 %
      # (path_recovery.yaml, README).
      model.classify_min_variance: [400.0, 400.0, 12000]
    remappings: {image_raw: /experiment/camera/image_raw, cmd_vel: /path_follower/cmd_vel}
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      primitives: [path_follower, landmark_navigator]
      # Freshness is wall time; the operator's gate answer waits until /cmd_vel carries the
      # frame's command, so these only bound how long a hand-over (teleop -> path follower)
      # holds the simulation, not the result.
      teleop_timeout_s: 0.1
      primitive_timeout_s: 0.5
      rate_hz: 20
    remappings: {cmd_vel: /cmd_vel}
  - name: mission
    plugin: {library: exabot_mission_component, class: exabot::mission::Mission}
    parameters:
      autostart: none
      map_path: hybrid_map
  - name: operator
    plugin: {library: exabot_experiment_component, class: exabot::experiment::HybridTeachOperator}
    parameters:
      result_path: ""
      truth_csv: ""
      odom_csv: ""
      mission_csv: ""
      map_dir: hybrid_map
      forward_speed_mps: 0.3
      max_sim_time_s: 1500
      route_x_m: [0, 1]
      route_y_m: [0, 0]
      leg_kinds: [landmark]
      place_names: [start, end]
