# Teach phase of the landmark experiments (tools/experiment/README.md), run after robot.yaml's
# simulator and robot_io: landmark_mapper learns from /camera/image_raw and /odom, the scripted
# operator (a person who sees the marked route) drives the route turn-move style on /cmd_vel and
# sends START/END_SEGMENT and SAVE_MAP on /teach/command.
# Set per run by exabot_experiment: the operator's result and trajectory paths, map_dir, the
# route and close_loop (the scenario's); --speed overrides forward_speed_mps.
name: exabot_experiment_teach
components:
  - name: landmark_mapper
    plugin: {library: exabot_landmark_mapper_component, class: exabot::landmark_mapper::LandmarkMapper}
    parameters:
      save_on_stop: false
      max_features: 1000
      # Lock-step: the latest /odom is the frame's pose (time stands still until the frame is
      # answered), so waiting for a newer one would only wait for the wall clock.
      odom_wait_ms: 0.0
    remappings: {image_raw: /camera/image_raw, odom: /odom}
  - name: operator
    plugin: {library: exabot_experiment_component, class: exabot::experiment::TeachOperator}
    parameters:
      result_path: ""
      truth_csv: ""
      odom_csv: ""
      map_dir: map
      forward_speed_mps: 0.3
      max_sim_time_s: 900
      close_loop: false
      route_x_m: [0, 1]
      route_y_m: [0, 0]
