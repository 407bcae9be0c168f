#include "exabot/bag/dds_support.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace exabot::bag {

namespace dds = eprosima::fastdds::dds;

dds::DomainParticipant* create_participant(uint32_t domain_id, uint32_t shm_segment_bytes, const std::string& name) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(shm_segment_bytes);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  // 4 MiB socket buffers, as the executor's: a 640x480 rgb8 frame arrives over UDP as ~15
  // datagrams of 64 KB at once, and the 208 KiB kernel default drops most of a burst (measured:
  // camera frames from a UDP-only executor at 1.6 Hz of 10 with the default).
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  qos.transport().send_socket_buffer_size = 4 * 1024 * 1024;
  qos.transport().listen_socket_buffer_size = 4 * 1024 * 1024;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(shm);
  qos.transport().user_transports.push_back(udp);
  auto* p = dds::DomainParticipantFactory::get_instance()->create_participant(domain_id, qos);
  if (p == nullptr) throw std::runtime_error("Fast DDS could not create a participant on domain " + std::to_string(domain_id));
  return p;
}

void destroy_participant(dds::DomainParticipant* p) {
  if (p == nullptr) return;
  p->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

namespace {
QosDuration to_duration(const eprosima::fastrtps::Duration_t& d) {
  QosDuration out;
  out.sec = d.seconds;
  out.nsec = d.nanosec;
  return out;
}
eprosima::fastrtps::Duration_t from_duration(const QosDuration& d) {
  if (d == QosDuration{}) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(d.sec), d.nsec);
}
}  // namespace

QosProfile qos_from_writer(const eprosima::fastrtps::WriterQos& q) {
  QosProfile p;
  p.history = QosHistory::unknown;
  p.depth = 0;
  p.reliability = q.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS ? QosReliability::reliable
                                                                         : QosReliability::best_effort;
  p.durability = q.m_durability.kind == dds::VOLATILE_DURABILITY_QOS ? QosDurability::volatile_
                                                                      : QosDurability::transient_local;
  p.deadline = to_duration(q.m_deadline.period);
  p.lifespan = to_duration(q.m_lifespan.duration);
  p.liveliness = q.m_liveliness.kind == dds::MANUAL_BY_TOPIC_LIVELINESS_QOS ? QosLiveliness::manual_by_topic
                                                                             : QosLiveliness::automatic;
  p.liveliness_lease_duration = to_duration(q.m_liveliness.lease_duration);
  return p;
}

dds::DataWriterQos writer_qos_from_profile(const QosProfile& p) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  if (p.history == QosHistory::keep_all) {
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  } else {
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = (p.history == QosHistory::keep_last && p.depth > 0) ? static_cast<int32_t>(p.depth) : 10;
  }
  q.reliability().kind =
      p.reliability == QosReliability::best_effort ? dds::BEST_EFFORT_RELIABILITY_QOS : dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = p.durability == QosDurability::transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                        : dds::VOLATILE_DURABILITY_QOS;
  q.deadline().period = from_duration(p.deadline);
  q.lifespan().duration = from_duration(p.lifespan);
  q.liveliness().kind =
      p.liveliness == QosLiveliness::manual_by_topic ? dds::MANUAL_BY_TOPIC_LIVELINESS_QOS : dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = from_duration(p.liveliness_lease_duration);
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

uint32_t domain_from_env() {
  const char* v = std::getenv("ROS_DOMAIN_ID");
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const long d = std::strtol(v, &end, 10);
  if (*end != '\0' || d < 0 || d > 232) throw std::invalid_argument(std::string("ROS_DOMAIN_ID='") + v + "' is not an integer in [0, 232]");
  return static_cast<uint32_t>(d);
}

}  // namespace exabot::bag
