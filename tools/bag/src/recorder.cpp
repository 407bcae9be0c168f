#include "exabot/bag/recorder.hpp"

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <chrono>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"

namespace exabot::bag {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GuidPrefix_t;

void RecorderOptions::validate() const {
  if (output_file.empty()) throw std::invalid_argument("RecorderOptions.output_file is empty");
  if (all && !topics.empty()) throw std::invalid_argument("RecorderOptions: give topics or all, not both");
  if (!all && topics.empty()) throw std::invalid_argument("RecorderOptions: no topics given and all is false");
  if (domain_id > 232) throw std::invalid_argument("RecorderOptions.domain_id must be in [0, 232]");
  if (shm_segment_bytes < (1U << 20) || shm_segment_bytes > (1U << 30)) {
    throw std::invalid_argument("RecorderOptions.shm_segment_bytes must be in [1 MiB, 1 GiB]");
  }
  if (queue_limit_bytes < (1ULL << 20) || queue_limit_bytes > (16ULL << 30)) {
    throw std::invalid_argument("RecorderOptions.queue_limit_bytes must be in [1 MiB, 16 GiB]");
  }
  if (reader_depth < 1 || reader_depth > 10000) throw std::invalid_argument("RecorderOptions.reader_depth must be in [1, 10000]");
  writer.validate();
}

namespace {

uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

struct Discovered {
  std::string dds_topic;
  std::string dds_type;
  QosProfile qos;
};

struct QueuedMessage {
  uint16_t channel_id;
  uint32_t sequence;
  uint64_t log_time_ns;
  uint64_t publish_time_ns;
  std::vector<uint8_t> data;
  size_t topic_index;
};

}  // namespace

struct Recorder::Impl : public dds::DomainParticipantListener {
  RecorderOptions options;
  MsgDefinitions defs;
  std::unique_ptr<mcap::Writer> writer;
  dds::DomainParticipant* participant = nullptr;
  dds::Subscriber* subscriber = nullptr;

  mutable std::mutex mutex;  // guards everything below except the queue
  std::map<std::string, std::vector<QosProfile>> writers_by_topic;
  std::map<std::string, std::string> type_by_topic;
  std::mutex pending_mutex;  // separate: the discovery thread must never wait for entity creation
  std::vector<Discovered> pending;
  std::condition_variable pending_cv;
  std::vector<std::string> warnings;

  struct TopicState;
  std::vector<std::unique_ptr<TopicState>> topics;  // index = topic_index
  std::set<std::string> subscribed;

  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<QueuedMessage> queue;
  uint64_t queued_bytes = 0;

  std::atomic<bool> running{false};
  std::thread control_thread;
  std::thread writer_thread;

  struct TopicState : public dds::DataReaderListener {
    Impl* owner = nullptr;
    size_t index = 0;
    uint16_t channel_id = 0;
    dds::Topic* topic = nullptr;
    dds::DataReader* reader = nullptr;
    std::atomic<uint64_t> received{0}, written{0}, dropped{0}, lost{0}, bytes{0};
    uint32_t sequence = 0;
    TopicStats info;

    void on_data_available(dds::DataReader* r) override {
      RawSample sample;
      dds::SampleInfo si;
      while (r->take_next_sample(&sample, &si) == ReturnCode_t::RETCODE_OK) {
        if (!si.valid_data) continue;
        received.fetch_add(1);
        bytes.fetch_add(sample.bytes.size());
        const uint64_t pub = static_cast<uint64_t>(si.source_timestamp.to_ns());
        owner->enqueue(QueuedMessage{channel_id, ++sequence, now_ns(), pub, std::move(sample.bytes), index},
                       *this);
        sample.bytes = {};
      }
    }
    void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
      lost.store(static_cast<uint64_t>(s.total_count));
    }
  };

  void enqueue(QueuedMessage&& m, TopicState& t) {
    {
      std::lock_guard<std::mutex> lk(queue_mutex);
      if (queued_bytes + m.data.size() > options.queue_limit_bytes) {
        t.dropped.fetch_add(1);
        return;
      }
      queued_bytes += m.data.size();
      queue.push_back(std::move(m));
    }
    queue_cv.notify_one();
  }

