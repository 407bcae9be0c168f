// foxglove_bridge: the DDS graph over the Foxglove WebSocket protocol (foxglove.websocket.v1),
// and the operator page over HTTP on the same port.
//
// - Every topic of the domain (every executor and host: discovered by a participant of its own,
//   exabot::rosgraph::Graph) is a channel with its ros2msg schema; a sensor_msgs/msg/Image
//   topic T also gets T/compressed (sensor_msgs/msg/CompressedImage, JPEG at jpeg_quality).
// - A channel's DDS reader (raw bytes, exabot::bag::RawType, QoS following the writers' offered
//   QoS as the bag recorder does) exists from its first client subscription to its last
//   unsubscribe: nothing is read while no one looks. Its DDS callback only hands the CDR bytes
//   (shared, not copied) to the server's per-client queues; JPEG encoding runs on a thread of
//   its own, newest frame first, only while someone subscribes to T/compressed.
// - Clients publish only on client_publish_topics, with the schema checked
//   (client_channels.hpp), through a raw writer per client channel.
// - Parameters of every node ("/node.param") through the nodes' rcl_interfaces services
//   (exabot::param::ParamClient), updates from /parameter_events to subscribed clients.
// - use_sim_time: capability `time`, TIME frames following the executor's /clock, and message
//   timestamps in simulated time.
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <rcl_interfaces/msg/ParameterEventPubSubTypes.h>
#include <sensor_msgs/msg/CompressedImagePubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/executor/component.hpp"
#include "exabot/foxglove_bridge/bridge_config.hpp"
#include "exabot/foxglove_bridge/client_channels.hpp"
#include "exabot/foxglove_bridge/server.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "param_client.hpp"
#include "param_text.hpp"
#include "ros_graph.hpp"
#include "typed_cdr.hpp"
#include "web_files.hpp"

namespace exabot::foxglove_bridge {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kImageType = "sensor_msgs/msg/Image";
constexpr const char* kCompressedType = "sensor_msgs/msg/CompressedImage";
// How often the graph is looked at for new and vanished topics.
constexpr auto kDiscoveryPeriod = std::chrono::milliseconds(250);
// Each parameter service call (and the wait for a node's services) is bounded by this.
constexpr auto kParameterTimeout = std::chrono::milliseconds(2000);

// The domain of the executor this component runs in: ROS_DOMAIN_ID when set (it overrides the
// composition's `domain`), else the domain of the executor's participant in this process (the
// component API does not tell it).
uint32_t executor_domain() {
  if (std::getenv("ROS_DOMAIN_ID") != nullptr) return bag::domain_from_env();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  for (uint32_t d = 0; d <= 232; ++d) {
    if (factory->lookup_participant(d) != nullptr) return d;
  }
  return 0;
}

ParameterValue to_core(const rcl_interfaces::msg::ParameterValue& v) {
  switch (v.type()) {
    case param::kBool: return v.bool_value();
    case param::kInteger: return v.integer_value();
    case param::kDouble: return v.double_value();
    case param::kString: return v.string_value();
    case param::kByteArray: return ByteArray{v.byte_array_value()};
    case param::kBoolArray: return v.bool_array_value();
    case param::kIntegerArray: return v.integer_array_value();
    case param::kDoubleArray: return v.double_array_value();
    case param::kStringArray: return v.string_array_value();
    default: return std::monostate{};
  }
}

rcl_interfaces::msg::ParameterValue to_rcl(const ParameterValue& v) {
  rcl_interfaces::msg::ParameterValue out;
  struct Visit {
    rcl_interfaces::msg::ParameterValue& o;
    void operator()(std::monostate) const { o.type(param::kNotSet); }
    void operator()(bool b) const { o.type(param::kBool); o.bool_value(b); }
    void operator()(int64_t i) const { o.type(param::kInteger); o.integer_value(i); }
    void operator()(double d) const { o.type(param::kDouble); o.double_value(d); }
    void operator()(const std::string& s) const { o.type(param::kString); o.string_value(s); }
    void operator()(const ByteArray& b) const { o.type(param::kByteArray); o.byte_array_value(b.bytes); }
    void operator()(const std::vector<bool>& a) const { o.type(param::kBoolArray); o.bool_array_value(a); }
    void operator()(const std::vector<int64_t>& a) const { o.type(param::kIntegerArray); o.integer_array_value(a); }
    void operator()(const std::vector<double>& a) const { o.type(param::kDoubleArray); o.double_array_value(a); }
    void operator()(const std::vector<std::string>& a) const { o.type(param::kStringArray); o.string_array_value(a); }
  };
  std::visit(Visit{out}, v);
  return out;
}

LogLevel log_level(StatusLevel l) {
  return l == StatusLevel::error ? LogLevel::Error : l == StatusLevel::warning ? LogLevel::Warn : LogLevel::Info;
}

}  // namespace

