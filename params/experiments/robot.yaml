# The simulated robot of every closed-loop experiment (tools/experiment/README.md): the simulator
# (world, camera, lock-step simulated time, the ExaBot firmware emulator answering on loopback UDP)
# and robot_io, the real driver, over UDP. exabot_experiment runs each phase as this composition
# followed by the phase's (teach.yaml, replay.yaml, path_recovery.yaml: the components under test
# and the scripted operator), with the top-level settings of this file.
# Set per run by exabot_experiment: the world and start pose of the scenario, the UDP port (a
# free loopback port), the slip seed of the phase, stats_path, lockstep_wait_cmd_after_odom
# (on for landmark_navigator, which answers every /odom) and, with --no-odometry-errors, ideal
# wheels; --fps overrides fps. Everything else is measured as written here.
name: exabot_experiment
threads: 3
transport: default
use_sim_time: true
announce_ros_graph: false
components:
  - name: simulator
    plugin: {library: exabot_simulator_component, class: exabot::sim::Simulator}
    parameters:
      world: ../worlds/square.yaml
      fps: 10
      mode: lockstep
      # A generous gate: a loaded machine may take far longer than 200 ms to answer a frame, and
      # a gate that opens without the answer changes the run (issue 6: same result under load).
      lockstep_timeout_ms: 3000
      # = 1000 / robot_io's command_rate_hz: the simulator waits at every robot_io tick
      lockstep_command_period_ms: 10
      lockstep_wait_cmd_after_odom: false
      bind_address: 127.0.0.1
      port: 17660
      start_offset_right_m: 0
      start_offset_yaw_deg: 0
      # The realistic odometry errors of every run (true / nominal; robot_io and the navigators
      # use the nominal geometry): right wheel 1.5 % larger, track 1 % wider, 5 % random slip per
      # PID period and wheel.
      right_wheel_scale: 1.015
      left_wheel_scale: 1
      track_width_scale: 1.01
      slip_stddev: 0.05
      slip_seed: 1
      stats_path: ""
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: udp
      robot_address: 127.0.0.1
      robot_port: 17660
      # Ticks and watches on simulated time (use_sim_time), so the timeouts are simulated time.
      command_rate_hz: 100
      poll_period_ms: 1.0
      # Acceleration limits at their maxima: the dynamics are the emulated PID's and motors'.
      max_accel_m_s2: 50.0
      max_angular_accel_rad_s2: 500.0
      # The emulated motors are linear down to 1 pulse per PID period; the real robot's 6-pulse
      # dead band would make every turn in place at the navigators' 0.6 rad/s impossible.
      dead_band_pulses: 1
      dead_band_mode: minimum
      cmd_timeout_ms: 1000.0
      telemetry_timeout_ms: 1000.0
