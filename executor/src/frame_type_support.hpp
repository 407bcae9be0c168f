#pragma once
// A type support that declares an unbounded message type (sensor_msgs/Image) bounded by a
// maximum serialized size, so that Fast DDS may deliver it by data sharing: the writer
// serializes each frame once into a shared-memory pool and readers on the same host
// deserialize it straight from there. Nothing changes on the wire: readers elsewhere (other
// hosts, other vendors, ROS 2 tools) still get it over the transports, and the type name and
// CDR layout stay those of the wrapped type.
//
// Why: Fast DDS fragments every sample at the smallest maximum message size of the
// participant's transports (64 KB with UDPv4 present), so a 900 KB frame crossed the
// transport as ~15 fragments, each with its own copy and wake-up. Data sharing
// needs a bounded type; this wrapper provides the bound. A sample larger than the bound is
// refused by serialize() (the write fails and is counted by the publisher), never truncated.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <memory>

namespace exabot::detail {

class BoundedFrameTypeSupport : public eprosima::fastdds::dds::TopicDataType {
 public:
  // Takes ownership of `inner`; max_serialized_bytes includes the 4-byte encapsulation header.
  BoundedFrameTypeSupport(eprosima::fastdds::dds::TopicDataType* inner, uint32_t max_serialized_bytes)
      : inner_(inner) {
    setName(inner_->getName());
    m_typeSize = max_serialized_bytes;
    m_isGetKeyDefined = inner_->m_isGetKeyDefined;
    auto_fill_type_object(inner_->auto_fill_type_object());
    auto_fill_type_information(inner_->auto_fill_type_information());
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (inner_->getSerializedSizeProvider(data)() > m_typeSize) return false;
    return inner_->serialize(data, payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    return inner_->deserialize(payload, data);
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_->getSerializedSizeProvider(data);
  }
  void* createData() override { return inner_->createData(); }
  void deleteData(void* data) override { inner_->deleteData(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    return inner_->getKey(data, handle, force_md5);
  }
  bool is_bounded() const override { return true; }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner_;
};

}  // namespace exabot::detail
