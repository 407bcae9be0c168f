// End to end on real Fast DDS processes: a plain Fast DDS writer process -> exabot_bag record
// -> file; exabot_bag play -> a reader in this process, compared byte for byte; SIGKILL of a
// recording -> readable up to the last chunk, info says recovered.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/mcap/writer.hpp"
#include "exabot/bag/player.hpp"
#include "exabot/bag/recorder.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/bag/testing/test_messages.hpp"
#include "process.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using namespace exabot::bag;
namespace bagtest = exabot::bag::testing;
using exabot::bag::test::bin;
using exabot::bag::test::Child;

namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kCount = 20;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("exabot_bag_e2e_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string domain_arg() { return std::to_string(test::test_domain()); }
const std::string kIdlDir = std::string(EXABOT_SOURCE_DIR) + "/tests/tools/bag/idl";

// Records kCount images + strings from a test publisher process into file.
void record_publisher(const std::string& file, const std::vector<std::string>& extra_record_args) {
  std::vector<std::string> rec_args = {bin("exabot_bag"), "record", "-o", file, "--domain", domain_arg(),
                                       "--idl-dir", kIdlDir};
  rec_args.insert(rec_args.end(), extra_record_args.begin(), extra_record_args.end());
  Child rec(rec_args, {.stdout_path = file + ".record.txt"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Child pub({bin("exabot_bag_test_pub"), "--domain", domain_arg(), "--width", std::to_string(kWidth), "--height",
             std::to_string(kHeight), "--count", std::to_string(kCount), "--rate-hz", "30", "--string-topic",
             "/exabot/test_string"});
  ASSERT_EQ(pub.wait(std::chrono::seconds(30)), 0) << "test publisher failed";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(std::chrono::seconds(20)), 0) << "recorder did not finish cleanly on SIGINT";
}

struct Collected {
  std::mutex m;
  std::vector<std::vector<uint8_t>> samples;
};

// A RawType reader in this process.
class Sink : public fdds::DataReaderListener {
 public:
  Sink(fdds::DomainParticipant* p, const std::string& ros_topic, const std::string& type, bool reliable) {
    fdds::TypeSupport ts(new RawType(type));
    ts.register_type(p);
    topic_ = p->create_topic(dds_topic_from_ros(ros_topic), type, fdds::TOPIC_QOS_DEFAULT);
    participant_ = p;
    sub_ = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    reader_ = sub_->create_datareader(topic_, q, this);
    if (topic_ == nullptr || reader_ == nullptr) throw std::runtime_error("Sink: cannot subscribe to " + ros_topic);
  }
  ~Sink() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
    participant_->delete_subscriber(sub_);
    participant_->delete_topic(topic_);
  }
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  void on_data_available(fdds::DataReader* r) override {
    RawSample s;
    fdds::SampleInfo si;
    while (r->take_next_sample(&s, &si) == ReturnCode_t::RETCODE_OK) {
      if (!si.valid_data) continue;
      std::lock_guard<std::mutex> lk(got.m);
      got.samples.push_back(s.bytes);
    }
  }
  size_t count() {
    std::lock_guard<std::mutex> lk(got.m);
    return got.samples.size();
  }
  Collected got;

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

// RTPS carries serialized data in multiples of 4 bytes: Fast DDS pads the payload with zeros
// (XCDR1 allows it), so a reader, and hence the file, sees the padded bytes.
std::vector<uint8_t> padded(std::vector<uint8_t> b) {
  while (b.size() % 4 != 0) b.push_back(0);
  return b;
}

std::vector<mcap::Message> messages_of(const mcap::Reader& r, const std::string& topic) {
  uint16_t id = 0;
  for (const auto& [cid, ch] : r.channels()) {
    if (ch.topic == topic) id = cid;
  }
  std::vector<mcap::Message> out;
  r.read_messages([&](const mcap::Message& m) {
    if (m.channel_id == id) out.push_back(m);
    return true;
  });
  return out;
}

}  // namespace

TEST(RecordPlay, GivenAFastDdsWriterProcessWhenRecordedAndPlayedThenBytesMatch) {
  const auto frames = bagtest::load_frames(bagtest::default_frames_dir(), 10, kWidth, kHeight);
  const std::string file = (temp_dir() / "e2e.mcap").string();
  // GIVEN a plain Fast DDS writer process publishing images and strings
  // WHEN exabot_bag records both topics (zstd)
  record_publisher(file, {"--compression", "zstd", "/camera/image_raw", "/exabot/test_string"});

  // THEN the file follows the ros2 profile and holds exactly what was published
  mcap::Reader r(file);
  EXPECT_FALSE(r.info().recovered);
  EXPECT_EQ(r.info().profile, "ros2");
  bool saw_image = false;
  for (const auto& [id, ch] : r.channels()) {
    EXPECT_EQ(ch.message_encoding, "cdr");
    const auto& schema = r.schemas().at(ch.schema_id);
    EXPECT_EQ(schema.encoding, "ros2msg");
    if (ch.topic == "/camera/image_raw") {
      saw_image = true;
      EXPECT_EQ(schema.name, "sensor_msgs/msg/Image");
      const std::string text(schema.data.begin(), schema.data.end());
      EXPECT_NE(text.find("MSG: std_msgs/msg/Header"), std::string::npos) << text;
      const auto qos = qos_profiles_from_yaml(ch.metadata.at("offered_qos_profiles"));
      ASSERT_EQ(qos.size(), 1U);
      EXPECT_EQ(qos[0].reliability, QosReliability::reliable);
      EXPECT_EQ(qos[0].durability, QosDurability::volatile_);
    }
  }
  EXPECT_TRUE(saw_image);
  const auto images = messages_of(r, "/camera/image_raw");
  const auto strings = messages_of(r, "/exabot/test_string");
  ASSERT_EQ(images.size(), static_cast<size_t>(kCount));
  ASSERT_EQ(strings.size(), static_cast<size_t>(kCount));
  for (uint32_t i = 0; i < kCount; ++i) {
    EXPECT_EQ(images[i].data, padded(bagtest::image_message(i, frames))) << "image " << i;
    EXPECT_EQ(strings[i].data, padded(bagtest::string_message(i))) << "string " << i;
    EXPECT_GT(images[i].publish_time_ns, 0U);
    EXPECT_GE(images[i].log_time_ns + 1000000, images[i].publish_time_ns);  // received after sent (1 ms slack)
  }

  // WHEN played (remapped, at double rate, with /clock) into a reader in this process
  auto* p = create_participant(test::test_domain(), 32U << 20, "exabot_bag_test_sink");
  {
    Sink images_sink(p, "/replayed/image", "sensor_msgs::msg::dds_::Image_", true);
    Sink strings_sink(p, "/exabot/test_string", "std_msgs::msg::dds_::String_", true);
    Sink clock_sink(p, "/clock", "rosgraph_msgs::msg::dds_::Clock_", false);
    Child play({bin("exabot_bag"), "play", file, "--domain", domain_arg(), "--rate", "2", "--clock", "100",
                "--remap", "/camera/image_raw:=/replayed/image", "--wait-for-readers", "10"});
    ASSERT_EQ(play.wait(std::chrono::seconds(30)), 0);
    for (int i = 0; i < 100 && images_sink.count() < kCount; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // THEN every message arrives with identical bytes, in order
    std::lock_guard<std::mutex> lk(images_sink.got.m);
    ASSERT_EQ(images_sink.got.samples.size(), static_cast<size_t>(kCount));
    for (uint32_t i = 0; i < kCount; ++i) EXPECT_EQ(images_sink.got.samples[i], images[i].data) << "played image " << i;
    std::lock_guard<std::mutex> lk2(strings_sink.got.m);
    ASSERT_EQ(strings_sink.got.samples.size(), static_cast<size_t>(kCount));
    for (uint32_t i = 0; i < kCount; ++i) EXPECT_EQ(strings_sink.got.samples[i], strings[i].data);
    // and /clock carried bag times within the recording's span
    std::lock_guard<std::mutex> lk3(clock_sink.got.m);
    ASSERT_GT(clock_sink.got.samples.size(), 3U);
    const auto& last = clock_sink.got.samples.back();
    ASSERT_EQ(last.size(), 12U);
    uint32_t sec = 0;
    std::memcpy(&sec, last.data() + 4, 4);
    EXPECT_GE(sec, images.front().log_time_ns / 1000000000ULL);
    EXPECT_LE(sec, images.back().log_time_ns / 1000000000ULL);
  }
  {
    // WHEN played again with --topics selecting only the strings, at 4x
    Sink images_sink(p, "/camera/image_raw", "sensor_msgs::msg::dds_::Image_", true);
    Sink strings_sink(p, "/exabot/test_string", "std_msgs::msg::dds_::String_", true);
    Child play({bin("exabot_bag"), "play", file, "--domain", domain_arg(), "--rate", "4", "--topics",
                "/exabot/test_string", "--wait-for-readers", "10"});
    ASSERT_EQ(play.wait(std::chrono::seconds(30)), 0);
    for (int i = 0; i < 100 && strings_sink.count() < kCount; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // THEN only the strings are published
    EXPECT_EQ(strings_sink.count(), static_cast<size_t>(kCount));
    EXPECT_EQ(images_sink.count(), 0U);
  }
  destroy_participant(p);
}

TEST(RecordPlay, GivenARecordingKilledWithSigkillThenInfoReportsRecoveredAndTheChunksAreReadable) {
  const auto frames = bagtest::load_frames(bagtest::default_frames_dir(), 10, kWidth, kHeight);
  const std::string file = (temp_dir() / "killed.mcap").string();
  // GIVEN a recording with 50 ms chunks of a 30 Hz publisher
  Child rec({bin("exabot_bag"), "record", "-o", file, "--domain", domain_arg(), "--idl-dir", kIdlDir,
             "--chunk-duration-ms", "50", "--compression", "lz4", "--all"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Child pub({bin("exabot_bag_test_pub"), "--domain", domain_arg(), "--width", std::to_string(kWidth), "--height",
             std::to_string(kHeight), "--count", "45", "--rate-hz", "30"});
  ASSERT_EQ(pub.wait(std::chrono::seconds(30)), 0);
  // WHEN the recorder is killed without a chance to finish the file
  rec.signal(SIGKILL);
  rec.wait(std::chrono::seconds(10));
  // THEN info says recovered (JSON output) and the messages read are a gap-free, exact prefix
  const std::string json = file + ".info.json";
  Child info({bin("exabot_bag"), "info", file, "--json", json}, {.stdout_path = file + ".info.txt"});
  ASSERT_EQ(info.wait(std::chrono::seconds(20)), 0);
  const YAML::Node j = YAML::LoadFile(json);
  EXPECT_TRUE(j["recovered"].as<bool>());
  const auto n = j["message_count"].as<uint64_t>();
  EXPECT_GT(n, 30U);  // all but the last ~50 ms of 1.5 s of images
  mcap::Reader r(file);
  EXPECT_TRUE(r.info().recovered);
  const auto images = messages_of(r, "/camera/image_raw");
  EXPECT_EQ(images.size(), n);
  for (uint32_t i = 0; i < images.size(); ++i) ASSERT_EQ(images[i].data, padded(bagtest::image_message(i, frames))) << i;
}

TEST(RecordPlay, GivenBadArgumentsThenTheProgramExitsWithAnError) {
  Child a({bin("exabot_bag"), "play", "/nonexistent/file.mcap"});
  const int s1 = a.wait(std::chrono::seconds(10));
  EXPECT_TRUE(s1 > 0 && s1 < 128) << s1;
  Child b({bin("exabot_bag"), "record", "--compression", "gzip", "/x"});
  const int s2 = b.wait(std::chrono::seconds(10));
  EXPECT_EQ(s2, 2);
  Child c({bin("exabot_bag"), "frobnicate"});
  const int s3 = c.wait(std::chrono::seconds(10));
  EXPECT_EQ(s3, 2);
}

TEST(RecordPlay, GivenAnExistingOutputFileThenRecordRefusesUnlessOverwrite) {
  // Issue 15: `record -o` silently replaced an existing file.
  const std::string file = (temp_dir() / "exists.mcap").string();
  std::ofstream(file) << "keep me";
  Child a({bin("exabot_bag"), "record", "-o", file, "--domain", domain_arg(), "--duration-s", "0.2", "/x"});
  EXPECT_EQ(a.wait(std::chrono::seconds(10)), 2);
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "keep me");
  Child b({bin("exabot_bag"), "record", "-o", file, "--overwrite", "--domain", domain_arg(), "--duration-s", "0.2", "/x"});
  EXPECT_EQ(b.wait(std::chrono::seconds(20)), 0);
  EXPECT_NO_THROW(mcap::Reader r(file));
}

TEST(RecordPlay, GivenAFlippedByteInAChunkThenInfoFailsAndNamesTheChunk) {
  const std::string file = (temp_dir() / "flip.mcap").string();
  {
    mcap::WriterOptions opt;
    opt.chunk_size_bytes = 4096;
    mcap::Writer w(file, opt);
    const uint16_t s = w.add_schema("std_msgs/msg/String", "ros2msg", {'s'});
    const uint16_t c = w.add_channel(s, "/chatter", "cdr", {});
    std::vector<uint8_t> body(1000);
    for (uint32_t i = 0; i < 20; ++i) {
      for (size_t k = 0; k < body.size(); ++k) body[k] = static_cast<uint8_t>(i * 7 + k);
      w.write(c, i, 1000 + i, 1000 + i, body.data(), body.size());
    }
    w.close();
  }
  Child ok({bin("exabot_bag"), "info", file});
  EXPECT_EQ(ok.wait(std::chrono::seconds(10)), 0);
  const auto chunks = mcap::Reader(file).info().chunks;
  ASSERT_GT(chunks.size(), 2U);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(chunks[1].chunk_start_offset + chunks[1].chunk_length - 20));
    f.put('\x33');
  }
  const std::string json = (temp_dir() / "flip_info.json").string();
  Child bad({bin("exabot_bag"), "info", file, "--json", json});
  EXPECT_EQ(bad.wait(std::chrono::seconds(10)), 1);
  std::ifstream in(json);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"damaged_chunks\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"index\": 1"), std::string::npos) << text;
}

