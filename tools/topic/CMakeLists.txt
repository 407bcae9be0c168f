# exabot_topic: list / info / type / find / echo / hz / bw / pub, like `ros2 topic`. Reuses the bag
# tool's generic DDS type and the message definitions generated from idl/.
#
# exabot_cdr_text: the CDR text layer of the ros2-style tools (no DDS): serialized messages to YAML
# and rclpy-style text, YAML to serialized messages, names typed on a command line
# (include/exabot/cdr_text/*.hpp). exabot_service links it too.
exabot_add_library(exabot_cdr_text SOURCES cdr_text.cpp ros_name.cpp PUBLIC_LIBS exabot_bag_ros2)
exabot_add_executable(exabot_topic SOURCES exabot_topic_main.cpp LIBS exabot_cdr_text exabot_bag_dds exabot_cli)
