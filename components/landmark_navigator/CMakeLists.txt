# landmark_navigator: the DDS shell of the replay step (thesis Algorithm 5) over exabot_teach_replay.
exabot_add_component(exabot_landmark_navigator_component
  SOURCES shell/landmark_navigator_component.cpp
  LIBS exabot_landmark_shell exabot_teach_replay exabot_teach_replay_debug exabot_maps exabot_features exabot_image_conversion opencv_imgproc)
