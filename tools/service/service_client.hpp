#pragma once
// A ROS 2 service client on raw Fast DDS, written from the request/reply mapping of
// rmw_fastrtps (ROS 2's default), independent of the executor's own service code:
//   - requests go to the DDS topic "rq/<service>Request" (type <pkg>::srv::dds_::<Name>_Request_),
//     replies come on "rr/<service>Reply" (<pkg>::srv::dds_::<Name>_Response_); both reliable,
//     volatile, keep_last 10 (rmw's services default QoS);
//   - a request is written with WriteParams whose related_sample_identity.writer_guid is this
//     client's reply reader GUID (so that a server knows which reader the reply is for); the
//     write returns the request's sample identity (request writer GUID + sequence number);
//   - a server replies with related_sample_identity = that request's sample identity, its writer
//     GUID replaced by the client's reply reader GUID when the request named one (rmw_fastrtps
//     since Galactic, ROS 2 Humble's: custom_service_info.hpp, ServiceListener) or left as the
//     request writer's (older servers). So the client keeps the replies whose related writer GUID
//     is its reply reader's or its request writer's and whose sequence number is the request's
//     (custom_client_info.hpp, ClientListener); every other reply on the topic is another client's.
// Bytes in and out are serialized CDR with the 4-byte encapsulation header (exabot::bag::RawType).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/rtps/common/Guid.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::service {

class ServiceClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RawServiceClient : public eprosima::fastdds::dds::DataReaderListener,
                         public eprosima::fastdds::dds::DataWriterListener {
 public:
  // `service`: absolute ROS name ("/landmark_navigator/get_parameters"); `ros_srv_type`:
  // "rcl_interfaces/srv/GetParameters". `participant` must outlive the client. Throws
  // ServiceClientError naming the service when the type text or a DDS entity is refused.
  RawServiceClient(eprosima::fastdds::dds::DomainParticipant* participant, std::string service,
                   const std::string& ros_srv_type);
  ~RawServiceClient() override;
  RawServiceClient(const RawServiceClient&) = delete;
  RawServiceClient& operator=(const RawServiceClient&) = delete;

  // True once the request writer matches a request reader and the reply reader a reply writer
  // (rmw's "service is available"); waits up to `timeout`.
  bool wait_for_service(std::chrono::milliseconds timeout);
  // Sends `request` and waits up to `timeout` for its reply; nullopt when none came.
  std::optional<std::vector<uint8_t>> call(const std::vector<uint8_t>& request, std::chrono::milliseconds timeout);

  const std::string& service() const { return service_; }
  eprosima::fastrtps::rtps::GUID_t request_writer_guid() const;
  eprosima::fastrtps::rtps::GUID_t reply_reader_guid() const;
  // Replies taken that belonged to another client (or another request): dropped.
  std::size_t foreign_replies() const;
  // Replies kept whose related identity named this client's reply reader (as Humble's servers
  // write it) rather than its request writer.
  std::size_t replies_naming_reader() const;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;

 private:
  struct Reply {
    eprosima::fastrtps::rtps::SequenceNumber_t sequence;
    std::vector<uint8_t> bytes;
  };
  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::string service_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* request_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* reply_topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  int writer_matches_ = 0, reader_matches_ = 0;
  std::deque<Reply> replies_;
  std::size_t foreign_ = 0, naming_reader_ = 0;
};

}  // namespace exabot::service
