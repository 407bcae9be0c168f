# Tests of tools/bag (MCAP library, ros2 profile, record/play end to end, Node.js readers).
exabot_add_gtest(test_bag_mcap SOURCES test_mcap.cpp LIBS exabot_bag_mcap TIMEOUT 60)
exabot_add_gtest(test_bag_ros2_profile SOURCES test_ros2_profile.cpp LIBS exabot_bag_ros2 TIMEOUT 30)
exabot_add_gtest(test_bag_record_play SOURCES test_record_play.cpp
  LIBS exabot_testkit_core exabot_bag_dds exabot_bag_testing yaml-cpp TIMEOUT 120)
add_dependencies(test_bag_record_play exabot_bag exabot_bag_test_pub)

# Node.js readers: a fixture installs the npm packages into the build tree once.
set(_node_dir ${PROJECT_BINARY_DIR}/node_test)
file(MAKE_DIRECTORY ${_node_dir})
configure_file(node/decode_mcap.mjs ${_node_dir}/decode_mcap.mjs COPYONLY)
add_test(NAME bag_npm_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/node/npm_setup.sh ${_node_dir})
set_tests_properties(bag_npm_install PROPERTIES FIXTURES_SETUP bag_node TIMEOUT 300)
exabot_add_gtest(test_bag_node_reader SOURCES test_node_reader.cpp
  LIBS exabot_testkit_core exabot_bag_mcap exabot_bag_ros2 exabot_bag_testing yaml-cpp TIMEOUT 120)
add_dependencies(test_bag_node_reader exabot_bag exabot_bag_test_pub)
set_tests_properties(test_bag_node_reader PROPERTIES FIXTURES_REQUIRED bag_node)

# A composition recorded and played into a second executor (needs the executor and its test
# components).
if(TARGET exabot_test_components_component)
  exabot_add_gtest(test_bag_executor_roundtrip SOURCES test_executor_roundtrip.cpp
    LIBS exabot_testkit_core exabot_bag_mcap exabot_runtime exabot_test_components_component TIMEOUT 120)
  target_compile_definitions(test_bag_executor_roundtrip PRIVATE
    EXABOT_TEST_COMPONENTS_LIB="$<TARGET_FILE:exabot_test_components_component>"
    EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>"
    EXABOT_BAG="$<TARGET_FILE:exabot_bag>")
  add_dependencies(test_bag_executor_roundtrip exabot_executor exabot_bag)
endif()
