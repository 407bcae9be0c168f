// exabot_bag_test_pub: a plain Fast DDS writer of deterministic sensor_msgs/Image (real frames)
// and std_msgs/String messages, for the bag tests and the benchmark.
#include <chrono>
#include <iostream>
#include <limits>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "exabot/bag/dds_support.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/bag/testing/test_messages.hpp"

namespace fdds = eprosima::fastdds::dds;
using namespace exabot::bag;
namespace cli = exabot::cli;

namespace {

struct PubArgs {
  std::string topic = "/camera/image_raw", string_topic, frames_dir = testing::default_frames_dir();
  int width = 640, height = 480, count = 30;
  double hz = 30, wait_match = 10;
  bool best_effort = false, transient = false;
  uint32_t domain = 0;
};

int publish(const PubArgs& a) {
  const auto frames = testing::load_frames(a.frames_dir, 10, a.width, a.height);
  auto* p = create_participant(a.domain, 32U << 20, "exabot_bag_test_pub");
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  QosProfile qos;
  qos.history = QosHistory::keep_last;
  qos.depth = 10;
  qos.reliability = a.best_effort ? QosReliability::best_effort : QosReliability::reliable;
  qos.durability = a.transient ? QosDurability::transient_local : QosDurability::volatile_;
  const auto wq = writer_qos_from_profile(qos);
  auto make = [&](const std::string& name, const std::string& type) {
    fdds::TypeSupport ts(new RawType(type));
    ts.register_type(p);
    auto* t = p->create_topic(dds_topic_from_ros(name), type, fdds::TOPIC_QOS_DEFAULT);
    return pub->create_datawriter(t, wq);
  };
  auto* image_writer = make(a.topic, "sensor_msgs::msg::dds_::Image_");
  fdds::DataWriter* string_writer =
      a.string_topic.empty() ? nullptr : make(a.string_topic, "std_msgs::msg::dds_::String_");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait_match);
  while (std::chrono::steady_clock::now() < deadline) {
    fdds::PublicationMatchedStatus image_match, string_match;
    image_writer->get_publication_matched_status(image_match);
    string_match.current_count = 1;
    if (string_writer) string_writer->get_publication_matched_status(string_match);
    if (image_match.current_count > 0 && string_match.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The reader side creates its reader after discovery; give it time to match too.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto period = std::chrono::duration<double>(1.0 / a.hz);
  auto next = std::chrono::steady_clock::now();
  int published = 0;
  RawSample s;
  for (int seq = 0; seq < a.count; ++seq) {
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
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bag_test_pub",
               "Publishes sensor_msgs/msg/Image rgb8 frames (real images) and optionally std_msgs/msg/String.");
  PubArgs a;
  auto& r = app.root();
  r.add_option("--topic", a.topic, "image topic (default /camera/image_raw)")->type_name("NAME");
  r.add_option("--string-topic", a.string_topic, "also publish a String per frame on NAME")->type_name("NAME");
  cli::add_number(r, "--width", a.width, "W", "frame width in pixels (default 640)")->check(cli::in_range(1, 8192));
  cli::add_number(r, "--height", a.height, "H", "frame height in pixels (default 480)")->check(cli::in_range(1, 8192));
  cli::add_rate_flag(r, a.hz, "frames per second (default 30)");
  cli::add_number(r, "--count", a.count, "N", "frames to publish (default 30)")
      ->check(cli::in_range(0, std::numeric_limits<int>::max()));
  r.add_flag("--best-effort", a.best_effort, "BEST_EFFORT instead of RELIABLE");
  r.add_flag("--transient-local", a.transient, "TRANSIENT_LOCAL instead of VOLATILE");
  cli::add_number(r, "--wait-match", a.wait_match, "S",
                  "wait up to S s for a reader before publishing (default 10)")
      ->check(cli::in_range(0.0, 3600.0));
  r.add_option("--frames-dir", a.frames_dir, "images to use (default shared data season_pair/season_00)")
      ->type_name("DIR");
  auto* domain_flag = cli::add_domain_flag(r, a.domain, "DDS domain (default $ROS_DOMAIN_ID or 0)");
  app.footer("Prints \"published N\" on stdout. Exit status: 0 ok, 1 failed, 2 bad usage.");
  return app.run(argc, argv, [&] {
    if (domain_flag->count() == 0) a.domain = domain_from_env();
    return publish(a);
  });
}