class FoxgloveBridge : public Component, private ServerHandler {
 public:
  explicit FoxgloveBridge(Context& ctx) : ctx_(ctx) {
    config_ = ctx.declare_table(bridge_table());
    jpeg_quality_ = config_.jpeg_quality;
    // The JPEG quality may change while it runs (ros2 param set /foxglove_bridge jpeg_quality 60).
    ctx.allow_table_changes(bridge_table(), config_, {"jpeg_quality"},
                            [this](const BridgeConfig& c) { jpeg_quality_ = c.jpeg_quality; });
    defs_.add_embedded();
    use_sim_time_ = ctx.clock().use_sim_time();
    if (use_sim_time_) {
      // TIME frames follow the executor's clock (itself following /clock): 50 Hz is smooth
      // enough for a viewer's timeline and costs nothing.
      time_timer_ = ctx.create_wall_timer(std::chrono::milliseconds(20), [this] {
        const int64_t t = ctx_.now().ns;
        if (running_.load() && t > 0) server_->broadcast_time(static_cast<uint64_t>(t));
      });
    }
  }

  ~FoxgloveBridge() override { shut_down(); }

  void start() override {
    ServerOptions o;
    o.name = "exabot foxglove_bridge (" + ctx_.fully_qualified_name() + ")";
    o.address = config_.address;
    o.port = static_cast<uint16_t>(config_.port);
    o.capabilities = {"clientPublish", "parameters", "parametersSubscribe"};
    if (use_sim_time_) o.capabilities.push_back("time");
    o.queue_bytes = static_cast<std::size_t>(config_.client_queue_bytes);
    o.queue_messages = static_cast<std::size_t>(config_.client_queue_messages);
    o.files = embedded_web_files();
    server_ = std::make_unique<Server>(std::move(o), static_cast<ServerHandler&>(*this));
    try {
      graph_ = std::make_unique<rosgraph::Graph>(executor_domain(), ctx_.name());
      participant_ = graph_->participant();
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      if (subscriber_ == nullptr || publisher_ == nullptr) throw std::runtime_error("Fast DDS refused a subscriber");
      start_parameter_events();
      server_->start();
    } catch (const std::exception& e) {
      server_.reset();
      graph_.reset();
      throw ComponentError("component '" + ctx_.name() + "'", e.what());
    }
    running_ = true;
    control_thread_ = std::thread([this] { control_loop(); });
    param_thread_ = std::thread([this] { param_loop(); });
    encoder_thread_ = std::thread([this] { encoder_loop(); });
    const std::string hostport = config_.address + ":" + std::to_string(server_->port());
    EXABOT_INFO(ctx_.logger(), "listening on ws://" << hostport << " (operator page http://" << hostport << "/)");
  }

  void stop() override { shut_down(); }

 private:
  // ---- topics

  struct TopicReader : dds::DataReaderListener {
    FoxgloveBridge* owner = nullptr;
    ChannelId raw = 0, compressed = 0;
    std::atomic<bool> compressed_wanted{false};
    dds::DataReader* reader = nullptr;

