# Replaying a taught landmark map (thesis 5.3.4, Algorithm 5): landmark_navigator steers with
# omega = c * mode on /landmark_navigator/cmd_vel; cmd_mux forwards it to /cmd_vel unless the
# keyboard (teleop) takes over. Status on /landmark_navigator/status, the Fig. 5.2 overlay on
# /landmark_navigator/debug_image. Odometry must be reset at the teach start pose.
# In the simulator: README.md, "Teach and replay in the simulator". On the robot:
#   build/bin/exabot_executor params/exabot_udp.yaml &
#   build/bin/exabot_executor params/image_folder.yaml --set image_source.path=0 &
#   build/bin/exabot_executor params/replay.yaml --set landmark_navigator.map_path=maps_out/park
# Features and voting come from the profile params/profiles/thesis.yaml: single-channel STAR/BRIEF
# 1000 and the thesis' voting, the configuration the closed-loop experiments measured (README
# "Measured": 5 m square, 32 m route). The two-channel configuration measured on season_pair (0.901
# within 35 px) is params/profiles/seasonal.yaml: add `--profile seasonal` to BOTH the teach and the
# replay command (a later profile wins; a map is replayed with the channels it was taught with, and
# the navigator refuses a map of other channels).
name: replay
profiles: [thesis]
threads: 2
transport: camera
components:
  - name: landmark_navigator
    plugin: {library: exabot_landmark_navigator_component, class: exabot::landmark_navigator::LandmarkNavigator}
    parameters:
      map_path: taught_map
      autostart: true
      frame_deadline_ms: 100.0
      forward_speed_mps: 0.2
      # The gains of the closed-loop experiments (tools/experiment/README.md), not the thesis'
      # c = 0.002 (converges far slower at the simulated camera's 320 px) and turn gain 1.5/s.
      steering_gain_radps_per_px: 0.03
      max_angular_speed_radps: 0.6
      # The drive (robot_io, wheel speeds in whole pulses per 8.1 ms PID period, 0.18 m track,
      # params/sim_park.yaml's 1-pulse `minimum` dead band) moves the wheels from 0.219 rad/s on
      # when turning in place; 10/s x the 0.03 rad tolerance = 0.3 rad/s moves, the thesis' 1.5/s
      # (0.045 rad/s) stalls 0.15 rad short of the azimuth and is refused at start.
      # The real robot's 6-pulse `nearest` dead band (params/exabot_udp.yaml) moves only from
      # 1.10 rad/s on: set min_turn_speed_radps 1.1, max_turn_speed_radps >= 1.1 and
      # turn_gain_per_s x turn_tolerance_rad >= 1.1 there (e.g. 20/s and 0.06 rad).
      turn_gain_per_s: 10.0
      max_turn_speed_radps: 0.6
      turn_tolerance_rad: 0.03
      min_turn_speed_radps: 0.22
    remappings:
      image_raw: /camera/image_raw
      odom: /odom
      cmd_vel: /landmark_navigator/cmd_vel
  - name: teleop
    plugin: {library: exabot_teleop_component, class: exabot::teleop::Teleop}
    parameters:
      keyboard: true
      teach_commands: false
    remappings:
      teleop/cmd_vel: /teleop/cmd_vel
      teleop/key: /teleop/key
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      primitives: [path_follower, landmark_navigator]
      initial_primitive: landmark_navigator
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
