# The park world (params/worlds/park.yaml) with a simulated ExaBot, driven by robot_io over UDP on
# loopback exactly like a real PC104. The simulator publishes /clock, /camera/image_raw,
# /sim/ground_truth and /sim/path_mask; everything runs on simulated time. Add a controller
# (teleop, path_follower, landmark_navigator + cmd_mux) publishing /cmd_vel, e.g.
#   build/bin/exabot_executor params/sim_park.yaml
#   build/bin/exabot_executor params/sim_park.yaml --set simulator.mode=lockstep   # wait for /cmd_vel
# Simulator parameters (units, ranges): components/simulator/README.md.
name: sim_park
threads: 3
transport: camera
use_sim_time: true
components:
  - name: simulator
    plugin: {library: exabot_simulator_component, class: exabot::sim::Simulator}
    parameters:
      world: worlds/park.yaml   # relative to this file's folder
      width_px: 320
      height_px: 240
      fps: 30.0
      mode: realtime
      time_scale: 1.0
      bind_address: 127.0.0.1
      port: 17654
      # robot_io below ticks on simulated time (use_sim_time) at 100 Hz; in lock-step the
      # simulator waits for each of its ticks.
      lockstep_command_period_ms: 10.0
      # A realistic robot: right wheel 1.5 % larger, track 1 % wider, random slip.
      right_wheel_scale: 1.015
      track_width_scale: 1.01
      slip_stddev: 0.05
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: udp
      robot_address: 127.0.0.1
      robot_port: 17654
      command_rate_hz: 100.0
      poll_period_ms: 1.0
      # The emulator's motors are linear down to 1 pulse/period; the real robot's 6-pulse dead
      # band would make the navigators' slow turns in place impossible.
      dead_band_pulses: 1
      dead_band_mode: minimum
      max_accel_m_s2: 50.0
      max_angular_accel_rad_s2: 500.0
      cmd_timeout_ms: 1000.0
      telemetry_timeout_ms: 5000.0
