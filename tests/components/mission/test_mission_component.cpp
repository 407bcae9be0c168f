// The mission component over real Fast DDS, with the REAL landmark_mapper and teleop in the same
// executor (the mapper's /teach/command remapped to /mission/mapper_command, as in
// params/hybrid_teach.yaml): the test plays the robot (/odom, camera frames of season_00), the
// path follower (/path_follower/model and detection) and the operator (teleop words, TeachCommands,
// goals), then checks topics and the map directory the mission wrote.
//   1. Teach: a landmark segment taught by the real mapper, a driven path edge with its appearance,
//      a named place, a given path edge; SAVE_MAP -> a map directory with both edge kinds that
//      maps::load_map reads (format version 3).
//   2. Go to a place in that map: MissionRoute, the navigator command with the edge ids and the
//      azimuth offset, the scripted navigator's "done", the seeded path edges ending by odometry.
//   3. A save that fails ends the executor with exit code 1 (shutdown_after_save).
//   1b. /mission/map (transient local) follows the teach: the draft's places and edges as taught,
//      then the saved map with its path; a reader that joins late still gets it.
//   4. Its services: ~/save_map answers once the map is saved (it waits for the mapper), refuses
//      when not teaching; ~/go_to_place refuses while teaching, an unknown place, a second goal.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <future>
#include <unistd.h>

#include "../../executor/test_support.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/testkit/service_call.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/maps/map_storage.hpp"
#include "test_frames.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
using exabot::testing::Recorded;
namespace TC = exabot_msgs::msg::TeachCommand_Constants;
namespace fs = std::filesystem;

namespace {

const std::string kMissionLib = EXABOT_MISSION_LIB;
const std::string kMapperLib = EXABOT_MAPPER_LIB;
const std::string kTeleopLib = EXABOT_TELEOP_LIB;

QoS deep() {
  QoS q = QoS::default_profile();
  q.depth = 1000;
  return q;
}

// The rest of the hybrid system, played by the test: publishes what the robot, the camera, the
// path follower, the navigator and the operator would; records what the mission publishes.
class MissionProbe : public Component {
 public:
  explicit MissionProbe(Context& ctx)
      : odom(ctx.create_publisher<nav_msgs::msg::Odometry>("/odom")),
        image(ctx.create_publisher<sensor_msgs::msg::Image>("/camera/image_raw", QoS::camera())),
        teach(ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/teach/command")),
        key(ctx.create_publisher<std_msgs::msg::String>("/teleop/key")),
        goal(ctx.create_publisher<std_msgs::msg::String>("/mission/goal")),
        model(ctx.create_publisher<exabot_msgs::msg::PathModel>("/path_follower/model")),
        detection(ctx.create_publisher<exabot_msgs::msg::PathDetection>("/path_follower/detection")),
        nav_status(ctx.create_publisher<exabot_msgs::msg::LandmarkNavStatus>("/landmark_navigator/status", deep())) {
    record(ctx, "/mission/status", deep(), status);
    record(ctx, "/mission/route", QoS::transient_local(10), route);
    record(ctx, "/mission/map", QoS::transient_local(10), map);
    record(ctx, "/mission/active_primitive", QoS::transient_local(10), primitive);
    record(ctx, "/mission/speed_scale", QoS::transient_local(10), speed);
    record(ctx, "/mission/navigator_command", deep(), nav_command);
    record(ctx, "/path_follower/seed_model", QoS::transient_local(10), seed);
    record(ctx, "/landmark_mapper/status", deep(), mapper_status);
  }

  Publisher<nav_msgs::msg::Odometry>::SharedPtr odom;
  Publisher<sensor_msgs::msg::Image>::SharedPtr image;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr teach;
  Publisher<std_msgs::msg::String>::SharedPtr key, goal;
  Publisher<exabot_msgs::msg::PathModel>::SharedPtr model;
  Publisher<exabot_msgs::msg::PathDetection>::SharedPtr detection;
  Publisher<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr nav_status;
  Recorded<exabot_msgs::msg::MissionStatus> status;
  Recorded<exabot_msgs::msg::MissionRoute> route;
  Recorded<exabot_msgs::msg::MissionMap> map;
  Recorded<std_msgs::msg::String> primitive;
  Recorded<std_msgs::msg::Float32> speed;
  Recorded<exabot_msgs::msg::TeachCommand> nav_command;
  Recorded<exabot_msgs::msg::PathModel> seed;
  Recorded<exabot_msgs::msg::LandmarkTeachStatus> mapper_status;
  std::vector<std::function<std::size_t()>> writers;  // matched writers per recorded topic

 private:
  template <class Msg>
  void record(Context& ctx, const std::string& topic, QoS qos, Recorded<Msg>& rec) {
    auto sub = ctx.create_subscription<Msg>(topic, qos, [&rec](std::shared_ptr<const Msg> m) { rec.record(std::move(m)); });
    writers.push_back([sub] { return sub->publisher_count(); });
    subs_.push_back(sub);
  }
  std::vector<std::shared_ptr<void>> subs_;
};

exabot_msgs::msg::PathModel path_model_message() {
  exabot_msgs::msg::PathModel m;
  m.weight({400.0F, 900.0F});
  m.mean_hsv({30.0F, 80.0F, 120.0F, 35.0F, 90.0F, 110.0F});
  m.cov_hsv({25, 0, 0, 0, 16, 0, 0, 0, 9, 36, 0, 0, 0, 25, 0, 0, 0, 16});
  return m;
}

// The robot side of params/hybrid_teach.yaml without the hardware: mission, landmark_mapper (its
// /teach/command remapped to /mission/mapper_command) and teleop (words on /teleop/key).
std::string robot_composition(const std::string& map_dir, const std::string& mission_extra = "") {
  return "threads: 2\ntransport: camera\ncomponents:\n"
         "  - name: mission\n"
         "    plugin: {library: " + kMissionLib + ", class: exabot::mission::Mission}\n"
         "    parameters: {map_path: " + map_dir + ", status_rate_hz: 5.0, lost_timeout_s: 30.0, "
         "teach_input_timeout_s: 60.0" + mission_extra + "}\n"
         "    remappings: {odom: /odom}\n"
         "  - name: landmark_mapper\n"
         "    plugin: {library: " + kMapperLib + ", class: exabot::landmark_mapper::LandmarkMapper}\n"
         "    parameters: {save_on_stop: false, max_features: 500, odom_wait_ms: 2000}\n"
         "    remappings: {image_raw: /camera/image_raw, odom: /odom, /teach/command: /mission/mapper_command}\n"
         "  - name: teleop\n"
         "    plugin: {library: " + kTeleopLib + ", class: exabot::teleop::Teleop}\n"
         "    parameters: {keyboard: false}\n"
         "    remappings: {teleop/key: /teleop/key, teleop/cmd_vel: /teleop/cmd_vel}\n";
}

struct Rig {
  Executor robot, probe_ex;
  MissionProbe* probe = nullptr;
  int64_t stamp_ns = 1000000000;
  double x_m = 0.0, yaw_rad = 0.0;

