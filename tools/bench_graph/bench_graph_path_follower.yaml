# exabot_bench_graph --primitive path_follower: camera -> path_follower -> cmd_mux -> robot_io -> UDP,
# all in the benchmark's process. The tool fills in image_source.path (its prepared frames),
# image_source.rate_hz (--rate-hz) and robot_io.robot_port (its loopback robot); --set overrides
# anything else (e.g. --set robot_io.command_rate_hz=20). README.md beside this file: the method.
name: bench_graph_path_follower
threads: 3
transport: camera
announce_ros_graph: false
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters: {rate_hz: 30.0, loop: true}
    remappings: {image_raw: /camera/image_raw}
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    # A larger turn rate than params/path_follower.yaml's 0.8 rad/s so that a frame and its mirror
    # image command wheel speeds that differ by whole pulses (README.md, "Method").
    parameters: {max_linear_m_s: 0.3, max_angular_rad_s: 2.0}
    remappings: {image_raw: /camera/image_raw, cmd_vel: /path_follower/cmd_vel}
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
      # params/sim_park.yaml's drive: 100 Hz ticks, a 1-pulse dead band, and acceleration limits
      # that reach any command of these primitives within one tick (no smeared commands).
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
    parameters: {primitive: path_follower}
