// Services and clients on the request/reply mapping of rmw_fastrtps (ROS 2's default
// middleware), so that ROS 2 tools and nodes talk to ours (executor/README.md, "Services"):
// - a service NAME uses the topics rq/NAMERequest (type <pkg>::srv::dds_::<Srv>_Request_) and
//   rr/NAMEReply (<Srv>_Response_), QoS reliable, volatile, keep_last 10;
// - a client writes a request with WriteParams whose related_sample_identity.writer_guid is
//   the GUID of its reply reader; the request's id is its sample identity (request writer GUID,
//   sequence number);
// - the server takes the request's sample identity and, when the request's related sample
//   identity names a writer GUID, puts that GUID (the client's reply reader) in its place; the
//   reply is written with that identity as its related_sample_identity;
// - a client keeps a reply whose related sample identity's writer GUID is its reply reader's or
//   its request writer's (a server that does not know reply reader GUIDs answers with the
//   request's own identity), and finds its request by the sequence number.
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/WriteParams.h>

#include "exabot/executor/service.hpp"
#include "runtime.hpp"

namespace exabot::detail {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::rtps::WriteParams;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {

// ROS 2's rmw_qos_profile_services_default.
QoS services_qos() { return QoS{QoS::Reliability::Reliable, QoS::Durability::Volatile, 10, false, false}; }
// Payloads allocated as needed and reused: the rcl_interfaces types have unbounded sequences,
// whose bounded stand-ins (fastddsgen: 100 elements of 255-character strings) make MBs per
// sample, which a preallocating history would reserve (and zero) at creation, for every
// component's parameter services.
dds::DataWriterQos service_writer_qos() {
  dds::DataWriterQos q = to_writer_qos(services_qos());
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}
dds::DataReaderQos service_reader_qos() {
  dds::DataReaderQos q = to_reader_qos(services_qos());
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

std::string request_topic(const std::string& service) { return "rq" + service + "Request"; }
std::string reply_topic(const std::string& service) { return "rr" + service + "Reply"; }

// How long a server waits for its reply writer to match the reader of a client it has just
// heard from (discovery is not symmetric: the client may see us before we see it).
constexpr auto kReplyMatchWait = std::chrono::seconds(2);

// The request a server callback of this thread is handling (ServiceImpl::drain).
struct CurrentRequest {
  std::weak_ptr<ServiceImpl> service;
  const ServiceImpl::Request* request = nullptr;
  bool deferred = false;
};
thread_local CurrentRequest* g_current = nullptr;

}  // namespace

struct DeferredReply {
  std::weak_ptr<ServiceImpl> service;
  SampleIdentity id;
  GUID_t reply_reader;
  std::atomic<bool> sent{false};
};

std::shared_ptr<DeferredReply> defer_current_reply() {
  if (g_current == nullptr || g_current->request == nullptr) {
    throw ComponentError("service", "a Responder is made only inside a server callback");
  }
  g_current->deferred = true;
  auto reply = std::make_shared<DeferredReply>();
  reply->service = g_current->service;
  reply->id = g_current->request->id;
  reply->reply_reader = g_current->request->reply_reader;
  return reply;
}

void send_deferred_reply(const std::shared_ptr<DeferredReply>& reply, const void* response) {
  if (!reply || reply->sent.exchange(true)) return;
  if (auto service = reply->service.lock()) service->send_reply(reply->id, reply->reply_reader, response);
}

dds::Topic* Runtime::service_topic(const std::string& dds_name, const TypeOps& ops) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = service_topics_.find(dds_name);
  if (it != service_topics_.end()) {
    if (it->second.second != ops.type_name) {
      throw ComponentError("service topic '" + dds_name + "'", "already used with type " + it->second.second +
                                                                  ", now requested with " + ops.type_name);
    }
    return it->second.first;
  }
  dds::TypeSupport type(ops.make_type_support());
  type.register_type(participant_);  // idempotent for the same type name
  dds::Topic* t = participant_->create_topic(dds_name, ops.type_name, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw ComponentError("service topic '" + dds_name + "'", "could not create the DDS topic");
  service_topics_[dds_name] = {t, ops.type_name};
  return t;
}

// ---------------------------------------------------------------- ServiceImpl

ServiceImpl::ServiceImpl(Runtime& rt, ComponentNode& node, std::string name, ServiceOps ops, ServiceCallback callback)
    : name_(std::move(name)), ops_(std::move(ops)), rt_(rt), node_(node), callback_(std::move(callback)) {}

void ServiceImpl::open() {
  dds::Topic* rq = rt_.service_topic(request_topic(name_), ops_.request);
  dds::Topic* rr = rt_.service_topic(reply_topic(name_), ops_.response);
  reply_writer_ = rt_.dds_publisher()->create_datawriter(rr, service_writer_qos(), this,
                                                         dds::StatusMask::publication_matched());
  if (reply_writer_ == nullptr) throw ComponentError("service '" + name_ + "'", "could not create the DDS reply writer");
  request_reader_ = rt_.dds_subscriber()->create_datareader(rq, service_reader_qos(), this,
                                                            dds::StatusMask::data_available());
  if (request_reader_ == nullptr) throw ComponentError("service '" + name_ + "'", "could not create the DDS request reader");
}

ServiceImpl::~ServiceImpl() { close(); }

void ServiceImpl::close() {
  if (closed_.exchange(true)) return;
  if (request_reader_ != nullptr) {
    request_reader_->set_listener(nullptr);
    { std::lock_guard<std::mutex> wait_for_listener(listener_mutex_); }
    rt_.dds_subscriber()->delete_datareader(request_reader_);
    request_reader_ = nullptr;
  }
  matched_cv_.notify_all();
  std::lock_guard<std::mutex> writing(writer_mutex_);
  if (reply_writer_ != nullptr) {
    reply_writer_->set_listener(nullptr);
    rt_.dds_publisher()->delete_datawriter(reply_writer_);
    reply_writer_ = nullptr;
  }
}

void ServiceImpl::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) {
  const GUID_t reader = eprosima::fastrtps::rtps::iHandle2GUID(s.last_subscription_handle);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.current_count_change > 0) matched_readers_.insert(reader);
    else if (s.current_count_change < 0) matched_readers_.erase(reader);
  }
  matched_cv_.notify_all();
}

