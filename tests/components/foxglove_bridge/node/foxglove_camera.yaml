# Test composition of test_foxglove_bridge_node_stall: real images (the test sets
# image_source.path to a folder of ../shared) at 30 Hz, 640x480 rgb8 (900 KB a frame), and the
# Foxglove bridge on a free TCP port (port 0; it logs the port). Nothing else: a message on
# /cmd_vel can only come from the bridge.
name: foxglove_camera
threads: 2
transport: camera
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters:
      path: ../../../../../shared/data/season_pair/season_00   # relative to this file; the test sets it
      rate_hz: 30.0
      loop: true
      width: 640
      height: 480
      encoding: rgb8
    remappings:
      image_raw: /camera/image_raw
  - name: foxglove_bridge
    plugin: {library: exabot_foxglove_bridge_component, class: exabot::foxglove_bridge::FoxgloveBridge}
    parameters:
      port: 0
      address: 127.0.0.1
