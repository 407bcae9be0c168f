#pragma once
// A Fast DDS type that carries any message as its serialized bytes, so that the recorder and
// the player handle every topic of every vendor without compile-time types. The bytes include
// the 4-byte encapsulation header (XCDR1 little-endian: 00 01 00 00), exactly what MCAP's
// ros2 profile stores.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace exabot::bag {

struct RawSample {
  std::vector<uint8_t> bytes;  // encapsulation header + CDR body
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // dds_type_name as announced in discovery, e.g. "sensor_msgs::msg::dds_::Image_".
  // bound_bytes > 0 declares the type bounded by that many serialized bytes, so that a READER of
  // it on this host may take samples by data sharing from a bounded writer's pool (the
  // executor's camera frames: executor/src/frame_type_support.hpp) instead of as ~15 UDP
  // fragments per 640x480 frame. Only for readers: a bounded writer would need preallocated
  // pools of that size.
  explicit RawType(const std::string& dds_type_name, uint32_t bound_bytes = 0);
  bool is_bounded() const override { return bounded_; }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;

 private:
  bool bounded_ = false;
};

// The bound under which the executor sends sensor_msgs/Image by data sharing (8 MiB, as
// executor/src/runtime.hpp's kFrameMaxSerializedBytes), for RawType readers of camera topics.
inline constexpr uint32_t kFrameBoundBytes = 8u * 1024u * 1024u;
inline constexpr const char* kImageDdsType = "sensor_msgs::msg::dds_::Image_";

}  // namespace exabot::bag
