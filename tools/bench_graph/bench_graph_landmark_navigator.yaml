# exabot_bench_graph --primitive landmark_navigator: camera -> landmark_navigator -> cmd_mux ->
# robot_io -> UDP, all in the benchmark's process, with the thesis profile (params/replay.yaml's:
# 1000 STAR + BRIEF features). The tool teaches the map it replays (map_path), fills in
# image_source.path, image_source.rate_hz (--rate-hz) and robot_io.robot_port; --set overrides
# anything else. README.md beside this file: the method.
name: bench_graph_landmark_navigator
profiles: [../../params/profiles/thesis.yaml]
threads: 3
transport: camera
announce_ros_graph: false
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters: {rate_hz: 30.0, loop: true}
    remappings: {image_raw: /camera/image_raw}
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      autostart: true
      frame_deadline_ms: 100.0
      forward_speed_mps: 0.2
      # c = 0.05 rad/s per px and a 2 rad/s limit: the benchmark's 10 and 30 px shifts then
      # command wheel speeds whole pulses apart (README.md, "Method").
      steering_gain_radps_per_px: 0.05
      max_angular_speed_radps: 2.0
      turn_gain_per_s: 10.0
      max_turn_speed_radps: 0.6
      turn_tolerance_rad: 0.03
      min_turn_speed_radps: 0.22
    remappings: {image_raw: /camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel}
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters: {primitives: [path_follower, landmark_navigator], initial_primitive: "", rate_hz: 20.0}
    remappings: {cmd_vel: /cmd_vel}
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: udp
      robot_address: 127.0.0.1
      robot_port: 7654          # replaced by the tool
      command_rate_hz: 100.0
      poll_period_ms: 1.0
      dead_band_pulses: 1
      dead_band_mode: minimum
      max_speed_m_s: 1.0
      max_angular_speed_rad_s: 20.0
      max_accel_m_s2: 50.0
      max_angular_accel_rad_s2: 500.0
  - name: probe
    plugin: {library: builtin, class: exabot::bench_graph::GraphProbe}
    parameters: {primitive: landmark_navigator}