void ServiceImpl::on_data_available(dds::DataReader* reader) {
  // Listener thread: take at once (as rmw_fastrtps does), so that a burst of requests from
  // several clients never overflows the reader's keep_last history; the server callback runs
  // on the strand.
  std::lock_guard<std::mutex> listening(listener_mutex_);
  bool post = false;
  dds::SampleInfo info;
  while (!closed_) {
    std::shared_ptr<void> message = ops_.request.make_message();
    if (reader->take_next_sample(message.get(), &info) != ReturnCode::RETCODE_OK) break;
    if (!info.valid_data) continue;
    // The request's id, its writer GUID replaced by the client's reply reader when it names one.
    Request rq{std::move(message), info.sample_identity, info.related_sample_identity.writer_guid()};
    if (rq.reply_reader != GUID_t::unknown()) rq.id.writer_guid() = rq.reply_reader;
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.push_back(std::move(rq));
    if (!drain_posted_) post = drain_posted_ = true;
  }
  if (!post) return;
  std::weak_ptr<ServiceImpl> weak = weak_from_this();
  rt_.dispatcher().post(node_.strand, [weak] {
    if (auto self = weak.lock()) self->drain();
  });
}

void ServiceImpl::wait_for_reader(const GUID_t& reader) {
  std::unique_lock<std::mutex> lock(mutex_);
  matched_cv_.wait_for(lock, kReplyMatchWait, [&] { return closed_.load() || matched_readers_.count(reader) != 0; });
}

