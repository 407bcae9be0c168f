# Teaching a landmark map by turn-move teleoperation (thesis 5.3.3): a person drives with the
# keyboard of this terminal (w forward, a/d turn, s stop, b/e start/end segment, m save) or a
# script publishes words on /teleop/key; driving forward starts a segment, stopping or turning
# ends it; the map is written to landmark_mapper.map_path on SAVE_MAP and at shutdown.
# In the simulator: README.md, "Teach and replay in the simulator". Beside the robot and a camera:
#   build/bin/exabot_executor params/exabot_udp.yaml &
#   build/bin/exabot_executor params/image_folder.yaml --set image_source.path=0 &   # or the simulator
#   build/bin/exabot_executor params/teach.yaml --set landmark_mapper.map_path=maps_out/park
# Features and voting come from the profile params/profiles/thesis.yaml: single-channel STAR/BRIEF
# 1000 and the thesis' voting, the configuration the closed-loop experiments measured (README
# "Measured": 5 m square, 32 m route). The two-channel configuration measured on season_pair (0.901
# within 35 px) is params/profiles/seasonal.yaml: add `--profile seasonal` to BOTH the teach and the
# replay command (a later profile wins; a map is replayed with the channels it was taught with, and
# the navigator refuses a map of other channels).
name: teach
profiles: [thesis]
threads: 2
transport: camera
components:
  - name: teleop
    plugin: {library: exabot_teleop_component, class: exabot::teleop::Teleop}
    parameters:
      keyboard: true
      forward_speed_mps: 0.2
      turn_speed_radps: 0.5
      input_timeout_s: 0.0
      teach_commands: true
      publish_rate_hz: 10.0
    remappings:
      teleop/cmd_vel: /teleop/cmd_vel
      teleop/key: /teleop/key
  - name: cmd_mux
    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}
    parameters:
      teleop_timeout_s: 0.5
      primitive_timeout_s: 0.5
      initial_primitive: ""
      rate_hz: 20.0
    remappings:
      cmd_vel: /cmd_vel
  - name: landmark_mapper
    plugin: {library: exabot_landmark_mapper_component, class: exabot::landmark_mapper::LandmarkMapper}
    parameters:
      map_path: taught_map
      save_on_stop: true
    remappings:
      image_raw: /camera/image_raw
      odom: /odom
