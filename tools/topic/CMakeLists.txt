# exabot_topic: list / echo / hz, like `ros2 topic`. Reuses the bag tool's generic DDS type and
# the message definitions generated from idl/.
exabot_add_library(exabot_topic_print SOURCES cdr_printer.cpp PUBLIC_LIBS exabot_bag_ros2
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
exabot_add_executable(exabot_topic SOURCES exabot_topic_main.cpp LIBS exabot_topic_print exabot_bag_dds exabot_cli)
