# Teaching a hybrid topological map on the real ExaBot (thesis Ch. 7; components/mission/README.md,
# "Teaching"): the keyboard of this terminal (teleop), the path follower, the landmark mapper and the mission sequencer.
# The mission starts teaching at once at place "start" (the map frame is the heading there); per
# stretch the operator either drives a landmark segment turn-move style (w .. s: START/END_SEGMENT,
# taught by the landmark_mapper) or lets the path follower drive a path (p .. o: START/END_PATH_EDGE,
# the odometric length and the path's appearance recorded); n names the place the robot is at;
# m saves: the mapper writes its segments to <map_path>_staging, the mission merges them with the
# path edges into one map directory (written atomically) at mission.map_path.
#   build/bin/exabot_executor params/hybrid_teach.yaml --set mission.map_path=maps_out/campus
# The landmark_mapper hears only the mission (its /teach/command is remapped to
# /mission/mapper_command); cmd_mux lets teleop win over the path follower and scales nothing here.
# Features: params/profiles/thesis.yaml (STAR/BRIEF 1000), the same for params/hybrid_replay.yaml.
# The robot side (camera and robot_io) runs in another executor: params/exabot_robot_udp.yaml on the
# real ExaBot, params/sim_park.yaml in the simulator (README, "Hybrid navigation").
name: hybrid_teach
profiles: [thesis]
threads: 3
transport: camera
components:
  - name: teleop
    plugin: {library: exabot_teleop_component, class: exabot::teleop::Teleop}
    parameters:
      keyboard: true
      forward_speed_mps: 0.2
      turn_speed_radps: 0.5
      teach_commands: true   # w starts a landmark segment, s or a turn ends it
      publish_rate_hz: 10.0
    remappings:
      teleop/cmd_vel: /teleop/cmd_vel
      teleop/key: /teleop/key
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
    remappings:
      image_raw: /camera/image_raw
      cmd_vel: /path_follower/cmd_vel
  - name: landmark_mapper
    plugin: {library: exabot_landmark_mapper_component, class: exabot::landmark_mapper::LandmarkMapper}
    parameters:
      map_path: ""           # the mission names the staging directory in its SAVE_MAP
      save_on_stop: false    # an unsaved teach is the mission's to drop
    remappings:
      image_raw: /camera/image_raw
      odom: /odom
      /teach/command: /mission/mapper_command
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
      autostart: teach
      start_place: start
      map_path: hybrid_map             # relative to this folder, as params/teach.yaml's taught_map
      teach_input_timeout_s: 2.0       # no /odom or no camera frame for 2 s while teaching: warning
      mapper_save_timeout_s: 10.0
      status_rate_hz: 2.0
    remappings:
      odom: /odom
