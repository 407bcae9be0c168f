# landmark_mapper: the DDS shell of the teach step (thesis Algorithm 4) over exabot_teach_replay.
exabot_add_component(exabot_landmark_mapper_component
  SOURCES shell/landmark_mapper_component.cpp
  LIBS exabot_landmark_shell exabot_teach_replay exabot_maps exabot_features exabot_image_conversion opencv_imgproc)
