# Drives a real ExaBot over Ethernet (the PC104 on the robot, UDP; thesis 3.4): /cmd_vel in;
# /odom, /exabot/telemetry, /exabot/range/*, /exabot/bumpers, /exabot/line_sensors,
# /exabot/events out. Select the robot with robot_io.robot_address / robot_io.robot_port, e.g.
#   build/bin/exabot_executor params/exabot_udp.yaml
#   build/bin/exabot_executor params/exabot_udp.yaml --set robot_io.robot_address=127.0.0.1 \
#       --set robot_io.robot_port=17654      # a simulated ExaBot on loopback (sim_exabot.yaml)
# Every robot_io parameter (units, ranges): robot_io/README.md.
name: exabot_udp
threads: 2
transport: default
components:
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
      command_rate_hz: 20.0
