#pragma once
// A ROS 2 service server of the tests, on raw Fast DDS, written from rmw_fastrtps' request/reply
// mapping (not from the executor's service code): reads "rq/<service>Request", answers on
// "rr/<service>Reply" with WriteParams.related_sample_identity = the request's sample identity
// whose writer GUID is, as Humble's rmw_fastrtps writes it, the reader the request names in its
// related_sample_identity.writer_guid (the client's reply reader), or (Identity::request_writer)
// left as the request writer's, as servers before Galactic did. It answers once its reply writer
// has matched that reader, and records what it saw of each request so that tests check the
// client's side of the mapping.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/WriteParams.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "exabot/bag/raw_type.hpp"

namespace exabot::testing {

class RawServiceServer : public eprosima::fastdds::dds::DataReaderListener,
                         public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Handler = std::function<std::vector<uint8_t>(const std::vector<uint8_t>& request)>;
  struct Seen {
    eprosima::fastrtps::rtps::SampleIdentity sample_identity;   // request writer GUID + sequence
    eprosima::fastrtps::rtps::GUID_t reply_reader;              // related_sample_identity.writer_guid
    std::vector<uint8_t> bytes;
  };

  enum class Identity { reply_reader, request_writer };

  // `service` "/node/name"; DDS types as rmw names them ("pkg::srv::dds_::Name_Request_").
  // decoy: before each real reply, also write one whose related identity names another writer
  // (a reply for some other client), which a client must drop.
  RawServiceServer(eprosima::fastdds::dds::DomainParticipant* p, const std::string& service,
                   const std::string& request_type, const std::string& reply_type, Handler handler, bool decoy = false,
                   Identity identity = Identity::reply_reader)
      : participant_(p), handler_(std::move(handler)), decoy_(decoy), identity_(identity) {
    namespace fdds = eprosima::fastdds::dds;
    for (const auto& t : {request_type, reply_type}) {
      if (p->find_type(t).empty()) fdds::TypeSupport(new bag::RawType(t)).register_type(p);
    }
    request_topic_ = p->create_topic("rq" + service + "Request", request_type, fdds::TOPIC_QOS_DEFAULT);
    reply_topic_ = p->create_topic("rr" + service + "Reply", reply_type, fdds::TOPIC_QOS_DEFAULT);
    pub_ = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub_ = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 10;
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 10;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    writer_ = pub_->create_datawriter(reply_topic_, wq, this, fdds::StatusMask::publication_matched());
    reader_ = sub_->create_datareader(request_topic_, rq, this, fdds::StatusMask::data_available());
    worker_ = std::thread([this] { serve(); });
  }
  ~RawServiceServer() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
    reader_->set_listener(nullptr);
    writer_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
    pub_->delete_datawriter(writer_);
    participant_->delete_subscriber(sub_);
    participant_->delete_publisher(pub_);
    participant_->delete_topic(request_topic_);
    participant_->delete_topic(reply_topic_);
  }

  std::vector<Seen> seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    bag::RawSample s;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.push_back(Seen{info.sample_identity, info.related_sample_identity.writer_guid(), s.bytes});
    }
    cv_.notify_all();
  }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle);
    if (status.current_count_change > 0) matched_.insert(guid);
    else if (status.current_count_change < 0) matched_.erase(guid);
    cv_.notify_all();
  }

 private:
  void serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      cv_.wait(lock, [&] { return stop_ || !pending_.empty(); });
      if (stop_) return;
      Seen req = pending_.front();
      pending_.pop_front();
      seen_.push_back(req);
      // rmw_fastrtps waits for the client's reply reader before it answers (a volatile reply
      // written before the match would be lost).
      cv_.wait_for(lock, std::chrono::seconds(5), [&] { return stop_ || matched_.count(req.reply_reader) > 0; });
      if (stop_) return;
      lock.unlock();
      bag::RawSample reply{handler_(req.bytes)};
      if (decoy_) {
        eprosima::fastrtps::rtps::WriteParams other;
        auto id = req.sample_identity;
        id.writer_guid().entityId.value[0] ^= 0x5a;  // the same sequence number, another writer
        other.related_sample_identity(id);
        bag::RawSample junk{{0x00, 0x01, 0x00, 0x00}};
        writer_->write(&junk, other);
      }
      eprosima::fastrtps::rtps::WriteParams params;
      auto answered = req.sample_identity;
      if (identity_ == Identity::reply_reader && req.reply_reader != eprosima::fastrtps::rtps::GUID_t::unknown()) {
        answered.writer_guid() = req.reply_reader;
      }
      params.related_sample_identity(answered);
      writer_->write(&reply, params);
      lock.lock();
    }
  }

  eprosima::fastdds::dds::DomainParticipant* participant_;
  Handler handler_;
  bool decoy_;
  Identity identity_;
  eprosima::fastdds::dds::Topic* request_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* reply_topic_ = nullptr;
  eprosima::fastdds::dds::Publisher* pub_ = nullptr;
  eprosima::fastdds::dds::Subscriber* sub_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Seen> pending_;
  std::vector<Seen> seen_;
  std::set<eprosima::fastrtps::rtps::GUID_t> matched_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace exabot::testing
