# Drives an ExaBot without its PC104: the sensor PIC's RS232 line (thesis 3.4.2), framed as in
# robot_io/PROTOCOL.md section 3. Same topics as exabot_udp.yaml. Select the line with
# robot_io.device / robot_io.baud / robot_io.parity ..., e.g.
#   build/bin/exabot_executor params/exabot_serial.yaml --set robot_io.device=/dev/ttyUSB0
#   build/bin/exabot_sim_robot --pty     # prints "pty: /dev/pts/N": a simulated robot to point at
# On a lossy line prefer encoder_meaning: wrapping_counter (a dropped frame then loses no
# pulses) if the firmware sends a counter.
name: exabot_serial
threads: 2
transport: default
components:
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: serial
      device: /dev/ttyS0
      baud: 9600
      data_bits: 8
      parity: none
      stop_bits: 1
      flow_control: none
      track_width_m: 0.18
      max_speed_m_s: 0.5
      max_accel_m_s2: 1.0
      dead_band_pulses: 6
      cmd_timeout_ms: 250.0
      telemetry_timeout_ms: 500.0
      command_rate_hz: 20.0
