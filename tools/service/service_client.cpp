#include "service_client.hpp"

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/WriteParams.h>

#include "exabot/bag/raw_type.hpp"
#include "ros_graph.hpp"

namespace exabot::service {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

fdds::Topic* topic_for(fdds::DomainParticipant* p, const std::string& name, const std::string& type) {
  if (p->find_type(type).empty()) {
    fdds::TypeSupport ts(new bag::RawType(type));
    if (ts.register_type(p) != ReturnCode_t::RETCODE_OK) return nullptr;
  }
  if (auto* existing = dynamic_cast<fdds::Topic*>(p->lookup_topicdescription(name))) return existing;
  return p->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
}

}  // namespace

RawServiceClient::RawServiceClient(fdds::DomainParticipant* participant, std::string service,
                                   const std::string& ros_srv_type)
    : participant_(participant), service_(std::move(service)) {
  const auto types = rosgraph::service_dds_types(ros_srv_type);
  if (!types) throw ServiceClientError(service_ + ": '" + ros_srv_type + "' is not a service type like pkg/srv/Name");
  request_topic_ = topic_for(participant_, rosgraph::request_topic(service_), types->first);
  reply_topic_ = topic_for(participant_, rosgraph::reply_topic(service_), types->second);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (request_topic_ == nullptr || reply_topic_ == nullptr || publisher_ == nullptr || subscriber_ == nullptr) {
    throw ServiceClientError(service_ + ": Fast DDS refused the request/reply topics (" + types->first + ", " +
                             types->second + ")");
  }
  // rmw's default service QoS: reliable, volatile, keep_last 10.
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 10;
  wq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  wq.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 10;
  rq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  fdds::StatusMask reader_mask = fdds::StatusMask::data_available();
  reader_mask << fdds::StatusMask::subscription_matched();
  reader_ = subscriber_->create_datareader(reply_topic_, rq, this, reader_mask);
  writer_ = publisher_->create_datawriter(request_topic_, wq, this, fdds::StatusMask::publication_matched());
  if (reader_ == nullptr || writer_ == nullptr) {
    throw ServiceClientError(service_ + ": Fast DDS refused the request writer or the reply reader");
  }
}

RawServiceClient::~RawServiceClient() {
  if (writer_ != nullptr) {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
  }
  if (reader_ != nullptr) {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  if (publisher_ != nullptr) participant_->delete_publisher(publisher_);
  if (subscriber_ != nullptr) participant_->delete_subscriber(subscriber_);
  // Topics stay with the participant: another client of the same service may use them.
}

rtps::GUID_t RawServiceClient::request_writer_guid() const { return writer_->guid(); }
rtps::GUID_t RawServiceClient::reply_reader_guid() const { return reader_->guid(); }

std::size_t RawServiceClient::foreign_replies() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return foreign_;
}

std::size_t RawServiceClient::replies_naming_reader() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return naming_reader_;
}

void RawServiceClient::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reader_matches_ = status.current_count;
  }
  cv_.notify_all();
}

void RawServiceClient::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_matches_ = status.current_count;
  }
  cv_.notify_all();
}

void RawServiceClient::on_data_available(fdds::DataReader* reader) {
  bag::RawSample sample;
  fdds::SampleInfo info;
  const rtps::GUID_t request_writer = writer_->guid(), reply_reader = reader_->guid();
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    // The server names the request it answers: our reply reader's GUID (Humble) or our request
    // writer's (older servers), and the request's sequence number.
    const rtps::GUID_t& related = info.related_sample_identity.writer_guid();
    if (related != reply_reader && related != request_writer) {
      ++foreign_;
      continue;
    }
    if (related == reply_reader) ++naming_reader_;
    replies_.push_back(Reply{info.related_sample_identity.sequence_number(), std::move(sample.bytes)});
    while (replies_.size() > 100) replies_.pop_front();
  }
  cv_.notify_all();
}

bool RawServiceClient::wait_for_service(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return writer_matches_ > 0 && reader_matches_ > 0; });
}

std::optional<std::vector<uint8_t>> RawServiceClient::call(const std::vector<uint8_t>& request,
                                                           std::chrono::milliseconds timeout) {
  bag::RawSample sample{request};
  rtps::WriteParams params;
  // Tells the server which reader the reply is for (rmw_fastrtps: the client's response reader).
  params.related_sample_identity().writer_guid(reader_->guid());
  if (!writer_->write(&sample, params)) throw ServiceClientError(service_ + ": the request could not be written");
  const rtps::SequenceNumber_t sequence = params.sample_identity().sequence_number();
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<std::vector<uint8_t>> out;
  cv_.wait_for(lock, timeout, [&] {
    for (auto it = replies_.begin(); it != replies_.end(); ++it) {
      if (it->sequence == sequence) {
        out = std::move(it->bytes);
        replies_.erase(it);
        return true;
      }
    }
    return false;
  });
  return out;
}

}  // namespace exabot::service
