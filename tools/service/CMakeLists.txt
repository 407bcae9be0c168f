# exabot_service: list / type / call of ROS 2 services, like `ros2 service`. Its client
# (exabot_service_client: raw Fast DDS on rmw_fastrtps' request/reply mapping, bytes in and out)
# is exabot_param's too.
exabot_add_library(exabot_service_client SOURCES service_client.cpp PUBLIC_LIBS exabot_ros_graph
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
exabot_add_executable(exabot_service SOURCES exabot_service_main.cpp
  LIBS exabot_service_client exabot_cdr_text exabot_cli)
