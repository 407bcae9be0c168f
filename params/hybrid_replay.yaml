# Driving a hybrid topological map on the real ExaBot (thesis Ch. 7; components/mission/README.md):
# the path follower and the landmark navigator as the two motion
# primitives behind cmd_mux (teleop wins; /mission/speed_scale slows the primitive when it is
# unsure), and the mission sequencer. The mission waits: START_REPLAY on /teach/command (teleop
# word start_replay) replays the map's chain from place "start" (a loop map mission.loops times),
# a place name on /mission/goal drives the shortest route there, STOP (stop_all) stops.
#   build/bin/exabot_executor params/hybrid_replay.yaml --set mission.map_path=maps_out/campus
#   build/bin/exabot_executor params/hybrid_replay.yaml --set mission.autostart=replay   # replay at once
# Start where teaching started, facing the same way (the map frame). The navigator hears only the
# mission (its /teach/command is remapped to /mission/navigator_command) and starts idle.
# Features: params/profiles/thesis.yaml, as params/hybrid_teach.yaml taught them.
# The robot side (camera and robot_io) runs in another executor: params/exabot_robot_udp.yaml on the
# real ExaBot, params/sim_park.yaml in the simulator (README, "Hybrid navigation").
name: hybrid_replay
profiles: [thesis]
threads: 3
transport: camera
components:
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
    remappings:
      image_raw: /camera/image_raw
      cmd_vel: /path_follower/cmd_vel
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      map_path: ""            # the mission names the map in each START_REPLAY
      autostart: false
      frame_deadline_ms: 100.0
      # Do not wait for the /odom sample after the frame: with telemetry at 10 Hz the wait made the
      # frame-to-datagram latency p99 46-54 ms (> one 30 Hz frame period); with 0 it is 24.5 ms and
      # every frame is processed (exabot_bench_graph, tools/bench_graph/README.md). The cost: odometry
      # up to one telemetry period old (~2 cm at 0.2 m/s).
      odom_wait_ms: 0
      forward_speed_mps: 0.2
      steering_gain_radps_per_px: 0.03   # the closed-loop experiments' gain (params/replay.yaml)
      max_angular_speed_radps: 0.6
      # The real robot's 6-pulse dead band moves the wheels in place only from 1.10 rad/s on
      # (params/replay.yaml): 20/s x 0.06 rad = 1.2 rad/s.
      turn_gain_per_s: 20.0
      max_turn_speed_radps: 1.2
      turn_tolerance_rad: 0.06
      min_turn_speed_radps: 1.1
    remappings:
      image_raw: /camera/image_raw
      odom: /odom
      cmd_vel: /landmark_navigator/cmd_vel
      /teach/command: /mission/navigator_command
  - name: teleop
    plugin: {library: exabot_teleop_component, class: exabot::teleop::Teleop}
    parameters:
      keyboard: true
      teach_commands: false   # driving by hand does not teach here
    remappings:
      teleop/cmd_vel: /teleop/cmd_vel
      teleop/key: /teleop/key
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      primitives: [path_follower, landmark_navigator]
      initial_primitive: ""   # the mission chooses (/mission/active_primitive)
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
  - name: mission
    plugin: {library: exabot_mission_component, class: exabot::mission::Mission}
    parameters:
      autostart: none
      start_place: start
      map_path: hybrid_map
      loops: 1
      path_min_confidence: 0.3
      slow_factor: 0.5
      lost_timeout_s: 3.0
      replan_max_progress_m: 0.5
      status_rate_hz: 2.0
    remappings:
      odom: /odom
