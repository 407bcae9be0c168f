#pragma once
// Naming and QoS conventions of the MCAP "ros2" profile, as rosbag2 writes them.
// Middleware-free: the DDS side converts Fast DDS QoS to and from QosProfile.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::bag {

// "rt/camera/image_raw" -> "/camera/image_raw"; nullopt for non-ROS topics.
std::optional<std::string> ros_topic_from_dds(const std::string& dds_topic);
// "/camera/image_raw" or "camera/image_raw" -> "rt/camera/image_raw".
std::string dds_topic_from_ros(const std::string& ros_topic);
// "sensor_msgs::msg::dds_::Image_" -> "sensor_msgs/msg/Image"; nullopt if not that pattern.
std::optional<std::string> ros_type_from_dds(const std::string& dds_type);
// "sensor_msgs/msg/Image" -> "sensor_msgs::msg::dds_::Image_"; throws std::invalid_argument.
std::string dds_type_from_ros(const std::string& ros_type);

// rmw QoS enums with the integer values rosbag2 (Humble) stores.
enum class QosHistory : int { system_default = 0, keep_last = 1, keep_all = 2, unknown = 3 };
enum class QosReliability : int { system_default = 0, reliable = 1, best_effort = 2, unknown = 3 };
enum class QosDurability : int { system_default = 0, transient_local = 1, volatile_ = 2, unknown = 3 };
enum class QosLiveliness : int { system_default = 0, automatic = 1, manual_by_topic = 3, unknown = 4 };

struct QosDuration {
  // DDS infinite duration, which rosbag2 Humble writes for "no deadline/lifespan".
  static constexpr int64_t kInfiniteSec = 2147483647;
  static constexpr uint32_t kInfiniteNsec = 4294967295U;
  int64_t sec = kInfiniteSec;
  uint32_t nsec = kInfiniteNsec;
  bool operator==(const QosDuration&) const = default;
};

// One writer's offered QoS. Discovery does not carry history/depth, so a recorded profile has
// history unknown and depth 0, as in rosbag2.
struct QosProfile {
  QosHistory history = QosHistory::unknown;
  uint32_t depth = 0;  // samples kept for keep_last, [0, 100000]
  QosReliability reliability = QosReliability::reliable;
  QosDurability durability = QosDurability::volatile_;
  QosDuration deadline;
  QosDuration lifespan;
  QosLiveliness liveliness = QosLiveliness::automatic;
  QosDuration liveliness_lease_duration;
  bool avoid_ros_namespace_conventions = false;
  bool operator==(const QosProfile&) const = default;
};

class QosParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The `offered_qos_profiles` channel metadata string: a YAML list of maps with integer enums.
std::string qos_profiles_to_yaml(const std::vector<QosProfile>& profiles);
// Accepts integer enums (Humble) and the lower-case names Jazzy writes ("reliable", ...).
// Throws QosParseError naming the key.
std::vector<QosProfile> qos_profiles_from_yaml(const std::string& yaml);

}  // namespace exabot::bag
