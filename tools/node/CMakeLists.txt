# exabot_node: list / info of the nodes on the domain, like `ros2 node`. Its graph library
# (discovered endpoints joined with ros_discovery_info, ROS names of DDS topics) is shared with
# exabot_param and exabot_service.
exabot_add_library(exabot_ros_graph SOURCES ros_graph.cpp PUBLIC_LIBS exabot_bag_dds exabot_msgs
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
exabot_add_executable(exabot_node SOURCES exabot_node_main.cpp LIBS exabot_ros_graph exabot_cdr_text exabot_cli)
