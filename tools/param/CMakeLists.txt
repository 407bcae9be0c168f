# exabot_param: list / get / set / describe / dump of node parameters, like `ros2 param`, over the
# rcl_interfaces parameter services with tools/service's raw client.
exabot_add_library(exabot_param_client SOURCES param_client.cpp param_text.cpp
  PUBLIC_LIBS exabot_service_client exabot_cli yaml-cpp INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
exabot_add_executable(exabot_param SOURCES exabot_param_main.cpp LIBS exabot_param_client exabot_cdr_text exabot_cli)