void ServiceImpl::drain() {
  while (!closed_) {
    Request rq;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (queue_.empty()) {
        drain_posted_ = false;
        return;
      }
      rq = std::move(queue_.front());
      queue_.pop_front();
    }
    std::shared_ptr<void> response = ops_.response.make_message();
    CurrentRequest current{weak_from_this(), &rq, false};
    g_current = &current;
    try {
      callback_(rq.message.get(), response.get());
    } catch (const std::exception& e) {
      // As rclcpp: a failing callback sends no reply; the client's call stays pending.
      g_current = nullptr;
      node_.logger.error("service '" + name_ + "': callback failed: " + e.what() + " (no reply sent)");
      continue;
    }
    g_current = nullptr;
    if (!current.deferred) send_reply(rq.id, rq.reply_reader, response.get());
  }
}

void ServiceImpl::send_reply(const SampleIdentity& id, const GUID_t& reply_reader, const void* response) {
  if (reply_reader != GUID_t::unknown()) wait_for_reader(reply_reader);
  std::lock_guard<std::mutex> writing(writer_mutex_);
  if (closed_ || reply_writer_ == nullptr) return;
  WriteParams params;
  params.related_sample_identity(id);
  if (!reply_writer_->write(const_cast<void*>(response), params)) {
    node_.logger.throttled(LogLevel::Warn, "reply:" + name_, std::chrono::seconds(5),
                           "service '" + name_ + "': could not write the reply");
  }
}

// ---------------------------------------------------------------- ClientImpl

ClientImpl::ClientImpl(Runtime& rt, ComponentNode& node, std::string name, ServiceOps ops)
    : name_(std::move(name)), ops_(std::move(ops)), rt_(rt), node_(node) {}

void ClientImpl::open() {
  dds::Topic* rq = rt_.service_topic(request_topic(name_), ops_.request);
  dds::Topic* rr = rt_.service_topic(reply_topic(name_), ops_.response);
  reply_reader_ = rt_.dds_subscriber()->create_datareader(
      rr, service_reader_qos(), this, dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (reply_reader_ == nullptr) throw ComponentError("client of '" + name_ + "'", "could not create the DDS reply reader");
  request_writer_ = rt_.dds_publisher()->create_datawriter(rq, service_writer_qos(), this,
                                                           dds::StatusMask::publication_matched());
  if (request_writer_ == nullptr) throw ComponentError("client of '" + name_ + "'", "could not create the DDS request writer");
  reader_guid_ = reply_reader_->guid();
  writer_guid_ = request_writer_->guid();
}

ClientImpl::~ClientImpl() { close(); }

void ClientImpl::close() {
  if (closed_.exchange(true)) return;
  if (request_writer_ != nullptr) {
    request_writer_->set_listener(nullptr);
    rt_.dds_publisher()->delete_datawriter(request_writer_);
    request_writer_ = nullptr;
  }
  if (reply_reader_ != nullptr) {
    reply_reader_->set_listener(nullptr);
    { std::lock_guard<std::mutex> wait_for_listener(listener_mutex_); }
    rt_.dds_subscriber()->delete_datareader(reply_reader_);
    reply_reader_ = nullptr;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.clear();
  }
  std::lock_guard<std::mutex> lock(ready_mutex_);
  ready_cv_.notify_all();
}

void ClientImpl::call(const void* request, std::function<void(const std::shared_ptr<const void>&)> callback) {
  if (closed_ || request_writer_ == nullptr) throw ComponentError("client of '" + name_ + "'", "closed");
  WriteParams params;
  params.related_sample_identity().writer_guid() = reader_guid_;
  // Held across the write: the reply may be taken before write() returns, and must find its
  // request (takes run on the strand and lock this mutex).
  std::lock_guard<std::mutex> lock(mutex_);
  if (!request_writer_->write(const_cast<void*>(request), params)) {
    throw ComponentError("client of '" + name_ + "'", "could not write the request");
  }
  pending_[static_cast<int64_t>(params.sample_identity().sequence_number().to64long())] = std::move(callback);
}

bool ClientImpl::wait_ready(std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(ready_mutex_);
  return ready_cv_.wait_for(lock, timeout, [this] { return closed_.load() || ready(); }) && ready();
}

std::size_t ClientImpl::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.size();
}

