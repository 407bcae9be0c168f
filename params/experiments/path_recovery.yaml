# Path recovery (thesis 4.9.2; tools/experiment/README.md), run after robot.yaml's simulator and
# robot_io: path_follower drives on the camera; the scorer measures the signed distance of the
# true position to the park's path centreline.
# Set per run by exabot_experiment: the world (also the scorer's), the start 0.5 m right of and
# 30 deg away from the world's start, the scorer's paths and max_sim_time_s (duration_s + 60);
# --duration overrides duration_s, --speed max_linear_m_s, --path-max-angular
# max_angular_rad_s, --path-v-floor the V floor model.classify_min_variance[2].
name: exabot_experiment_path
components:
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters:
      max_linear_m_s: 0.3
      max_angular_rad_s: 0.8
      # V floor 12000 grey levels^2: the park's sun shadows darken the path by 35 %, which the
      # core's default 800 (tuned on camvid_val) classifies as not path (README, path_recovery).
      model.classify_min_variance: [400.0, 400.0, 12000]
    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}
  - name: operator
    plugin: {library: exabot_experiment_component, class: exabot::experiment::PathScorer}
    parameters:
      result_path: ""
      truth_csv: ""
      odom_csv: ""
      world: ../worlds/park.yaml
      duration_s: 40
