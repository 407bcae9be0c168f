#pragma once
// Fast DDS plumbing shared by record, play and the test publisher.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/attributes/WriterAttributes.h>

#include <cstdint>
#include <string>

#include "exabot/bag/ros2_profile.hpp"

namespace exabot::bag {

// A participant on domain_id with shared memory (segment_bytes, large enough for several
// 640x480 rgb8 frames: the 512 KB default is smaller than one) plus UDPv4 for other hosts.
// Throws std::runtime_error if Fast DDS refuses.
eprosima::fastdds::dds::DomainParticipant* create_participant(uint32_t domain_id, uint32_t shm_segment_bytes,
                                                              const std::string& name);
// Deletes the participant's contained entities and the participant.
void destroy_participant(eprosima::fastdds::dds::DomainParticipant* p);

// The writer QoS seen in discovery, as a ros2-profile QosProfile (history unknown, depth 0).
QosProfile qos_from_writer(const eprosima::fastrtps::WriterQos& q);
// A DataWriterQos reproducing profile (history unknown -> keep_last depth 10).
eprosima::fastdds::dds::DataWriterQos writer_qos_from_profile(const QosProfile& p);

// ROS_DOMAIN_ID from the environment, else 0. Throws std::invalid_argument if malformed.
uint32_t domain_from_env();

}  // namespace exabot::bag
