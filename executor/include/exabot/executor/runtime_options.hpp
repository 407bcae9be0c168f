#pragma once
// Executor-wide settings of a composition (the top level of its YAML).
#include <string>

namespace exabot {

struct RuntimeOptions {
  std::string name = "exabot_executor";  // DDS participant name
  int domain_id = 0;                      // ROS_DOMAIN_ID overrides the file
  int threads = 2;                        // executor threads for callbacks, 1..64
  // "camera": UDPv4 (4 MiB socket buffers), and sensor_msgs/Image topics of the camera QoS
  // preset by Fast DDS data sharing between processes of one host (no SHM transport: see
  // runtime.cpp, a stopped process broke discovery for the whole host through it);
  // "default": Fast DDS built-in transports (512 KiB shared memory segment);
  // "udp": UDPv4 only (other hosts; also used in tests between network namespaces);
  // "shm": shared memory only.
  std::string transport = "camera";
  bool use_sim_time = false;
  std::string discovery_server;  // "IP:PORT" of a Fast DDS discovery server; empty = multicast
  bool announce_ros_graph = true;
};

}  // namespace exabot