    void on_data_available(dds::DataReader* r) override {
      bag::RawSample s;
      dds::SampleInfo si;
      while (r->take_next_sample(&s, &si) == ReturnCode_t::RETCODE_OK) {
        if (!si.valid_data) continue;
        const uint64_t ts = owner->stamp_ns();
        auto payload = std::make_shared<const std::vector<uint8_t>>(std::move(s.bytes));
        s.bytes = {};
        owner->server_->publish(raw, ts, payload);
        if (compressed != 0 && compressed_wanted.load()) owner->offer_frame(compressed, ts, std::move(payload));
      }
    }
  };

  struct TopicState {
    std::string ros_topic, ros_type, dds_topic, dds_type;
    bool reliable = true, transient_local = false;  // every writer offers it
    bool reader_transient_local = false;             // some reader asks for it (client writers follow)
    ChannelId raw = 0, compressed = 0;
    bool raw_wanted = false, compressed_wanted = false;
    TopicReader* reader = nullptr;  // alive while wanted
  };

  uint64_t stamp_ns() const {
    return static_cast<uint64_t>(use_sim_time_ ? ctx_.now().ns : system_now().ns);
  }

  // The Topic of `dds_topic` on the bridge's participant (one per name, kept until stop).
  dds::Topic* topic_for(const std::string& dds_topic, const std::string& dds_type) {
    std::lock_guard<std::mutex> lk(dds_mutex_);
    auto it = dds_topics_.find(dds_topic);
    if (it != dds_topics_.end()) return it->second;
    // Camera frames from an executor on this host come by data sharing when the reader's type
    // is bounded as the writer's (no UDP fragments: measured with exabot_bench_bridge). The
    // bridge only reads Image topics, it never writes them.
    const dds::TypeSupport ts(dds_type == bag::kImageDdsType ? new bag::RawType(dds_type, bag::kFrameBoundBytes)
                                                             : new bag::RawType(dds_type));
    ts.register_type(participant_);  // a second registration of the same name is harmless
    dds::Topic* t = participant_->create_topic(dds_topic, dds_type, dds::TOPIC_QOS_DEFAULT);
    if (t != nullptr) dds_topics_[dds_topic] = t;
    return t;
  }

  void control_loop() {
    auto next_scan = std::chrono::steady_clock::now();
    while (running_.load()) {
      std::vector<std::pair<ChannelId, bool>> events;
      {
        std::unique_lock<std::mutex> lk(events_mutex_);
        events_cv_.wait_until(lk, next_scan, [&] { return !events_.empty() || !running_.load(); });
        if (!running_.load()) return;
        events.assign(events_.begin(), events_.end());
        events_.clear();
      }
      for (const auto& [ch, wanted] : events) set_wanted(ch, wanted);
      if (std::chrono::steady_clock::now() >= next_scan) {
        scan_graph();
        next_scan = std::chrono::steady_clock::now() + kDiscoveryPeriod;
      }
    }
  }