  explicit Rig(const std::string& composition)
      : robot(parse_composition(composition, "robot.yaml")),
        probe_ex(exabot::testing::one_component("probe", "builtin", "MissionProbe", "{}")) {
    robot.start();
    probe_ex.start();
    probe = dynamic_cast<MissionProbe*>(probe_ex.component("probe"));
  }
  ~Rig() {
    probe_ex.shutdown();
    robot.shutdown();
  }
  bool ready() {
    const bool matched = eventually([&] {
      if (probe->odom->subscription_count() < 2 || probe->image->subscription_count() == 0 ||
          probe->teach->subscription_count() == 0 || probe->key->subscription_count() == 0 ||
          probe->goal->subscription_count() == 0 || probe->model->subscription_count() == 0 ||
          probe->detection->subscription_count() == 0 || probe->nav_status->subscription_count() == 0) {
        return false;
      }
      for (const auto& w : probe->writers) {
        if (w() == 0) return false;
      }
      return true;
    });
    std::this_thread::sleep_for(300ms);  // the writers learn of our readers a little after we see them
    return matched;
  }
  void odom(double x, double yaw) {
    x_m = x;
    yaw_rad = yaw;
    stamp_ns += 50000000;
    probe->odom->publish(exabot::testing::odom_message(stamp_ns, x, 0.0, yaw));
  }
  void say(const std::string& word) {
    std_msgs::msg::String m;
    m.data(word);
    probe->key->publish(m);
  }
  void command(uint8_t kind, const std::string& argument = "", float length_m = 0.0F) {
    exabot_msgs::msg::TeachCommand c = exabot::testing::teach_message(kind, argument);
    c.length_m(length_m);
    probe->teach->publish(c);
  }
  void go_to(const std::string& place) {
    std_msgs::msg::String m;
    m.data(place);
    probe->goal->publish(m);
  }
  void navigator(const std::string& state, float confidence) {
    exabot_msgs::msg::LandmarkNavStatus s;
    s.state(state);
    s.confidence(confidence);
    s.segment_count(1);
    probe->nav_status->publish(s);
  }
  void detection(float confidence) {
    exabot_msgs::msg::PathDetection d;
    d.found(true);
    d.status("ok");
    d.confidence(confidence);
    probe->detection->publish(d);
  }
  // The latest mission status satisfies `pred` (within 10 s).
  bool status_is(const std::function<bool(const exabot_msgs::msg::MissionStatus&)>& pred) {
    return eventually([&] {
      auto s = probe->status.last();
      return s && pred(*s);
    });
  }
  bool primitive_is(const std::string& name) {
    return eventually([&] {
      auto p = probe->primitive.last();
      return p && p->data() == name;
    });
  }
  bool mapper_said(const std::string& event, std::size_t from) {
    return eventually([&] {
      const auto all = probe->mapper_status.copy();
      for (std::size_t i = from; i < all.size(); ++i) {
        if (all[i]->event() == event) return true;
      }
      return false;
    });
  }
};

std::string state_of(const Rig& r) {
  auto s = r.probe->status.last();
  return s ? s->state() + " '" + s->message() + "'" : "(none)";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_mission_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::remove_all(dir.string() + "_staging");
  return dir;
}

}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(MissionProbe)

TEST(MissionComponent, GivenATeachOverTopics_WhenSaved_ThenTheMapHasBothEdgeKindsAndAGoalDrivesIt) {
  exabot::testing::claim_domain();
  const fs::path dir = fresh_dir("teach");
  Rig r(robot_composition(dir.string()));
  ASSERT_NE(r.probe, nullptr);
  ASSERT_TRUE(r.ready());
  auto& p = *r.probe;
  // GIVEN the latched initial state: nothing active, full speed, idle.
  EXPECT_TRUE(r.primitive_is(""));
  ASSERT_TRUE(eventually([&] { return p.speed.last() && p.speed.last()->data() == 1.0F; }));
  EXPECT_TRUE(r.status_is([](const auto& s) { return s.state() == "idle"; }));

  // WHEN teleop's "start_teach" with the robot facing 0.2 rad THEN teaching at "start".
  for (int i = 0; i < 3; ++i) r.odom(0.0, 0.2);  // the mapper and the mission both need it
  ASSERT_TRUE(r.status_is([](const auto&) { return true; }));
  r.say("start_teach");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "teaching" && s.from_place() == "start"; }))
      << state_of(r);

  // A landmark segment taught by the real mapper: 8 season_00 frames, 0.2 m apart by odometry.
  const std::size_t before_start = p.mapper_status.size();
  r.say("start_segment");
  ASSERT_TRUE(r.mapper_said("started", before_start)) << "START_SEGMENT reached the mapper through the mission";
  for (int i = 0; i < 8; ++i) {
    const cv::Mat frame = exabot::testing::season_frame("season_00", i, 0.5);
    ASSERT_FALSE(frame.empty()) << "season_pair frame " << i;
    const std::size_t seen = p.mapper_status.size();
    r.odom(0.2 * i, 0.2);
    p.image->publish(exabot::testing::image_message(frame, r.stamp_ns));
    ASSERT_TRUE(r.mapper_said("frame", seen)) << "frame " << i;
  }
  const std::size_t before_end = p.mapper_status.size();
  r.say("end_segment");
  ASSERT_TRUE(r.mapper_said("ended", before_end));
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.from_place() == "place_1" && s.edge_count() == 1; }))
      << state_of(r);

  // A path edge: the path follower drives 3 m (its model on every frame), the heading turns 0.3 rad.
  r.say("start_path");
  ASSERT_TRUE(r.primitive_is("path_follower"));
  for (int k = 1; k <= 6; ++k) {
    p.model->publish(path_model_message());
    r.odom(1.4 + 0.5 * k, 0.5);
  }
  ASSERT_TRUE(r.status_is([](const auto& s) { return std::abs(s.edge_distance_m() - 3.0F) < 1e-3F; })) << state_of(r);
  r.say("end_path");
  ASSERT_TRUE(r.primitive_is(""));
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.edge_count() == 2; })) << state_of(r);
  r.say("name_place");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.from_place() == "mark_1"; })) << state_of(r);
  // A path edge of a known length, not driven.
  r.command(TC::ADD_PATH_EDGE, "far", 2.5F);
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.from_place() == "far" && s.edge_count() == 3; })) << state_of(r);

  // THEN /mission/map shows the draft as taught: 4 places, the landmark edge (its odometric
  // length) and two path edges.
  ASSERT_TRUE(eventually([&] { return p.map.last() && p.map.last()->edge_ids().size() == 3; }));
  {
    const auto m = p.map.last();
    EXPECT_EQ(m->node_ids(), (std::vector<uint32_t>{0, 1, 2, 3}));
    EXPECT_EQ(m->node_names(), (std::vector<std::string>{"start", "place_1", "mark_1", "far"}));
    EXPECT_EQ(m->edge_ids(), (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(m->edge_from(), (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(m->edge_to(), (std::vector<uint32_t>{1, 2, 3}));
    EXPECT_EQ(m->edge_primitives(), (std::vector<std::string>{"landmark_navigator", "path_follower", "path_follower"}));
    ASSERT_EQ(m->edge_lengths_m().size(), 3U);
    EXPECT_NEAR(m->edge_lengths_m()[0], 1.4F, 1e-4F);
    EXPECT_NEAR(m->edge_lengths_m()[1], 3.0F, 1e-4F);
    EXPECT_NEAR(m->edge_lengths_m()[2], 2.5F, 1e-4F);
  }
  const auto first_map = p.map.copy().front();
  EXPECT_TRUE(first_map->node_ids().empty()) << "no map at start: an empty one";

  // WHEN "save" (SAVE_MAP without argument: the mission's map_path) THEN the mapper saves to the
  // staging directory and the mission writes the hybrid map.
  r.say("save");
  ASSERT_TRUE(r.status_is([&](const auto& s) { return s.message() == "map saved to '" + dir.string() + "'"; }))
      << state_of(r);
  // THEN /mission/map names the saved map's directory; a reader that joins now still gets it
  // (transient local), with the places and edges of the saved map.
  ASSERT_TRUE(eventually([&] { return p.map.last() && p.map.last()->map_path() == dir.string(); }));
  {
    Executor late_ex(exabot::testing::one_component("late", "builtin", "MissionProbe", "{}"));
    late_ex.start();
    auto* late_probe = dynamic_cast<MissionProbe*>(late_ex.component("late"));
    ASSERT_NE(late_probe, nullptr);
    ASSERT_TRUE(eventually([&] { return late_probe->map.last() && late_probe->map.last()->map_path() == dir.string(); }))
        << "a late reader of /mission/map gets the latest map";
    EXPECT_EQ(late_probe->map.last()->node_names(), (std::vector<std::string>{"start", "place_1", "mark_1", "far"}));
    EXPECT_EQ(late_probe->map.last()->edge_to(), (std::vector<uint32_t>{1, 2, 3}));
    late_ex.shutdown();
  }
  const maps::TopologicalMap staging = maps::load_map(dir.string() + "_staging");
  ASSERT_EQ(staging.edges().size(), 1U);
  const maps::TopologicalMap map = maps::load_map(dir);
  ASSERT_EQ(map.nodes().size(), 4U);
  EXPECT_EQ(map.node(0).name, "start");
  EXPECT_EQ(map.node(1).name, "place_1");
  EXPECT_EQ(map.node(2).name, "mark_1");
  EXPECT_EQ(map.node(3).name, "far");
  ASSERT_EQ(map.edges().size(), 3U);
  const auto* landmark = std::get_if<maps::LandmarkSegment>(&map.edge(0).kind);
  ASSERT_NE(landmark, nullptr);
  const auto& taught = std::get<maps::LandmarkSegment>(staging.edge(staging.chain()[0]).kind);
  EXPECT_EQ(landmark->landmarks, taught.landmarks) << "the mapper's landmarks, unchanged";
  EXPECT_FALSE(landmark->landmarks.empty());
  EXPECT_NEAR(landmark->length_m, 1.4, 1e-6);
  EXPECT_NEAR(landmark->azimuth_rad, 0.0, 1e-6) << "map frame: the heading at START_TEACH (0.2) is 0";
  EXPECT_NEAR(taught.azimuth_rad, 0.2, 1e-6) << "the mapper's own azimuth is the raw odometric heading";
  const auto* driven = std::get_if<maps::PathFollowingEdge>(&map.edge(1).kind);
  ASSERT_NE(driven, nullptr);
  EXPECT_NEAR(driven->length_m, 3.0, 1e-6);
  ASSERT_TRUE(driven->end_azimuth_rad);
  EXPECT_NEAR(*driven->end_azimuth_rad, 0.3, 1e-6);
  ASSERT_EQ(driven->appearance.size(), 2U);
  EXPECT_EQ(driven->appearance[0].weight, 900.0) << "heaviest first";
  EXPECT_EQ(driven->appearance[0].mean_hsv[0], 35.0);
  EXPECT_EQ(driven->appearance[1].cov_hsv[4], 16.0);
  const auto* given = std::get_if<maps::PathFollowingEdge>(&map.edge(2).kind);
  ASSERT_NE(given, nullptr);
  EXPECT_NEAR(given->length_m, 2.5, 1e-6);
  EXPECT_FALSE(given->end_azimuth_rad);
  EXPECT_NE(exabot::testing::read_file((dir / "map.yaml").string()).find("format_version: 3"), std::string::npos);

  // Go to a place: STOP teaching, the robot is carried back to "start" and told so.
  r.say("stop_all");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "stopped"; })) << state_of(r);
  r.command(TC::NAME_PLACE, "start");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.message() == "the robot is at 'start'"; })) << state_of(r);
  r.odom(0.0, 0.25);  // odometry goes on (x drops back: it is a synthetic pose)
  const std::size_t nav_before = p.nav_command.size();
  r.go_to("far");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "going" && s.goal() == "far"; })) << state_of(r);
  ASSERT_TRUE(eventually([&] { return p.route.last() && p.route.last()->goal() == "far"; }));
  const auto route = p.route.last();
  EXPECT_EQ(route->edge_ids(), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(route->places(), (std::vector<std::string>{"start", "place_1", "mark_1", "far"}));
  EXPECT_EQ(route->primitives(), (std::vector<std::string>{"landmark_navigator", "path_follower", "path_follower"}));
  EXPECT_NEAR(route->length_m(), 1.4 + 3.0 + 2.5, 1e-4);
  EXPECT_TRUE(r.primitive_is("landmark_navigator"));
  ASSERT_TRUE(eventually([&] { return p.nav_command.size() > nav_before; }));
  const auto start_replay = p.nav_command.last();
  EXPECT_EQ(start_replay->command(), TC::START_REPLAY);
  EXPECT_EQ(start_replay->argument(), dir.string());
  EXPECT_EQ(start_replay->edge_ids(), (std::vector<uint32_t>{0}));
  EXPECT_NEAR(start_replay->azimuth_offset_rad(), 0.2, 1e-6) << "the map frame of this teach: its heading 0.2";
  // The navigator (scripted statuses) turns, follows and is done.
  r.navigator("turning", 0.0F);
  r.navigator("following", 0.9F);
  r.odom(1.4, 0.25);
  ASSERT_TRUE(r.status_is([](const auto& s) { return std::abs(s.edge_distance_m() - 1.4F) < 1e-3F; })) << state_of(r);
  r.navigator("done", 0.0F);
  ASSERT_TRUE(r.primitive_is("path_follower")) << state_of(r);
  ASSERT_TRUE(eventually([&] { return p.seed.last() && p.seed.last()->weight().size() == 2; }))
      << "the path edge's appearance seeds the path follower";
  EXPECT_EQ(p.seed.last()->mean_hsv()[0], 35.0F) << "heaviest element first";
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.edge_index() == 1 && s.from_place() == "place_1"; }))
      << state_of(r);
  // The path edge ends by odometry (3 m), then the given one (2.5 m): arrived. Each drive ends a
  // hair (1 cm) past the length: the odometer is a floating-point sum of 0.5 m steps.
  for (int k = 1; k <= 6; ++k) {
    r.detection(0.8F);
    r.odom(1.4 + 0.5 * k, 0.55);
  }
  r.odom(4.41, 0.55);
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.edge_index() == 2 && s.from_place() == "mark_1"; }))
      << state_of(r);
  for (int k = 1; k <= 5; ++k) {
    r.detection(0.8F);
    r.odom(4.41 + 0.5 * k, 0.55);
  }
  r.odom(6.92, 0.55);
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "done" && s.message() == "arrived at 'far'"; }))
      << state_of(r);
  EXPECT_TRUE(r.primitive_is(""));
  EXPECT_TRUE(p.seed.last()->weight().empty()) << "the seed is cleared after the path edge";
  fs::remove_all(dir);
  fs::remove_all(dir.string() + "_staging");
}