TEST(Player, GivenBadOptionsThenValidateThrows) {
  PlayerOptions o;
  EXPECT_THROW(o.validate(), std::invalid_argument);  // no file
  o.input_file = "x.mcap";
  o.rate = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.rate = 1;
  o.clock_hz = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  std::atomic<bool> stop{false};
  o.clock_hz = 40;
  o.input_file = "/nonexistent.mcap";
  EXPECT_THROW(play(o, stop), mcap::IoError);
}

TEST(Player, GivenATimeThenClockBytesAreCdrSecAndNanosec) {
  const auto b = serialize_clock(12'000'000'345ULL);
  const std::vector<uint8_t> expected = {0, 1, 0, 0, 12, 0, 0, 0, 0x59, 0x01, 0, 0};
  EXPECT_EQ(b, expected);
}

TEST(Recorder, GivenBadOptionsThenValidateThrows) {
  RecorderOptions o;
  EXPECT_THROW(o.validate(), std::invalid_argument);  // no output file
  o.output_file = "x.mcap";
  EXPECT_THROW(o.validate(), std::invalid_argument);  // neither topics nor all
  o.all = true;
  o.topics = {"/a"};
  EXPECT_THROW(o.validate(), std::invalid_argument);  // both
  o.topics.clear();
  EXPECT_NO_THROW(o.validate());
  o.shm_segment_bytes = 1000;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.shm_segment_bytes = 32U << 20;
  o.writer.chunk_size_bytes = 1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}