  void scan_graph() {
    struct Seen {
      std::string ros_type, dds_topic, dds_type;
      std::size_t writers = 0;
      bool reliable = true, transient_local = true, reader_transient_local = false;
    };
    std::map<std::string, Seen> seen;
    for (const auto& e : graph_->endpoints()) {
      const rosgraph::RosName n = rosgraph::ros_name_of(e.dds_topic, e.dds_type);
      if (n.kind != rosgraph::EndpointKind::topic) continue;
      Seen& s = seen[n.name];
      if (s.dds_type.empty()) {
        s.ros_type = n.type;
        s.dds_topic = e.dds_topic;
        s.dds_type = e.dds_type;
      } else if (s.dds_type != e.dds_type) {
        ctx_.logger().once(LogLevel::Warn, "type " + n.name + e.dds_type,
                           "topic " + n.name + ": an endpoint of type " + e.dds_type + " left out (the channel is " +
                               s.dds_type + ")");
        continue;
      }
      if (e.writer) {
        ++s.writers;
        s.reliable = s.reliable && e.reliable;
        s.transient_local = s.transient_local && e.transient_local;
      } else {
        s.reader_transient_local = s.reader_transient_local || e.transient_local;
      }
    }
    std::lock_guard<std::mutex> lk(topics_mutex_);
    for (const auto& [name, s] : seen) {
      auto it = topics_.find(name);
      if (it != topics_.end()) {
        TopicState& t = it->second;
        t.reader_transient_local = s.reader_transient_local;
        if (t.reader == nullptr) {  // a reader's QoS is chosen when it is created
          t.reliable = s.reliable;
          t.transient_local = s.writers > 0 && s.transient_local;
        }
        continue;
      }
      TopicState t;
      t.ros_topic = name;
      t.ros_type = s.ros_type;
      t.dds_topic = s.dds_topic;
      t.dds_type = s.dds_type;
      t.reliable = s.reliable;
      t.transient_local = s.writers > 0 && s.transient_local;
      t.reader_transient_local = s.reader_transient_local;
      t.raw = server_->add_channel({name, s.ros_type, schema_of(s.ros_type, name), "cdr", "ros2msg", t.transient_local});
      channel_topic_[t.raw] = name;
      if (s.ros_type == kImageType && seen.count(name + "/compressed") == 0 && topics_.count(name + "/compressed") == 0) {
        t.compressed = server_->add_channel({name + "/compressed", kCompressedType, schema_of(kCompressedType, name)});
        channel_topic_[t.compressed] = name;
      }
      topics_.emplace(name, std::move(t));
    }
    for (auto it = topics_.begin(); it != topics_.end();) {
      if (seen.count(it->first) != 0) {
        ++it;
        continue;
      }
      TopicState& t = it->second;
      server_->remove_channel(t.raw);
      channel_topic_.erase(t.raw);
      if (t.compressed != 0) {
        server_->remove_channel(t.compressed);
        channel_topic_.erase(t.compressed);
      }
      delete_reader(t);
      it = topics_.erase(it);
    }
  }

  std::string schema_of(const std::string& type, const std::string& topic) {
    if (defs_.has(type)) {
      try {
        return defs_.ros2msg(type);
      } catch (const std::out_of_range& e) {
        ctx_.logger().once(LogLevel::Warn, "schema " + type, "the message definition of " + type + " is incomplete (" +
                                                                 e.what() + "): channel " + topic + " has no schema");
        return "";
      }
    }
    ctx_.logger().once(LogLevel::Warn, "schema " + type,
                       "no message definition for " + type + " (topic " + topic + "): advertised with an empty schema");
    return "";
  }

  void set_wanted(ChannelId ch, bool wanted) {
    std::lock_guard<std::mutex> lk(topics_mutex_);
    auto name = channel_topic_.find(ch);
    if (name == channel_topic_.end()) return;  // the topic has vanished meanwhile
    TopicState& t = topics_.at(name->second);
    if (ch == t.raw) t.raw_wanted = wanted;
    if (ch == t.compressed) t.compressed_wanted = wanted;
    if ((t.raw_wanted || t.compressed_wanted) && t.reader == nullptr) create_reader(t);
    if (t.reader != nullptr) t.reader->compressed_wanted = t.compressed_wanted;
    if (!t.raw_wanted && !t.compressed_wanted) delete_reader(t);
  }

  void create_reader(TopicState& t) {
    dds::Topic* topic = topic_for(t.dds_topic, t.dds_type);
    if (topic == nullptr) {
      ctx_.logger().warn("could not create DDS topic " + t.dds_topic + " for channel " + t.ros_topic);
      return;
    }
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    // Camera frames are read best effort, as the components read them: a viewer never makes the
    // camera's writer wait or resend (the newest frame is what a view wants).
    const bool frames = t.dds_type == bag::kImageDdsType;
    rq.reliability().kind = t.reliable && !frames ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    rq.durability().kind = t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 10;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    auto r = std::make_unique<TopicReader>();
    r->owner = this;
    r->raw = t.raw;
    r->compressed = t.compressed;
    r->compressed_wanted = t.compressed_wanted;
    r->reader = subscriber_->create_datareader(topic, rq, r.get(), dds::StatusMask::data_available());
    if (r->reader == nullptr) {
      ctx_.logger().warn("could not create a DDS reader for " + t.ros_topic);
      return;
    }
    t.reader = r.get();
    readers_.push_back(std::move(r));
  }

