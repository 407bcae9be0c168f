# Component tests over real Fast DDS (a claimed domain: exabot/testkit/test_domain.hpp; the probe:
# exabot/testkit/dds_probe.hpp).
exabot_add_gtest(test_landmark_mapper_component SOURCES test_landmark_mapper_component.cpp
  LIBS exabot_testkit exabot_runtime exabot_teach_replay exabot_maps exabot_features opencv_imgcodecs opencv_imgproc
  TIMEOUT 90)
target_compile_definitions(test_landmark_mapper_component PRIVATE
  EXABOT_MAPPER_LIB="$<TARGET_FILE:exabot_landmark_mapper_component>")
add_dependencies(test_landmark_mapper_component exabot_landmark_mapper_component)
exabot_add_gtest(test_odometry_history SOURCES test_odometry_history.cpp LIBS exabot_teach_replay TIMEOUT 30)
# The input parameters of both landmark shells (middleware-free table).
exabot_add_gtest(test_frame_input_config SOURCES test_frame_input_config.cpp LIBS exabot_testkit_core exabot_landmark_input_config TIMEOUT 30)
