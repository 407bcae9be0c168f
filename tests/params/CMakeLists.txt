# The shipped compositions (params/) as a user runs them.
# test_params_drive_model: replay.yaml's min_turn_speed_radps against robot_io's wheel model.
exabot_add_gtest(test_params_drive_model SOURCES test_drive_model.cpp
  LIBS exabot_runtime exabot_robot_drive exabot_teach_replay TIMEOUT 30)
# test_walkthrough: the top README's "Teach and replay in the simulator", command for command
# (exabot_executor processes, keys through a pseudo-terminal, realtime simulator: about 70 s).
# sim_park.yaml's fixed UDP port 17654: never two at once.
exabot_add_gtest(test_walkthrough SOURCES test_walkthrough.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 300 LABELS walkthrough)
target_compile_definitions(test_walkthrough PRIVATE EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>")
target_link_libraries(test_walkthrough PRIVATE util)
add_dependencies(test_walkthrough exabot_executor exabot_simulator_component exabot_robot_io_component
  exabot_teleop_component exabot_cmd_mux_component exabot_landmark_mapper_component exabot_landmark_navigator_component)
set_tests_properties(test_walkthrough PROPERTIES RESOURCE_LOCK exabot_sim_park_port)
# test_hybrid_walkthrough: the top README's "Hybrid navigation: teach and replay a mixed route",
# command for command (hybrid_teach.yaml keys p o n a w s m through a pseudo-terminal, then
# hybrid_replay.yaml with mission.autostart=replay; realtime simulator: about 60 s). The same
# fixed UDP port as test_walkthrough: the same lock.
exabot_add_gtest(test_hybrid_walkthrough SOURCES test_hybrid_walkthrough.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 240 LABELS walkthrough)
target_compile_definitions(test_hybrid_walkthrough PRIVATE EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>"
  EXABOT_MAP_TOOL="$<TARGET_FILE:exabot_map>")
target_link_libraries(test_hybrid_walkthrough PRIVATE util)
add_dependencies(test_hybrid_walkthrough exabot_executor exabot_map exabot_simulator_component exabot_robot_io_component
  exabot_teleop_component exabot_cmd_mux_component exabot_landmark_mapper_component exabot_landmark_navigator_component
  exabot_path_follower_component exabot_mission_component)
set_tests_properties(test_hybrid_walkthrough PROPERTIES RESOURCE_LOCK exabot_sim_park_port)
# test_runtime_parameters: exactly the parameters the component READMEs call changeable at run time
# are not read_only over the parameter services, and a set of one reaches the component.
exabot_add_component_test(test_runtime_parameters SOURCES test_runtime_parameters.cpp LIBS ${OpenCV_LIBS}
  COMPONENTS exabot_image_source_component exabot_cmd_mux_component exabot_path_follower_component
             exabot_landmark_navigator_component
  TIMEOUT 60)
# test_stalled_reader (issue 15): image_folder.yaml and two path_follower executors; one stopped
# 25 s then killed; the other keeps its rate and a new participant gets frames (about 45 s).
exabot_add_component_test(test_stalled_reader SOURCES test_stalled_reader.cpp
  COMPONENTS exabot_image_source_component exabot_path_follower_component TIMEOUT 120)
target_compile_definitions(test_stalled_reader PRIVATE EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>")
add_dependencies(test_stalled_reader exabot_executor)
