# Test composition of test_foxglove_bridge_node_client: the park world's simulated ExaBot (camera
# /camera/image_raw, simulated time) driven by robot_io (/odom), cmd_mux (/teleop/cmd_vel ->
# /cmd_vel) and the Foxglove bridge, as params/sim_park.yaml plus a teleop path. The test sets
# simulator.port and robot_io.robot_port to a free UDP port; the bridge takes a free TCP port
# (port 0) and logs it.
name: foxglove_sim
threads: 3
transport: camera
use_sim_time: true
components:
  - name: simulator
    plugin: {library: exabot_simulator_component, class: exabot::sim::Simulator}
    parameters:
      world: ../../../../params/worlds/park.yaml   # relative to this file's folder
      width_px: 320
      height_px: 240
      fps: 30.0
      mode: realtime
      time_scale: 1.0
      bind_address: 127.0.0.1
      port: 17654
      lockstep_command_period_ms: 10.0
  - name: robot_io
    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}
    parameters:
      link: udp
      robot_address: 127.0.0.1
      robot_port: 17654
      command_rate_hz: 100.0
      poll_period_ms: 1.0
      dead_band_pulses: 1
      dead_band_mode: minimum
      max_accel_m_s2: 50.0
      max_angular_accel_rad_s2: 500.0
      cmd_timeout_ms: 1000.0
      telemetry_timeout_ms: 5000.0
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      initial_primitive: ""
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
  - name: foxglove_bridge
    plugin: {library: exabot_foxglove_bridge_component, class: exabot::foxglove_bridge::FoxgloveBridge}
    parameters:
      port: 0
      address: 127.0.0.1
