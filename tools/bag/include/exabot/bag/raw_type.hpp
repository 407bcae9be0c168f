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
  explicit RawType(const std::string& dds_type_name);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace exabot::bag