TEST(MissionComponent, GivenShutdownAfterSave_WhenTheSaveFails_ThenTheExecutorEndsWithExitCodeOne) {
  exabot::testing::claim_domain();
  // A map directory whose parent is a file: save_map cannot create it.
  const fs::path blocker = fresh_dir("blocker");
  exabot::testing::write_file(blocker.filename().string(), "not a folder");
  const fs::path file = fs::path(exabot::testing::temp_dir()) / blocker.filename();
  const std::string dir = (file / "map").string();
  Rig r(robot_composition(dir, ", shutdown_after_save: true"));
  ASSERT_TRUE(r.ready());
  auto spin = std::async(std::launch::async, [&] { return r.robot.spin(); });
  r.odom(0.0, 0.0);
  ASSERT_TRUE(r.status_is([](const auto&) { return true; }));
  r.command(TC::START_TEACH, "dock");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "teaching"; })) << state_of(r);
  r.command(TC::ADD_PATH_EDGE, "", 4.0F);
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.edge_count() == 1; })) << state_of(r);
  r.command(TC::SAVE_MAP);
  ASSERT_TRUE(r.status_is([&](const auto& s) {
    return s.message().find("SAVE_MAP: cannot save the hybrid map to '" + dir + "'") == 0;
  })) << state_of(r);
  ASSERT_EQ(spin.wait_for(20s), std::future_status::ready) << "the executor was asked to shut down";
  EXPECT_EQ(spin.get(), 1);
}

