exabot_add_gtest(test_exabot_service SOURCES test_service.cpp LIBS exabot_service_client exabot_testkit TIMEOUT 150)
target_include_directories(test_exabot_service PRIVATE ${PROJECT_SOURCE_DIR}/tools/service)
target_compile_definitions(test_exabot_service PRIVATE
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>" EXABOT_SERVICE="$<TARGET_FILE:exabot_service>")
add_dependencies(test_exabot_service exabot_executor exabot_service exabot_image_source_component)
