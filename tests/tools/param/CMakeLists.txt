exabot_add_gtest(test_exabot_param_text SOURCES test_param_text.cpp LIBS exabot_param_client)
exabot_add_gtest(test_exabot_param SOURCES test_param.cpp LIBS exabot_testkit TIMEOUT 150)
target_compile_definitions(test_exabot_param PRIVATE
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>" EXABOT_PARAM="$<TARGET_FILE:exabot_param>")
add_dependencies(test_exabot_param exabot_executor exabot_param exabot_image_source_component)