  bool wanted(const std::string& dds_topic) const {
    if (options.all) return true;
    const auto ros = ros_topic_from_dds(dds_topic);
    for (const auto& t : options.topics) {
      if (t == dds_topic || (ros && (t == *ros || "/" + t == *ros))) return true;
    }
    return false;
  }

  void on_publisher_discovery(dds::DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    if (info.info.guid().guidPrefix == p->guid().guidPrefix) return;  // our own endpoints
    Discovered d{info.info.topicName().to_string(), info.info.typeName().to_string(), qos_from_writer(info.info.m_qos)};
    if (!wanted(d.dds_topic)) return;
    {
      std::lock_guard<std::mutex> lk(pending_mutex);
      pending.push_back(std::move(d));
    }
    pending_cv.notify_one();
  }

  // Entities are created here, not in the discovery callback (Fast DDS must not be re-entered
  // from its own listener thread). A short settle time lets several writers of one topic be
  // discovered before the reader QoS is chosen.
  void control_loop() {
    while (running.load()) {
      std::vector<Discovered> batch;
      {
        std::unique_lock<std::mutex> lk(pending_mutex);
        pending_cv.wait_for(lk, std::chrono::milliseconds(100), [&] { return !pending.empty() || !running.load(); });
        if (!running.load()) return;
        if (pending.empty()) continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      {
        std::lock_guard<std::mutex> lk(pending_mutex);
        batch.swap(pending);
      }
      for (auto& d : batch) subscribe(d);
    }
  }

  void subscribe(const Discovered& d) {
    std::lock_guard<std::mutex> lk(mutex);
    auto& known = type_by_topic[d.dds_topic];
    if (known.empty()) known = d.dds_type;
    if (known != d.dds_type) {
      warnings.push_back("topic " + d.dds_topic + ": writer of type " + d.dds_type + " ignored (recording " + known + ")");
      return;
    }
    writers_by_topic[d.dds_topic].push_back(d.qos);
    if (subscribed.count(d.dds_topic) != 0) return;

    const auto ros_topic = ros_topic_from_dds(d.dds_topic);
    const auto ros_type = ros_type_from_dds(d.dds_type);
    auto state = std::make_unique<TopicState>();
    state->owner = this;
    state->index = topics.size();
    state->info.topic = ros_topic ? *ros_topic : d.dds_topic;
    state->info.type = ros_type ? *ros_type : d.dds_type;

    uint16_t schema_id = 0;
    std::string text;
    if (ros_type && defs.has(*ros_type)) {
      try {
        text = defs.ros2msg(*ros_type);
        state->info.has_schema = true;
      } catch (const std::out_of_range& e) {
        warnings.push_back(std::string("schema of ") + *ros_type + " incomplete: " + e.what());
      }
    } else {
      warnings.push_back("no IDL definition for type " + state->info.type + " (topic " + state->info.topic +
                         "): recorded with an empty schema");
    }
    std::vector<uint8_t> schema_data(text.begin(), text.end());
    const std::vector<QosProfile>& profiles = writers_by_topic[d.dds_topic];
    std::map<std::string, std::string> metadata{{"offered_qos_profiles", qos_profiles_to_yaml(profiles)},
                                                {"exabot_dds_type", d.dds_type}};
    schema_id = writer->add_schema(state->info.type, "ros2msg", std::move(schema_data));
    state->channel_id = writer->add_channel(schema_id, state->info.topic, "cdr", metadata);

    const dds::TypeSupport ts(new RawType(d.dds_type));
    ts.register_type(participant);  // a second registration of the same name is harmless
    state->topic = participant->create_topic(d.dds_topic, d.dds_type, dds::TOPIC_QOS_DEFAULT);
    if (state->topic == nullptr) {
      warnings.push_back("could not create topic " + d.dds_topic);
      return;
    }
    bool all_reliable = true;
    bool all_transient = true;
    for (const auto& q : profiles) {
      all_reliable = all_reliable && q.reliability == QosReliability::reliable;
      all_transient = all_transient && q.durability == QosDurability::transient_local;
    }
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = all_reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    rq.durability().kind = all_transient ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = options.reader_depth;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    TopicState* raw = state.get();
    topics.push_back(std::move(state));
    subscribed.insert(d.dds_topic);
    raw->reader = subscriber->create_datareader(raw->topic, rq, raw,
                                                dds::StatusMask::data_available() << dds::StatusMask::sample_lost());
    if (raw->reader == nullptr) warnings.push_back("could not create a reader for " + d.dds_topic);
  }

  void writer_loop() {
    while (true) {
      QueuedMessage m;
      {
        std::unique_lock<std::mutex> lk(queue_mutex);
        queue_cv.wait_for(lk, std::chrono::milliseconds(50), [&] { return !queue.empty() || !running.load(); });
        if (queue.empty()) {
          lk.unlock();
          std::lock_guard<std::mutex> wl(mutex);
          writer->flush_if_due();
          if (!running.load()) return;
          continue;
        }
        m = std::move(queue.front());
        queue.pop_front();
        queued_bytes -= m.data.size();
      }
      std::lock_guard<std::mutex> wl(mutex);
      if (writer->write(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size()) ==
          mcap::WriteStatus::ok) {
        topics[m.topic_index]->written.fetch_add(1);
      }
      writer->flush_if_due();
    }
  }
};

Recorder::Recorder(RecorderOptions options, MsgDefinitions defs) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = std::move(options);
  impl_->defs = std::move(defs);
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (...) {
    // stop() explicitly to see errors
  }
}

