# teleop over real Fast DDS (ROS_DOMAIN_ID 83).
exabot_add_gtest(test_teleop_component SOURCES test_teleop_component.cpp LIBS exabot_runtime TIMEOUT 60)
target_include_directories(test_teleop_component PRIVATE ${PROJECT_SOURCE_DIR}/tests/components/landmark_mapper)
target_compile_definitions(test_teleop_component PRIVATE EXABOT_TELEOP_LIB="$<TARGET_FILE:exabot_teleop_component>")
add_dependencies(test_teleop_component exabot_teleop_component)
target_compile_definitions(test_teleop_component PRIVATE EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>")
target_link_libraries(test_teleop_component PRIVATE util)
add_dependencies(test_teleop_component exabot_executor)
