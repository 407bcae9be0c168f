# Replay phase of the landmark experiments (tools/experiment/README.md), run after robot.yaml's
# simulator and robot_io: landmark_navigator replays the map at once (autostart) on /cmd_vel; the
# scorer watches its ~/status and the true pose, and holds the robot still when it is done.
# Set per run by exabot_experiment: map_path (the taught map, `loops` copies), the scorer's
# paths, loops, segments_per_loop, the taught end (target_x_m, target_y_m) and max_sim_time_s
# (200 s + 3 x the route's driving time); --speed overrides forward_speed_mps, --steering-gain
# steering_gain_radps_per_px.
name: exabot_experiment_replay
components:
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      map_path: replay_map
      autostart: true
      max_features: 1000
      odom_wait_ms: 0.0
      forward_speed_mps: 0.3
      # c = 0.03 rad/s per px: the thesis' 0.002 converges far slower at this camera's 320 px.
      steering_gain_radps_per_px: 0.03
      # Wheel speeds are whole pulses per PID period (0.0395 m/s): below 0.219 rad/s a turn in
      # place rounds to zero, so the thesis' 1.5/s stalls 0.15 rad short of the azimuth; 10/s
      # stalls below 0.022 rad, inside the 0.03 rad tolerance. min_turn_speed_radps states the
      # drive's 0.219 rad/s (robot.yaml: 1-pulse minimum dead band), so a gain that cannot turn
      # the robot is refused at start.
      turn_gain_per_s: 10.0
      min_turn_speed_radps: 0.22
    remappings: {image_raw: /camera/image_raw, odom: /odom, cmd_vel: /cmd_vel}
  - name: operator
    plugin: {library: exabot_experiment_component, class: exabot::experiment::ReplayScorer}
    parameters:
      result_path: ""
      truth_csv: ""
      odom_csv: ""
      loops: 1
      segments_per_loop: 1
      target_x_m: 0
      target_y_m: 0