void Recorder::start() {
  Impl& d = *impl_;
  d.writer = std::make_unique<mcap::Writer>(d.options.output_file, d.options.writer);
  d.running = true;
  d.control_thread = std::thread([&d] { d.control_loop(); });
  d.writer_thread = std::thread([&d] { d.writer_loop(); });
  // The participant is created disabled-free: the listener sees discovery from the start.
  d.participant = create_participant(d.options.domain_id, d.options.shm_segment_bytes, "exabot_bag_record");
  d.participant->set_listener(&d, dds::StatusMask::none());
  d.subscriber = d.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
}

void Recorder::stop() {
  Impl& d = *impl_;
  if (!d.writer) return;
  if (d.participant != nullptr) {
    d.participant->set_listener(nullptr);
    {
      std::lock_guard<std::mutex> lk(d.mutex);
      for (auto& t : d.topics) {
        if (t->reader != nullptr) {
          t->reader->set_listener(nullptr);
          d.subscriber->delete_datareader(t->reader);
          t->reader = nullptr;
        }
      }
    }
  }
  d.running = false;
  d.pending_cv.notify_all();
  d.queue_cv.notify_all();
  if (d.control_thread.joinable()) d.control_thread.join();
  if (d.writer_thread.joinable()) d.writer_thread.join();
  destroy_participant(d.participant);
  d.participant = nullptr;
  // Whatever the writer thread had not taken yet.
  for (auto& m : d.queue) {
    if (d.writer->write(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size()) ==
        mcap::WriteStatus::ok) {
      d.topics[m.topic_index]->written.fetch_add(1);
    }
  }
  d.queue.clear();
  d.writer->close();
}

std::vector<TopicStats> Recorder::stats() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  std::vector<TopicStats> out;
  for (const auto& t : impl_->topics) {
    TopicStats s = t->info;
    s.received = t->received.load();
    s.written = t->written.load();
    s.dropped = t->dropped.load();
    s.lost = t->lost.load();
    s.bytes = t->bytes.load();
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> Recorder::warnings() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  return impl_->warnings;
}

const mcap::WriterStats Recorder::writer_stats() const {
  std::lock_guard<std::mutex> lk(impl_->mutex);
  return impl_->writer ? impl_->writer->stats() : mcap::WriterStats{};
}

}  // namespace exabot::bag
