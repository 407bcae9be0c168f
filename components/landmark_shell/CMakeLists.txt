# landmark_shell: header-only input side shared by the landmark_mapper and landmark_navigator
# shells (feature pipeline parameters, odometry history, newest-frame gate).
add_library(exabot_landmark_shell INTERFACE)
target_include_directories(exabot_landmark_shell INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(exabot_landmark_shell INTERFACE exabot_runtime exabot_teach_replay exabot_features
                      exabot_image_conversion)
