# The real ExaBot's side of a hybrid (or any) navigation composition: its camera and robot_io
# over UDP to the PC104 (thesis 3.4). Run it in one terminal, params/hybrid_teach.yaml or
# params/hybrid_replay.yaml in another (README, "Hybrid navigation"):
#   build/bin/exabot_executor params/exabot_robot_udp.yaml --set robot_io.robot_address=192.168.0.50
# robot_io's parameters (units, ranges): robot_io/README.md; the real robot's 6-pulse dead band
# cannot turn in place below 1.10 rad/s (params/replay.yaml says what to set on the navigator).
name: exabot_robot_udp
threads: 2
transport: camera
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters:
      path: "0"          # the first camera (a device index; or /dev/video0, or a folder of images)
      rate_hz: 10.0
      width: 320         # the thesis' 320 x 240 for both primitives (path following at >= 4 Hz, Ch. 4)
      height: 240
      encoding: rgb8
    remappings:
      image_raw: /camera/image_raw
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: udp
      robot_address: 192.168.0.50
      robot_port: 7654
      local_port: 0
      track_width_m: 0.18
      max_speed_m_s: 0.5
      max_accel_m_s2: 1.0
      dead_band_pulses: 6
      cmd_timeout_ms: 250.0
      telemetry_timeout_ms: 500.0
      # 100 Hz: at 20 Hz the tick alone adds up to 50 ms to a command and drops one command in
      # three of a 30 Hz camera (exabot_bench_graph: path following p99 37.5 ms at 20 Hz, 14.8-18.3 ms
      # at 100 Hz).
      command_rate_hz: 100.0
