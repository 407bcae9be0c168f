exabot_add_gtest(test_exabot_topic SOURCES test_topic.cpp TIMEOUT 120)
target_compile_definitions(test_exabot_topic PRIVATE
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>" EXABOT_TOPIC="$<TARGET_FILE:exabot_topic>")
add_dependencies(test_exabot_topic exabot_executor exabot_topic exabot_image_source_component)
