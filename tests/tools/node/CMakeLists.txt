exabot_add_gtest(test_exabot_node SOURCES test_node.cpp LIBS exabot_service_client exabot_testkit TIMEOUT 120)
target_compile_definitions(test_exabot_node PRIVATE
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>" EXABOT_NODE="$<TARGET_FILE:exabot_node>")
add_dependencies(test_exabot_node exabot_executor exabot_node exabot_image_source_component)