void ClientImpl::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) {
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    matched_readers_ += s.current_count_change;
  }
  ready_cv_.notify_all();
}

void ClientImpl::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) {
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    matched_writers_ += s.current_count_change;
  }
  ready_cv_.notify_all();
}

void ClientImpl::on_data_available(dds::DataReader* reader) {
  // Listener thread: take at once (the replies to every client of the service reach this
  // reader) and keep only ours; the response callback runs on the strand.
  std::lock_guard<std::mutex> listening(listener_mutex_);
  bool post = false;
  dds::SampleInfo info;
  while (!closed_) {
    std::shared_ptr<void> response = ops_.response.make_message();
    if (reader->take_next_sample(response.get(), &info) != ReturnCode::RETCODE_OK) break;
    if (!info.valid_data) continue;
    const SampleIdentity& related = info.related_sample_identity;
    if (related.writer_guid() != reader_guid_ && related.writer_guid() != writer_guid_) continue;
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.emplace_back(static_cast<int64_t>(related.sequence_number().to64long()), std::move(response));
    if (!drain_posted_) post = drain_posted_ = true;
  }
  if (!post) return;
  std::weak_ptr<ClientImpl> weak = weak_from_this();
  rt_.dispatcher().post(node_.strand, [weak] {
    if (auto self = weak.lock()) self->drain();
  });
}

void ClientImpl::drain() {
  while (!closed_) {
    std::pair<int64_t, std::shared_ptr<void>> reply;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (queue_.empty()) {
        drain_posted_ = false;
        return;
      }
      reply = std::move(queue_.front());
      queue_.pop_front();
    }
    std::function<void(const std::shared_ptr<const void>&)> callback;
    {
      // Also waits for a call() still in write(): its reply may be taken before it returns.
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = pending_.find(reply.first);
      if (it == pending_.end()) continue;  // a second reply (two servers), or one we gave up on
      callback = std::move(it->second);
      pending_.erase(it);
    }
    if (callback) callback(std::static_pointer_cast<const void>(reply.second));
  }
}

const std::string& service_name(const ServiceImpl& impl) { return impl.name_; }
const std::string& client_service_name(const ClientImpl& impl) { return impl.name_; }
void client_call(ClientImpl& impl, const void* request, ResponseCallback callback) {
  impl.call(request, std::move(callback));
}
bool client_service_is_ready(const ClientImpl& impl) { return impl.ready(); }
bool client_wait_for_service(const ClientImpl& impl, std::chrono::nanoseconds timeout) {
  return impl.wait_ready(timeout);
}
std::size_t client_pending(const ClientImpl& impl) { return impl.pending(); }

}  // namespace exabot::detail

namespace exabot {

std::shared_ptr<detail::ServiceImpl> Context::make_service(const std::string& name, detail::ServiceOps ops,
                                                           detail::ServiceCallback callback) {
  const std::string resolved = node_.resolve(name);
  for (const auto& s : node_.services) {
    if (s->name_ == resolved) throw ComponentError("component '" + node_.name + "'", "serves '" + resolved + "' twice");
  }
  auto impl = std::make_shared<detail::ServiceImpl>(node_.runtime(), node_, resolved, std::move(ops), std::move(callback));
  impl->open();
  node_.services.push_back(impl);
  return impl;
}

std::shared_ptr<detail::ClientImpl> Context::make_client(const std::string& name, detail::ServiceOps ops) {
  auto impl = std::make_shared<detail::ClientImpl>(node_.runtime(), node_, node_.resolve(name), std::move(ops));
  impl->open();
  node_.clients.push_back(impl);
  return impl;
}

}  // namespace exabot
