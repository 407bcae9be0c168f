# The operator page (components/foxglove_bridge/web/index.html; included by ../CMakeLists.txt):
#   foxglove_bridge_page_cdr         the page's CDR reader/writer against the Foxglove reference
#                                    codec @foxglove/rosmsg2-serialization (node, no bridge)
#   test_foxglove_bridge_operator_page  headless Chromium loads the page from the bridge against a
#                                    simulated mission (operator_page_sim.yaml): screenshot with a
#                                    camera picture, status text, no console errors, phone width;
#                                    Start teach, Start path edge (the path follower's overlay
#                                    shown), the pad drives, STOP stops (/cmd_vel, /sim/ground_truth)
# The scripts are copied into the build tree's node_web folder (fixture web_node installs the npm
# packages there; tests/web copies cdp.mjs there), so that their imports resolve. Without node or
# Chromium they are left out.
find_program(EXABOT_NODE_EXECUTABLE node)
find_program(EXABOT_CHROMIUM_EXECUTABLE NAMES chromium chromium-browser)
if(NOT EXABOT_NODE_EXECUTABLE)
  message(STATUS "foxglove_bridge: node not found, the operator page tests are left out (tools/install_deps.sh)")
  return()
endif()
find_package(nlohmann_json 3 CONFIG REQUIRED)

set(_fox_page_dir ${CMAKE_CURRENT_LIST_DIR})  # this file's folder (page/), also when included
set(_fox_page_web ${EXABOT_NODE_WEB_DIR})  # the top CMakeLists.txt: build/node_web
file(MAKE_DIRECTORY ${_fox_page_web})
foreach(script page_cdr_check.mjs operator_page_check.mjs operator_page_reconnect.mjs)
  configure_file(${_fox_page_dir}/${script} ${_fox_page_web}/${script} COPYONLY)
endforeach()

add_test(NAME foxglove_bridge_page_cdr
  COMMAND ${EXABOT_NODE_EXECUTABLE} page_cdr_check.mjs ${PROJECT_SOURCE_DIR}/components/foxglove_bridge/web/index.html
  WORKING_DIRECTORY ${_fox_page_web})
set_tests_properties(foxglove_bridge_page_cdr PROPERTIES FIXTURES_REQUIRED web_node TIMEOUT 60)

if(NOT EXABOT_CHROMIUM_EXECUTABLE)
  message(STATUS "foxglove_bridge: chromium not found, the operator page's browser test is left out")
  return()
endif()
exabot_add_component_test(test_foxglove_bridge_operator_page
  SOURCES ${_fox_page_dir}/test_operator_page.cpp
  LIBS nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc
  COMPONENTS exabot_foxglove_bridge_component exabot_simulator_component exabot_robot_io_component
             exabot_cmd_mux_component exabot_mission_component exabot_path_follower_component
  TIMEOUT 120)
target_compile_definitions(test_foxglove_bridge_operator_page PRIVATE EXABOT_NODE_EXECUTABLE="${EXABOT_NODE_EXECUTABLE}")
add_dependencies(test_foxglove_bridge_operator_page exabot_executor)
set_tests_properties(test_foxglove_bridge_operator_page PROPERTIES FIXTURES_REQUIRED web_node
  ENVIRONMENT_MODIFICATION "CHROMIUM=set:${EXABOT_CHROMIUM_EXECUTABLE}")
