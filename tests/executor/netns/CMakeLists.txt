# Two hosts on one machine: two exabot_executor processes in two network namespaces (made and
# removed by the test, which needs root; skipped otherwise) exchange camera frames over UDPv4.
# Uses the probe component of tests/executor/interop (added before this folder).
exabot_add_gtest(exabot_netns_test SOURCES netns_test.cpp LIBS exabot_testkit_core TIMEOUT 60)
target_include_directories(exabot_netns_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../interop)
add_dependencies(exabot_netns_test exabot_executor exabot_image_source_component)
if(TARGET exabot_interop_probe_component)
  add_dependencies(exabot_netns_test exabot_interop_probe_component)
endif()
# Creates network namespaces: never run at the same time as another instance of itself.
set_tests_properties(exabot_netns_test PROPERTIES RUN_SERIAL TRUE)
