// exabot_bag_test_pub: a plain Fast DDS writer of deterministic sensor_msgs/Image (real frames)
// and std_msgs/String messages, for the bag tests and the benchmark.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/bag/testing/test_messages.hpp"

namespace fdds = eprosima::fastdds::dds;
using namespace exabot::bag;

namespace {
const char* kHelp = R"(usage: exabot_bag_test_pub [options]
Publishes sensor_msgs/msg/Image rgb8 frames (real images) and optionally std_msgs/msg/String.
  --topic NAME        image topic (default /camera/image_raw)
  --string-topic NAME also publish a String per frame on NAME
  --width W --height H  frame size in pixels (default 640 x 480)
  --hz F              frames per second (default 30)
  --count N           frames to publish (default 30)
  --best-effort       BEST_EFFORT instead of RELIABLE
  --transient-local   TRANSIENT_LOCAL instead of VOLATILE
  --wait-match S      wait up to S s for a reader before publishing (default 10)
  --frames-dir DIR    images to use (default shared data season_pair/season_00)
  --domain N          DDS domain (default $ROS_DOMAIN_ID or 0)
Prints "published N" on stdout.
)";

[[noreturn]] void bad(const std::string& m) {
  std::cerr << "exabot_bag_test_pub: " << m << "\n";
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  std::string topic = "/camera/image_raw", string_topic, frames_dir = testing::default_frames_dir();
  int width = 640, height = 480, count = 30;
  double hz = 30, wait_match = 10;
  bool best_effort = false, transient = false;
  uint32_t domain = domain_from_env();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) bad("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    } else if (a == "--topic") topic = val();
    else if (a == "--string-topic") string_topic = val();
    else if (a == "--width") width = std::atoi(val().c_str());
    else if (a == "--height") height = std::atoi(val().c_str());
    else if (a == "--hz") hz = std::atof(val().c_str());
    else if (a == "--count") count = std::atoi(val().c_str());
    else if (a == "--best-effort") best_effort = true;
    else if (a == "--transient-local") transient = true;
    else if (a == "--wait-match") wait_match = std::atof(val().c_str());
    else if (a == "--frames-dir") frames_dir = val();
    else if (a == "--domain") domain = static_cast<uint32_t>(std::atoi(val().c_str()));
    else bad("unknown option '" + a + "'");
  }
  if (width <= 0 || height <= 0) bad("--width/--height must be positive");
  if (!(hz > 0)) bad("--hz must be positive");
  if (count < 0) bad("--count must be >= 0");
  try {
    const auto frames = testing::load_frames(frames_dir, 10, width, height);
    auto* p = create_participant(domain, 32U << 20, "exabot_bag_test_pub");
    auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    QosProfile qos;
    qos.history = QosHistory::keep_last;
    qos.depth = 10;
    qos.reliability = best_effort ? QosReliability::best_effort : QosReliability::reliable;
    qos.durability = transient ? QosDurability::transient_local : QosDurability::volatile_;
    const auto wq = writer_qos_from_profile(qos);
    auto make = [&](const std::string& name, const std::string& type) {
      fdds::TypeSupport ts(new RawType(type));
      ts.register_type(p);
      auto* t = p->create_topic(dds_topic_from_ros(name), type, fdds::TOPIC_QOS_DEFAULT);
      return pub->create_datawriter(t, wq);
    };
    auto* image_writer = make(topic, "sensor_msgs::msg::dds_::Image_");
    fdds::DataWriter* string_writer = string_topic.empty() ? nullptr : make(string_topic, "std_msgs::msg::dds_::String_");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_match);
    while (std::chrono::steady_clock::now() < deadline) {
      fdds::PublicationMatchedStatus a, b;
      image_writer->get_publication_matched_status(a);
      b.current_count = 1;
      if (string_writer) string_writer->get_publication_matched_status(b);
      if (a.current_count > 0 && b.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // The reader side creates its reader after discovery; give it time to match too.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto period = std::chrono::duration<double>(1.0 / hz);
    auto next = std::chrono::steady_clock::now();
    int published = 0;
    RawSample s;
    for (int seq = 0; seq < count; ++seq) {
      s.bytes = testing::image_message(static_cast<uint32_t>(seq), frames);
      if (image_writer->write(&s)) ++published;
      if (string_writer) {
        s.bytes = testing::string_message(static_cast<uint32_t>(seq));
        string_writer->write(&s);
      }
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    image_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    if (string_writer) string_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    std::cout << "published " << published << std::endl;
    destroy_participant(p);
  } catch (const std::exception& e) {
    std::cerr << "exabot_bag_test_pub: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