  // The listener object stays (readers_) until stop: a callback of the deleted reader may still
  // be finishing on a Fast DDS thread.
  void delete_reader(TopicState& t) {
    if (t.reader == nullptr) return;
    t.reader->reader->set_listener(nullptr);
    subscriber_->delete_datareader(t.reader->reader);
    t.reader->reader = nullptr;
    t.reader = nullptr;
  }

  // ---- JPEG companions: newest frame per channel, encoded on encoder_thread_

  struct PendingFrame {
    uint64_t timestamp_ns = 0;
    std::shared_ptr<const std::vector<uint8_t>> image;
  };

  void offer_frame(ChannelId ch, uint64_t ts, std::shared_ptr<const std::vector<uint8_t>> image) {
    {
      std::lock_guard<std::mutex> lk(frames_mutex_);
      auto [it, fresh] = frames_.insert_or_assign(ch, PendingFrame{ts, std::move(image)});
      if (!fresh) ++frames_skipped_[ch];  // an older frame not encoded yet is replaced
    }
    frames_cv_.notify_one();
  }

  void encoder_loop() {
    cv::Mat bgr;
    std::vector<uint8_t> jpeg;
    std::map<ChannelId, uint64_t> skipped_logged;
    while (true) {
      std::map<ChannelId, PendingFrame> batch;
      std::map<ChannelId, uint64_t> skipped;
      {
        std::unique_lock<std::mutex> lk(frames_mutex_);
        frames_cv_.wait(lk, [&] { return !frames_.empty() || !running_.load(); });
        if (!running_.load()) return;
        batch.swap(frames_);
        skipped = frames_skipped_;
      }
      for (const auto& [ch, n] : skipped) {
        if (n == skipped_logged[ch]) continue;
        std::string topic;
        {
          std::lock_guard<std::mutex> lk(topics_mutex_);
          auto it = channel_topic_.find(ch);
          topic = it != channel_topic_.end() ? it->second + "/compressed" : "channel " + std::to_string(ch);
        }
        ctx_.logger().throttled(LogLevel::Warn, "jpeg skipped " + std::to_string(ch), std::chrono::seconds(10),
                                "JPEG encoding is slower than the camera: " + std::to_string(n) + " frames of " + topic +
                                    " skipped so far (the newest is encoded)");
        skipped_logged[ch] = n;
      }
      for (auto& [ch, f] : batch) {
        const auto image = service::from_bytes<sensor_msgs::msg::ImagePubSubType, sensor_msgs::msg::Image>(*f.image);
        if (!image) {
          ctx_.logger().throttled(LogLevel::Warn, "jpeg decode", std::chrono::seconds(10),
                                  "a sample is not a sensor_msgs/msg/Image: no JPEG for it");
          continue;
        }
        const bool gray = image->encoding() == "mono8";
        const std::string why = image_conversion::to_mat(*image, gray ? image_conversion::Target::Gray
                                                                       : image_conversion::Target::Bgr, bgr);
        if (!why.empty()) {
          ctx_.logger().throttled(LogLevel::Warn, "jpeg convert", std::chrono::seconds(10), "no JPEG: " + why);
          continue;
        }
        jpeg.clear();
        if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_.load()})) continue;
        sensor_msgs::msg::CompressedImage c;
        c.header(image->header());
        c.format("jpeg");
        c.data(jpeg);
        auto bytes = service::to_bytes<sensor_msgs::msg::CompressedImagePubSubType>(c);
        server_->publish(ch, f.timestamp_ns, std::make_shared<const std::vector<uint8_t>>(std::move(bytes)));
      }
    }
  }

  // ---- ServerHandler (the server's I/O thread)

  void on_log(StatusLevel level, const std::string& message) override { ctx_.logger().log(log_level(level), message); }

  void on_channel_wanted(ChannelId channel, bool wanted) override {
    {
      std::lock_guard<std::mutex> lk(events_mutex_);
      events_.emplace_back(channel, wanted);
    }
    events_cv_.notify_one();
  }

  std::string on_client_advertise(ClientId client, const ClientChannel& ch) override {
    std::optional<std::string> graph_type;
    std::string dds_type;
    bool reader_transient_local = false;
    {
      std::lock_guard<std::mutex> lk(topics_mutex_);
      auto it = topics_.find(ch.topic);
      if (it != topics_.end()) {
        graph_type = it->second.ros_type;
        dds_type = it->second.dds_type;
        reader_transient_local = it->second.reader_transient_local;
      }
    }
    const std::string why = check_client_channel(ch, config_.client_publish_topics, graph_type,
                                                 [this](const std::string& t) { return defs_.has(t); });
    if (!why.empty()) {
      ctx_.logger().warn("client " + std::to_string(client) + ": " + why);
      return why;
    }
    if (dds_type.empty()) dds_type = bag::dds_type_from_ros(normalized_type_name(ch.schema_name));
    dds::Topic* topic = topic_for(bag::dds_topic_from_ros(ch.topic), dds_type);
    if (topic == nullptr) return "client channel on topic '" + ch.topic + "': the DDS topic could not be created";
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    // A transient-local reader matches only a transient-local writer; a volatile one gets no
    // history either way.
    wq.durability().kind = reader_transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 10;
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    dds::DataWriter* w = publisher_->create_datawriter(topic, wq);
    if (w == nullptr) return "client channel on topic '" + ch.topic + "': Fast DDS refused the writer";
    std::lock_guard<std::mutex> lk(dds_mutex_);
    writers_[{client, ch.id}] = {w, ch.topic};
    EXABOT_INFO(ctx_.logger(), "client " << client << " publishes on " << ch.topic);
    return "";
  }

  void on_client_unadvertise(ClientId client, ClientChannelId ch) override {
    std::lock_guard<std::mutex> lk(dds_mutex_);
    auto it = writers_.find({client, ch});
    if (it == writers_.end()) return;
    publisher_->delete_datawriter(it->second.writer);
    writers_.erase(it);
  }

  void on_client_message(ClientId client, ClientChannelId ch, const uint8_t* data, std::size_t size) override {
    bag::RawSample s;
    s.bytes.assign(data, data + size);
    std::lock_guard<std::mutex> lk(dds_mutex_);
    auto it = writers_.find({client, ch});
    if (it == writers_.end()) return;
    if (size < 4) {
      server_->send_status(client, StatusLevel::error,
                           "client channel " + std::to_string(ch) + " (" + it->second.topic + "): " + std::to_string(size) +
                               " bytes are not CDR (no 4-byte encapsulation header)");
      return;
    }
    if (!it->second.writer->write(&s)) {
      server_->send_status(client, StatusLevel::error, "client channel " + std::to_string(ch) + " (" + it->second.topic +
                                                           "): the DDS writer refused the message");
    }
  }

  void on_get_parameters(ClientId client, const GetParametersRequest& r) override {
    post_param_job([this, client, r] { get_parameters(client, r); });
  }
  void on_set_parameters(ClientId client, const SetParametersRequest& r) override {
    post_param_job([this, client, r] { set_parameters(client, r); });
  }

  // ---- parameters (param_thread_: service calls wait for the nodes)

  void post_param_job(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lk(param_mutex_);
      param_jobs_.push_back(std::move(job));
    }
    param_cv_.notify_one();
  }

  void param_loop() {
    while (true) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lk(param_mutex_);
        param_cv_.wait(lk, [&] { return !param_jobs_.empty() || !running_.load(); });
        if (!running_.load()) return;
        job = std::move(param_jobs_.front());
        param_jobs_.pop_front();
      }
      job();
    }
  }

  param::ParamClient& param_client(const std::string& node) {
    auto& c = param_clients_[node];
    if (!c) c = std::make_unique<param::ParamClient>(participant_, node, kParameterTimeout);
    return *c;
  }

  // Values of `names` of one node, as "/node.name" parameters (names it lacks left out).
  void get_node_values(const std::string& node, const std::vector<std::string>& names, std::vector<Parameter>& out) {
    param::ParamClient& pc = param_client(node);
    auto values = pc.get(names);
    if (values.size() == names.size()) {
      for (std::size_t i = 0; i < names.size(); ++i) out.push_back({node + "." + names[i], to_core(values[i])});
      return;
    }
    for (const auto& n : names) {  // one is not declared: ask one by one
      auto one = pc.get({n});
      if (one.size() == 1) out.push_back({node + "." + n, to_core(one[0])});
    }
  }

  // "/node.param" names grouped by node; malformed names reported to the client.
  std::map<std::string, std::vector<std::string>> by_node(ClientId client, const std::vector<std::string>& names,
                                                          const std::string& op) {
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& n : names) {
      const auto split = split_parameter_name(n);
      if (!split) {
        server_->send_status(client, StatusLevel::error, op + ": '" + n + "' is not /node.parameter");
        continue;
      }
      out[split->first].push_back(split->second);
    }
    return out;
  }

  void get_parameters(ClientId client, const GetParametersRequest& r) {
    std::vector<Parameter> out;
    if (r.names.empty()) {
      const auto services = graph_->services();
      for (const auto& node : graph_->nodes()) {
        const std::string name = node.full_name();
        if (services.count(name + "/list_parameters") == 0) continue;
        try {
          get_node_values(name, param_client(name).list(), out);
        } catch (const std::exception& e) {
          server_->send_status(client, StatusLevel::warning, "getParameters: node " + name + ": " + e.what());
        }
      }
    } else {
      for (const auto& [node, names] : by_node(client, r.names, "getParameters")) {
        try {
          get_node_values(node, names, out);
        } catch (const std::exception& e) {
          server_->send_status(client, StatusLevel::warning, "getParameters: node " + node + ": " + e.what());
        }
      }
    }
    server_->send_parameter_values(client, out, r.id);
  }

  void set_parameters(ClientId client, const SetParametersRequest& r) {
    std::map<std::string, std::vector<const Parameter*>> grouped;
    for (const auto& p : r.parameters) {
      const auto split = split_parameter_name(p.name);
      if (!split) {
        server_->send_status(client, StatusLevel::error, "setParameters: '" + p.name + "' is not /node.parameter");
        continue;
      }
      grouped[split->first].push_back(&p);
    }
    std::vector<Parameter> now;
    for (const auto& [node, params] : grouped) {
      try {
        param::ParamClient& pc = param_client(node);
        std::vector<std::string> names;
        for (const Parameter* p : params) names.push_back(split_parameter_name(p->name)->second);
        const auto types = pc.types(names);
        std::vector<rcl_interfaces::msg::Parameter> request;
        for (std::size_t i = 0; i < params.size(); ++i) {
          rcl_interfaces::msg::Parameter p;
          p.name(names[i]);
          const auto value = to_rcl(params[i]->value);
          p.value(i < types.size() ? param::fit_to(value, types[i]) : value);
          request.push_back(std::move(p));
        }
        const auto results = pc.set(request);
        for (std::size_t i = 0; i < results.size() && i < params.size(); ++i) {
          if (!results[i].successful()) {
            server_->send_status(client, StatusLevel::error, "setParameters: " + params[i]->name + ": " + results[i].reason());
          }
        }
        get_node_values(node, names, now);
      } catch (const std::exception& e) {
        server_->send_status(client, StatusLevel::error, "setParameters: node " + node + ": " + e.what());
      }
    }
    server_->send_parameter_values(client, now, r.id);
  }

  // /parameter_events as raw bytes (the same RawType as a channel reader of that topic would
  // register), decoded here.
  struct EventsReader : dds::DataReaderListener {
    FoxgloveBridge* owner = nullptr;
    void on_data_available(dds::DataReader* r) override {
      bag::RawSample s;
      dds::SampleInfo si;
      while (r->take_next_sample(&s, &si) == ReturnCode_t::RETCODE_OK) {
        if (!si.valid_data) continue;
        const auto e = service::from_bytes<rcl_interfaces::msg::ParameterEventPubSubType,
                                           rcl_interfaces::msg::ParameterEvent>(s.bytes);
        if (!e) continue;
        std::vector<Parameter> changed;
        for (const auto* list : {&e->new_parameters(), &e->changed_parameters()}) {
          for (const auto& p : *list) changed.push_back({e->node() + "." + p.name(), to_core(p.value())});
        }
        for (const auto& p : e->deleted_parameters()) changed.push_back({e->node() + "." + p.name(), std::monostate{}});
        if (!changed.empty()) owner->server_->publish_parameter_updates(changed);
      }
    }
  };

  void start_parameter_events() {
    dds::Topic* topic = topic_for("rt/parameter_events", "rcl_interfaces::msg::dds_::ParameterEvent_");
    if (topic == nullptr) throw std::runtime_error("could not create the DDS topic rt/parameter_events");
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 100;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    events_reader_.owner = this;
    events_dds_reader_ = subscriber_->create_datareader(topic, rq, &events_reader_, dds::StatusMask::data_available());
    if (events_dds_reader_ == nullptr) throw std::runtime_error("could not create a reader of /parameter_events");
  }

  // ---- shutdown: the server first (no more handler calls), then the threads, then DDS.

  void shut_down() {
    if (server_) server_->stop();
    running_ = false;
    events_cv_.notify_all();
    param_cv_.notify_all();
    frames_cv_.notify_all();
    for (std::thread* t : {&control_thread_, &param_thread_, &encoder_thread_}) {
      if (t->joinable()) t->join();
    }
    if (graph_) {
      {
        std::lock_guard<std::mutex> lk(topics_mutex_);
        for (auto& [name, t] : topics_) delete_reader(t);
      }
      if (events_dds_reader_ != nullptr) {
        events_dds_reader_->set_listener(nullptr);
        subscriber_->delete_datareader(events_dds_reader_);
        events_dds_reader_ = nullptr;
      }
      {
        std::lock_guard<std::mutex> lk(dds_mutex_);
        for (auto& [key, w] : writers_) publisher_->delete_datawriter(w.writer);
        writers_.clear();
      }
      param_clients_.clear();
      graph_.reset();  // deletes the participant and what it still contains
    }
    server_.reset();
  }

  Context& ctx_;
  BridgeConfig config_;
  std::atomic<int> jpeg_quality_{80};
  bool use_sim_time_ = false;
  bag::MsgDefinitions defs_;
  Timer::SharedPtr time_timer_;

  std::unique_ptr<Server> server_;
  std::unique_ptr<rosgraph::Graph> graph_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  std::atomic<bool> running_{false};

  std::mutex topics_mutex_;  // topics_, channel_topic_, readers_
  std::map<std::string, TopicState> topics_;
  std::map<ChannelId, std::string> channel_topic_;
  std::vector<std::unique_ptr<TopicReader>> readers_;

  struct ClientWriter {
    dds::DataWriter* writer = nullptr;
    std::string topic;
  };
  std::mutex dds_mutex_;  // dds_topics_, writers_
  std::map<std::string, dds::Topic*> dds_topics_;
  std::map<std::pair<ClientId, ClientChannelId>, ClientWriter> writers_;

  std::mutex events_mutex_;
  std::condition_variable events_cv_;
  std::deque<std::pair<ChannelId, bool>> events_;
  std::thread control_thread_;

  std::mutex param_mutex_;
  std::condition_variable param_cv_;
  std::deque<std::function<void()>> param_jobs_;
  std::map<std::string, std::unique_ptr<param::ParamClient>> param_clients_;  // param_thread_ only
  std::thread param_thread_;
  EventsReader events_reader_;
  dds::DataReader* events_dds_reader_ = nullptr;

  std::mutex frames_mutex_;
  std::condition_variable frames_cv_;
  std::map<ChannelId, PendingFrame> frames_;
  std::map<ChannelId, uint64_t> frames_skipped_;  // replaced before they were encoded
  std::thread encoder_thread_;
};

}  // namespace exabot::foxglove_bridge

EXABOT_REGISTER_COMPONENT(exabot::foxglove_bridge::FoxgloveBridge)
