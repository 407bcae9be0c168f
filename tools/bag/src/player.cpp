#include "exabot/bag/player.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"

namespace exabot::bag {

namespace dds = eprosima::fastdds::dds;

void PlayerOptions::validate() const {
  if (input_file.empty()) throw std::invalid_argument("PlayerOptions.input_file is empty");
  if (!(rate > 0.0 && rate <= 1000.0)) throw std::invalid_argument("PlayerOptions.rate must be in (0, 1000]");
  if (!(clock_hz >= 1.0 && clock_hz <= 1000.0)) throw std::invalid_argument("PlayerOptions.clock_hz must be in [1, 1000]");
  if (domain_id > 232) throw std::invalid_argument("PlayerOptions.domain_id must be in [0, 232]");
  if (shm_segment_bytes < (1U << 20) || shm_segment_bytes > (1U << 30)) {
    throw std::invalid_argument("PlayerOptions.shm_segment_bytes must be in [1 MiB, 1 GiB]");
  }
  if (!(wait_for_readers_s >= 0.0 && wait_for_readers_s <= 600.0)) {
    throw std::invalid_argument("PlayerOptions.wait_for_readers_s must be in [0, 600]");
  }
  if (!(start_delay_s >= 0.0 && start_delay_s <= 600.0)) throw std::invalid_argument("PlayerOptions.start_delay_s must be in [0, 600]");
}

std::vector<uint8_t> serialize_clock(uint64_t time_ns) {
  const auto sec = static_cast<int32_t>(time_ns / 1000000000ULL);
  const auto nsec = static_cast<uint32_t>(time_ns % 1000000000ULL);
  std::vector<uint8_t> b = {0x00, 0x01, 0x00, 0x00};
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(static_cast<uint32_t>(sec) >> (8 * i)));
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(nsec >> (8 * i)));
  return b;
}

namespace {

struct Output {
  std::string topic;  // played name (ROS or DDS)
  dds::Topic* topic_entity = nullptr;
  dds::DataWriter* writer = nullptr;
};

std::string dds_name_for(const std::string& name) { return name.rfind("/", 0) == 0 ? dds_topic_from_ros(name) : name; }

}  // namespace

PlayStats play(const PlayerOptions& options, const std::atomic<bool>& stop) {
  options.validate();
  mcap::Reader reader(options.input_file);
  std::set<std::string> wanted(options.topics.begin(), options.topics.end());
  for (const auto& t : wanted) {
    bool found = false;
    for (const auto& [id, ch] : reader.channels()) found = found || ch.topic == t;
    if (!found) throw std::invalid_argument("--topics: '" + t + "' is not in " + options.input_file);
  }

  dds::DomainParticipant* participant = create_participant(options.domain_id, options.shm_segment_bytes, "exabot_bag_play");
  PlayStats stats;
  try {
    dds::Publisher* pub = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    std::map<uint16_t, Output> outputs;
    std::set<std::string> registered;
    auto make_writer = [&](const std::string& played, const std::string& dds_type, const dds::DataWriterQos& q) {
      Output o;
      o.topic = played;
      if (registered.insert(dds_type).second) {
        dds::TypeSupport ts(new RawType(dds_type));
        ts.register_type(participant);
      }
      o.topic_entity = participant->create_topic(dds_name_for(played), dds_type, dds::TOPIC_QOS_DEFAULT);
      if (o.topic_entity == nullptr) throw std::runtime_error("cannot create DDS topic for " + played);
      o.writer = pub->create_datawriter(o.topic_entity, q);
      if (o.writer == nullptr) throw std::runtime_error("cannot create DDS writer for " + played);
      return o;
    };
    for (const auto& [id, ch] : reader.channels()) {
      if (!wanted.empty() && wanted.count(ch.topic) == 0) continue;
      std::string dds_type;
      if (auto it = ch.metadata.find("exabot_dds_type"); it != ch.metadata.end()) {
        dds_type = it->second;
      } else {
        auto s = reader.schemas().find(ch.schema_id);
        if (s == reader.schemas().end()) throw std::runtime_error("channel " + ch.topic + " has no schema: type unknown");
        dds_type = dds_type_from_ros(s->second.name);
      }
      QosProfile qos;
      if (auto it = ch.metadata.find("offered_qos_profiles"); it != ch.metadata.end()) {
        const auto profiles = qos_profiles_from_yaml(it->second);
        if (!profiles.empty()) qos = profiles.front();
      }
      std::string played = ch.topic;
      if (auto r = options.remaps.find(ch.topic); r != options.remaps.end()) played = r->second;
      outputs[id] = make_writer(played, dds_type, writer_qos_from_profile(qos));
      stats.published[played] = 0;
    }
    Output clock_out;
    if (options.clock) {
      dds::DataWriterQos cq = dds::DATAWRITER_QOS_DEFAULT;
      cq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
      cq.history().depth = 1;
      cq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
      cq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
      clock_out = make_writer("/clock", "rosgraph_msgs::msg::dds_::Clock_", cq);
    }

    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.wait_for_readers_s);
    while (options.wait_for_readers_s > 0 && !stop.load() && std::chrono::steady_clock::now() < wait_until) {
      bool all = true;
      for (auto& [id, o] : outputs) {
        dds::PublicationMatchedStatus st;
        o.writer->get_publication_matched_status(st);
        all = all && st.current_count > 0;
      }
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(options.start_delay_s));

    const uint64_t bag_start = reader.info().statistics.message_start_time_ns;
    // Bag time now, shared with the /clock thread: bag_start + (wall elapsed) * rate.
    std::mutex clock_mutex;
    uint64_t clock_time = bag_start;
    std::atomic<bool> done{false};
    std::thread clock_thread;
    if (options.clock) {
      clock_thread = std::thread([&] {
        const auto period = std::chrono::duration<double>(1.0 / options.clock_hz);
        auto next = std::chrono::steady_clock::now();
        while (!done.load() && !stop.load()) {
          RawSample s;
          {
            std::lock_guard<std::mutex> lk(clock_mutex);
            s.bytes = serialize_clock(clock_time);
          }
          clock_out.writer->write(&s);
          ++stats.clock_messages;
          next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
          std::this_thread::sleep_until(next);
        }
      });
    }

    const auto wall_start = std::chrono::steady_clock::now();
    RawSample sample;
    do {
      const auto loop_start = std::chrono::steady_clock::now();
      reader.read_messages([&](const mcap::Message& m) {
        if (stop.load()) return false;
        auto it = outputs.find(m.channel_id);
        if (it == outputs.end()) return true;
        const double offset_s = static_cast<double>(m.log_time_ns - bag_start) * 1e-9 / options.rate;
        std::this_thread::sleep_until(loop_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                       std::chrono::duration<double>(offset_s)));
        {
          std::lock_guard<std::mutex> lk(clock_mutex);
          clock_time = m.log_time_ns;
        }
        sample.bytes = m.data;
        if (it->second.writer->write(&sample)) ++stats.published[it->second.topic];
        return true;
      });
    } while (options.loop && !stop.load());
    stats.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    done = true;
    if (clock_thread.joinable()) clock_thread.join();
    for (auto& [id, o] : outputs) o.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  } catch (...) {
    destroy_participant(participant);
    throw;
  }
  destroy_participant(participant);
  return stats;
}

}  // namespace exabot::bag
