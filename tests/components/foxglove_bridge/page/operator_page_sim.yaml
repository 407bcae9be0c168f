# Test composition of test_foxglove_bridge_operator_page: the park world's simulated ExaBot
# (camera /camera/image_raw, /sim/ground_truth, simulated time) driven by robot_io over UDP, cmd_mux
# (/teleop/cmd_vel -> /cmd_vel; teleop wins over the mission's active primitive), the path follower
# (the primitive of a path edge, with its overlay ~/debug_image), the mission (idle, teaches on
# /teach/command) and the Foxglove bridge serving the operator page: params/sim_park.yaml plus the
# path-edge part of params/hybrid_teach.yaml and what the page talks to.
# The test sets simulator.port and robot_io.robot_port to a free UDP port, mission.map_path to a
# folder of its own; the bridge takes a free TCP port (port 0) and logs it.
name: operator_page_sim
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
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
    remappings:
      image_raw: /camera/image_raw
      cmd_vel: /path_follower/cmd_vel
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      primitives: [path_follower, landmark_navigator]
      initial_primitive: ""
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
  - name: mission
    plugin: {library: exabot_mission_component, class: exabot::mission::Mission}
    parameters:
      autostart: none
      start_place: start
      map_path: operator_page_map
      status_rate_hz: 2.0
      teach_input_timeout_s: 60.0
    remappings:
      odom: /odom
  - name: foxglove_bridge
    plugin: {library: exabot_foxglove_bridge_component, class: exabot::foxglove_bridge::FoxgloveBridge}
    parameters:
      port: 0
      address: 127.0.0.1
