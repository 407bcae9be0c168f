# Plays a folder of images on /camera/image_raw, e.g.
#   build/bin/exabot_executor params/image_folder.yaml --set image_source.path=DIR --set image_source.rate_hz=10
name: image_folder
threads: 1
transport: camera
components:
  - name: image_source
    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}
    parameters:
      path: ../../shared/data/season_pair/season_00   # relative to this file's folder
      rate_hz: 10.0
      loop: true
      encoding: rgb8
    remappings:
      image_raw: /camera/image_raw
