#pragma once
// Quality of service as ROS 2 names it. Components ask for a preset; the composition may
// override it per topic (preset, reliability, durability, depth).
#include <cstdint>
#include <string>

namespace exabot {

struct QoS {
  enum class Reliability { Reliable, BestEffort };
  enum class Durability { Volatile, TransientLocal };

  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
  int32_t depth = 10;  // KEEP_LAST depth, samples
  // Readers of this topic are BEST_EFFORT even though the writer is RELIABLE (camera preset).
  bool best_effort_readers = false;
  // Large frames (sensor_msgs/Image) go by Fast DDS data sharing between processes of one host
  // when the participant has shared memory (transport camera or shm); see frame_type_support.hpp.
  bool data_sharing = false;

  // ROS 2 rmw_qos_profile_default: KEEP_LAST 10, RELIABLE, VOLATILE.
  static QoS default_profile() { return QoS{}; }
  // ROS 2 rmw_qos_profile_sensor_data: KEEP_LAST 5, BEST_EFFORT, VOLATILE.
  static QoS sensor_data() { return QoS{Reliability::BestEffort, Durability::Volatile, 5, false, false}; }
  // Camera frames: a RELIABLE writer with a short history, so that both RELIABLE readers
  // (RViz image displays) and BEST_EFFORT sensor_data readers match it; our own readers are
  // BEST_EFFORT (a late frame is worth less than the next one) with depth 2.
  static QoS camera() { return QoS{Reliability::Reliable, Durability::Volatile, 2, true, true}; }
  // Latched state that late joiners need (maps, mission status).
  static QoS transient_local(int32_t depth = 1) {
    return QoS{Reliability::Reliable, Durability::TransientLocal, depth, false, false};
  }

  // "default" | "sensor_data" | "camera" | "transient_local"; throws std::invalid_argument.
  static QoS from_preset(const std::string& name);
  std::string describe() const;
};

}  // namespace exabot
