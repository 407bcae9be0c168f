# mission: the core without DDS (every transition and bad command), and the component over real
# Fast DDS (a claimed domain: exabot/testkit/test_domain.hpp).
exabot_add_gtest(test_mission_core SOURCES test_mission_core.cpp LIBS exabot_testkit_core exabot_mission_core exabot_maps TIMEOUT 30)
# The component with the real landmark_mapper and teleop in one executor (season_00 frames from
# tests/components/landmark_mapper/test_frames.hpp).
exabot_add_gtest(test_mission_component SOURCES test_mission_component.cpp
  LIBS exabot_testkit exabot_runtime exabot_maps opencv_imgcodecs opencv_imgproc TIMEOUT 90)
target_include_directories(test_mission_component PRIVATE ${PROJECT_SOURCE_DIR}/tests/components/landmark_mapper)
target_compile_definitions(test_mission_component PRIVATE
  EXABOT_MISSION_LIB="$<TARGET_FILE:exabot_mission_component>"
  EXABOT_MAPPER_LIB="$<TARGET_FILE:exabot_landmark_mapper_component>"
  EXABOT_TELEOP_LIB="$<TARGET_FILE:exabot_teleop_component>")
add_dependencies(test_mission_component exabot_mission_component exabot_landmark_mapper_component exabot_teleop_component)
# The shipped landmark threshold: the mission's default is the calibrated value of the file.
exabot_add_gtest(mission_landmark_threshold_file SOURCES test_threshold_file.cpp
  LIBS exabot_mission_core yaml-cpp TIMEOUT 30)
target_compile_definitions(mission_landmark_threshold_file PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
