# foxglove_bridge: the core without sockets or DDS; the WebSocket server with real clients on
# localhost (no DDS); the component over real Fast DDS (a claimed domain: exabot/testkit) with a
# real WebSocket client. The C++ test client (ws_test_client.cpp, websocketpp's client) is
# C++17 like the server.
find_path(EXABOT_WEBSOCKETPP_INCLUDE websocketpp/client.hpp REQUIRED)
find_path(EXABOT_ASIO_INCLUDE asio.hpp REQUIRED)
add_library(exabot_foxglove_ws_test_client STATIC ws_test_client.cpp)
target_include_directories(exabot_foxglove_ws_test_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(exabot_foxglove_ws_test_client SYSTEM PRIVATE ${EXABOT_WEBSOCKETPP_INCLUDE} ${EXABOT_ASIO_INCLUDE})
target_compile_definitions(exabot_foxglove_ws_test_client PRIVATE ASIO_STANDALONE)
target_link_libraries(exabot_foxglove_ws_test_client PUBLIC Threads::Threads)
exabot_target_defaults(exabot_foxglove_ws_test_client)
set_source_files_properties(ws_test_client.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")

exabot_add_gtest(test_foxglove_bridge_core SOURCES test_foxglove_bridge_core.cpp
  LIBS exabot_foxglove_bridge_core nlohmann_json::nlohmann_json TIMEOUT 30)
exabot_add_gtest(test_foxglove_bridge_server SOURCES test_foxglove_bridge_server.cpp
  LIBS exabot_foxglove_bridge_core exabot_foxglove_ws_test_client exabot_testkit_core nlohmann_json::nlohmann_json TIMEOUT 60)
exabot_add_component_test(test_foxglove_bridge_component SOURCES test_foxglove_bridge_component.cpp
  LIBS exabot_foxglove_ws_test_client exabot_service_client nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  COMPONENTS exabot_foxglove_bridge_component exabot_image_source_component TIMEOUT 90)
target_compile_definitions(test_foxglove_bridge_component PRIVATE
  EXABOT_FOXGLOVE_BRIDGE_LIB="$<TARGET_FILE:exabot_foxglove_bridge_component>"
  EXABOT_IMAGE_SOURCE_LIB="$<TARGET_FILE:exabot_image_source_component>")

# The Node.js tests with @foxglove/ws-protocol and the benchmark (tests/components/foxglove_bridge/node/).
include(${CMAKE_CURRENT_SOURCE_DIR}/node/tests.cmake OPTIONAL)
# The operator page tests (Node.js, headless Chromium): tests/components/foxglove_bridge/page/.
include(${CMAKE_CURRENT_SOURCE_DIR}/page/tests.cmake OPTIONAL)
