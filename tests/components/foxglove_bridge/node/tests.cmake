# The Foxglove bridge with the reference client from npm (included by ../CMakeLists.txt):
#   test_foxglove_bridge_node_client  FoxgloveClient lists, subscribes, decodes camera and /odom,
#                                     publishes a Twist that reaches /cmd_vel through cmd_mux
#   test_foxglove_bridge_node_stall   a topic off the allow-list is refused; a stalled client does
#                                     not delay the camera's DDS reader; its drops are logged
# Each starts an exabot_executor (compositions beside this file) and `node SCRIPT.mjs` from the
# build tree's node_web folder, where the fixture web_node (tests/web) installs the npm packages
# and where the scripts are copied, so that their imports resolve. Without node they are left out.
find_program(EXABOT_NODE_EXECUTABLE node)
if(NOT EXABOT_NODE_EXECUTABLE)
  message(STATUS "foxglove_bridge: node not found, the Node.js client tests are left out (tools/install_deps.sh)")
  return()
endif()
find_package(nlohmann_json 3 CONFIG REQUIRED)

set(_fox_node_dir ${CMAKE_CURRENT_LIST_DIR})
set(_fox_node_web ${EXABOT_NODE_WEB_DIR})
file(MAKE_DIRECTORY ${_fox_node_web})
foreach(script foxglove_client_test.mjs foxglove_stall_test.mjs)
  configure_file(${_fox_node_dir}/${script} ${_fox_node_web}/${script} COPYONLY)
endforeach()

foreach(t client stall)
  exabot_add_component_test(test_foxglove_bridge_node_${t}
    SOURCES ${_fox_node_dir}/test_foxglove_node_${t}.cpp
    LIBS nlohmann_json::nlohmann_json
    COMPONENTS exabot_foxglove_bridge_component exabot_simulator_component exabot_robot_io_component
               exabot_cmd_mux_component exabot_image_source_component
    TIMEOUT 90)
  target_compile_definitions(test_foxglove_bridge_node_${t} PRIVATE EXABOT_NODE_EXECUTABLE="${EXABOT_NODE_EXECUTABLE}")
  add_dependencies(test_foxglove_bridge_node_${t} exabot_executor)
  set_tests_properties(test_foxglove_bridge_node_${t} PROPERTIES FIXTURES_REQUIRED web_node)
endforeach()
