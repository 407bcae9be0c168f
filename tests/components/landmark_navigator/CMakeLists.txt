# Component tests over real Fast DDS (a claimed domain: exabot/testkit/test_domain.hpp; the probe:
# exabot/testkit/dds_probe.hpp; test_frames.hpp from tests/components/landmark_mapper).
exabot_add_gtest(test_landmark_navigator_component SOURCES test_landmark_navigator_component.cpp
  LIBS exabot_testkit exabot_runtime exabot_teach_replay exabot_maps exabot_features opencv_imgcodecs opencv_imgproc
  TIMEOUT 90)
target_include_directories(test_landmark_navigator_component PRIVATE ${PROJECT_SOURCE_DIR}/tests/components/landmark_mapper)
target_compile_definitions(test_landmark_navigator_component PRIVATE
  EXABOT_NAVIGATOR_LIB="$<TARGET_FILE:exabot_landmark_navigator_component>")
add_dependencies(test_landmark_navigator_component exabot_landmark_navigator_component)
# The shipped seasonal profile through both real shells (mapper teaches, navigator replays).
exabot_add_gtest(test_landmark_navigator_seasonal SOURCES test_landmark_navigator_seasonal.cpp
  LIBS exabot_testkit exabot_runtime exabot_maps opencv_imgcodecs opencv_imgproc yaml-cpp
  TIMEOUT 120)
target_include_directories(test_landmark_navigator_seasonal PRIVATE ${PROJECT_SOURCE_DIR}/tests/components/landmark_mapper)
target_compile_definitions(test_landmark_navigator_seasonal PRIVATE
  EXABOT_MAPPER_LIB="$<TARGET_FILE:exabot_landmark_mapper_component>"
  EXABOT_NAVIGATOR_LIB="$<TARGET_FILE:exabot_landmark_navigator_component>")
add_dependencies(test_landmark_navigator_seasonal exabot_landmark_mapper_component exabot_landmark_navigator_component)
# Runtime parameters over the ROS 2 parameter services: the steering gain set while following.
exabot_add_gtest(test_landmark_navigator_parameters SOURCES test_landmark_navigator_parameters.cpp
  LIBS exabot_testkit exabot_runtime exabot_teach_replay exabot_maps exabot_features opencv_imgcodecs opencv_imgproc
  TIMEOUT 60)
target_include_directories(test_landmark_navigator_parameters PRIVATE ${PROJECT_SOURCE_DIR}/tests/components/landmark_mapper)
target_compile_definitions(test_landmark_navigator_parameters PRIVATE
  EXABOT_NAVIGATOR_LIB="$<TARGET_FILE:exabot_landmark_navigator_component>")
add_dependencies(test_landmark_navigator_parameters exabot_landmark_navigator_component)
# The debug overlay (legend, numbers, mode marker) without DDS.
exabot_add_gtest(test_navigator_overlay SOURCES test_navigator_overlay.cpp
  LIBS exabot_landmark_navigator_overlay opencv_imgproc
  TIMEOUT 30)