TEST(MissionComponent, GivenInvalidParameters_ThenLoadingFailsNamingTheKey) {
  exabot::testing::claim_domain();
  for (const std::string& params : {std::string("{loops: 0}"), std::string("{slow_factor: 0.0}"),
                                    std::string("{autostart: later}"), std::string("{start_place: ''}")}) {
    Executor ex(exabot::testing::one_component("mission", kMissionLib, "exabot::mission::Mission", params));
    try {
      ex.load();
      FAIL() << params << " was accepted";
    } catch (const ParameterError& e) {
      const std::string key = params.substr(1, params.find(':') - 1);
      EXPECT_EQ(e.key(), key) << e.what();
    }
  }
}

TEST(MissionComponent, GivenAutostartReplayOfAMissingMap_ThenStartFailsNamingTheMap) {
  exabot::testing::claim_domain();
  const fs::path dir = fresh_dir("missing");
  Executor ex(exabot::testing::one_component("mission", kMissionLib, "exabot::mission::Mission",
                                             "{autostart: replay, map_path: " + dir.string() + "}"));
  try {
    ex.start();
    FAIL() << "a missing map was accepted";
  } catch (const ComponentError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load the map '" + dir.string() + "'"), std::string::npos) << e.what();
  }
  ex.shutdown();
}

