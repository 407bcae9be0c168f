# Path following on camera frames (thesis Ch. 4): image_source plays a folder (replace with a
# camera: --set image_source.path=/dev/video0), path_follower publishes /cmd_vel.
name: path_follower
threads: 2
transport: camera
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters: {path: ../../shared/data/trails, rate_hz: 5.0, width: 320, height: 240}
    remappings: {image_raw: /camera/image_raw}
  - name: path_follower
    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}
    parameters: {max_linear_m_s: 0.3, max_angular_rad_s: 0.8}
    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}
