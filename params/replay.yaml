# Replaying a taught landmark map (thesis 5.3.4, Algorithm 5): landmark_navigator steers with
# omega = c * mode on /landmark_navigator/cmd_vel; cmd_mux forwards it to /cmd_vel unless the
# keyboard (teleop) takes over. Status on /landmark_navigator/status, the Fig. 5.2 overlay on
# /landmark_navigator/debug_image. Odometry must be reset at the teach start pose.
#   build/bin/exabot_executor params/exabot_udp.yaml &
#   build/bin/exabot_executor params/image_folder.yaml --set image_source.path=0 &
#   build/bin/exabot_executor params/replay.yaml --set landmark_navigator.map_path=maps_out/park
name: replay
threads: 2
transport: camera
components:
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      map_path: taught_map
      autostart: true
      detector: star
      extractor: brief
      max_features: 1000
      frame_deadline_ms: 100.0
      ratio: 0.8
      histogram_bins: 31
      bin_width_px: 20.0
      mode_window_px: 30.0
      forward_speed_mps: 0.2
      steering_gain_radps_per_px: 0.002
      max_angular_speed_radps: 0.6
    remappings:
      image_raw: /camera/image_raw
      odom: /odom
      cmd_vel: /landmark_navigator/cmd_vel
  - name: teleop
    plugin: {library: exabot_teleop_component, class: exabot::teleop::Teleop}
    parameters:
      keyboard: true
      teach_commands: false
    remappings:
      teleop/cmd_vel: /teleop/cmd_vel
      teleop/key: /teleop/key
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      primitives: [path_follower, landmark_navigator]
      initial_primitive: landmark_navigator
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