// ---------------------------------------------------------------- services

namespace {

// Clients of the mission's services, as a ROS 2 user calls them (`ros2 service call`).
class MissionServiceCaller : public Component {
 public:
  explicit MissionServiceCaller(Context& ctx)
      : go(ctx.create_client<exabot_msgs::srv::GoToPlace>("/mission/go_to_place")),
        save(ctx.create_client<exabot_msgs::srv::SaveMap>("/mission/save_map")) {}
  Client<exabot_msgs::srv::GoToPlace>::SharedPtr go;
  Client<exabot_msgs::srv::SaveMap>::SharedPtr save;
};

using exabot::testing::call_service;

exabot_msgs::srv::SaveMap_Request save_request(const std::string& path) {
  exabot_msgs::srv::SaveMap_Request rq;
  rq.path(path);
  return rq;
}
exabot_msgs::srv::GoToPlace_Request goal_request(const std::string& place) {
  exabot_msgs::srv::GoToPlace_Request rq;
  rq.place(place);
  return rq;
}

}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(MissionServiceCaller)

TEST(MissionComponent, GivenItsServices_ThenSaveMapAnswersWhenTheMapIsSavedAndGoToPlaceAsAGoal) {
  exabot::testing::claim_domain();
  const fs::path dir = fresh_dir("services");
  Rig r(robot_composition(dir.string()));
  ASSERT_TRUE(r.ready());
  Executor callers(exabot::testing::one_component("caller", "builtin", "MissionServiceCaller", "{}"));
  callers.start();
  auto* c = dynamic_cast<MissionServiceCaller*>(callers.component("caller"));
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(c->go->wait_for_service(10s));
  ASSERT_TRUE(c->save->wait_for_service(10s));
  auto& p = *r.probe;

  // WHEN ~/save_map while not teaching THEN refused at once, with the reason.
  auto refused = call_service(*c->save, save_request(""));
  ASSERT_NE(refused, nullptr) << "no answer";
  EXPECT_FALSE(refused->success());
  EXPECT_EQ(refused->path(), "");
  EXPECT_NE(refused->message().find("not teaching"), std::string::npos) << refused->message();

  // A teach with a landmark segment (the real mapper saves it) and a path edge of a given length.
  for (int i = 0; i < 3; ++i) r.odom(0.0, 0.0);
  ASSERT_TRUE(r.status_is([](const auto&) { return true; }));
  r.say("start_teach");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "teaching"; })) << state_of(r);
  const std::size_t before_start = p.mapper_status.size();
  r.say("start_segment");
  ASSERT_TRUE(r.mapper_said("started", before_start));
  for (int i = 0; i < 8; ++i) {
    const cv::Mat frame = exabot::testing::season_frame("season_00", i, 0.5);
    ASSERT_FALSE(frame.empty()) << "season_pair frame " << i;
    const std::size_t seen = p.mapper_status.size();
    r.odom(0.2 * i, 0.0);
    p.image->publish(exabot::testing::image_message(frame, r.stamp_ns));
    ASSERT_TRUE(r.mapper_said("frame", seen)) << "frame " << i;
  }
  const std::size_t before_end = p.mapper_status.size();
  r.say("end_segment");
  ASSERT_TRUE(r.mapper_said("ended", before_end));
  r.command(TC::ADD_PATH_EDGE, "far", 2.5F);
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.from_place() == "far" && s.edge_count() == 2; })) << state_of(r);

  // WHEN ~/save_map with no path THEN answered once the mapper's part and the hybrid map are
  // written (the answer waits for the mapper), with the map's path.
  auto saved = call_service(*c->save, save_request(""), 20s);
  ASSERT_NE(saved, nullptr) << "no answer; " << state_of(r);
  EXPECT_TRUE(saved->success()) << saved->message();
  EXPECT_EQ(saved->path(), dir.string());
  EXPECT_EQ(saved->message(), "map saved to '" + dir.string() + "'");
  ASSERT_TRUE(fs::exists(dir / "map.yaml")) << "answered before the map was written";
  EXPECT_EQ(maps::load_map(dir).edges().size(), 2U);

  // WHEN ~/go_to_place while teaching THEN refused; after STOP, an unknown place is refused and a
  // taught one accepted, as the same name on /mission/goal.
  auto while_teaching = call_service(*c->go, goal_request("far"));
  ASSERT_NE(while_teaching, nullptr);
  EXPECT_FALSE(while_teaching->accepted());
  EXPECT_NE(while_teaching->message().find("teaching"), std::string::npos) << while_teaching->message();
  r.say("stop_all");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "stopped"; })) << state_of(r);
  r.command(TC::NAME_PLACE, "start");
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.message() == "the robot is at 'start'"; })) << state_of(r);
  auto unknown = call_service(*c->go, goal_request("nowhere"));
  ASSERT_NE(unknown, nullptr);
  EXPECT_FALSE(unknown->accepted());
  EXPECT_NE(unknown->message().find("nowhere"), std::string::npos) << unknown->message();
  auto going = call_service(*c->go, goal_request("far"));
  ASSERT_NE(going, nullptr);
  EXPECT_TRUE(going->accepted()) << going->message();
  ASSERT_TRUE(r.status_is([](const auto& s) { return s.state() == "going" && s.goal() == "far"; })) << state_of(r);
  ASSERT_TRUE(eventually([&] { return p.route.last() && p.route.last()->goal() == "far"; }));
  auto again = call_service(*c->go, goal_request("far"));
  ASSERT_NE(again, nullptr);
  EXPECT_FALSE(again->accepted()) << "a second goal while going";
  EXPECT_NE(again->message().find("STOP first"), std::string::npos) << again->message();
  callers.shutdown();
  fs::remove_all(dir);
  fs::remove_all(dir.string() + "_staging");
}
