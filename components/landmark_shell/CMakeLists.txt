# landmark_shell: the input side shared by the landmark_mapper and landmark_navigator shells.
# exabot_landmark_input_config: its parameters (FrameInputConfig, frame_input_table()),
# middleware-free so that tools load the same keys without DDS.
exabot_add_library(exabot_landmark_input_config
  SOURCES src/frame_input_config.cpp
  PUBLIC_LIBS exabot_config exabot_features)
# exabot_landmark_shell: header-only DDS side (FrameInput: parameters, odometry history,
# newest-frame gate).
add_library(exabot_landmark_shell INTERFACE)
target_include_directories(exabot_landmark_shell INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(exabot_landmark_shell INTERFACE exabot_landmark_input_config exabot_runtime exabot_teach_replay
                      exabot_features exabot_image_conversion)
