// The hybrid mission sequencer (thesis Ch. 7) without DDS: every transition of the state machine,
// every bad command, replay sequencing with the azimuth offset, lost handling and replanning.
// Time is the explicit `t` of the rig; nothing here waits on a clock.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "exabot/testkit/param_table_sweep.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/mission/mission.hpp"

using namespace exabot;
using namespace exabot::mission;
using K = CommandKind;

namespace {

constexpr double kPi = std::numbers::pi;

template <class T>
std::vector<T> all_of(const Actions& actions) {
  std::vector<T> out;
  for (const Action& a : actions) {
    if (const T* x = std::get_if<T>(&a)) out.push_back(*x);
  }
  return out;
}

template <class T>
std::optional<T> last_of(const Actions& actions) {
  const auto v = all_of<T>(actions);
  return v.empty() ? std::nullopt : std::optional<T>(v.back());
}

std::size_t count_level(const Actions& actions, LogLevel level) {
  std::size_t n = 0;
  for (const LogLine& l : all_of<LogLine>(actions)) n += l.level == level ? 1 : 0;
  return n;
}

std::string error_text(const Actions& actions) {
  for (const LogLine& l : all_of<LogLine>(actions)) {
    if (l.level == LogLevel::kError) return l.text;
  }
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

MissionConfig base_config() {
  MissionConfig c;
  c.map_path = "/maps/hybrid";
  c.landmark_min_confidence = 0.3;
  c.path_min_confidence = 0.4;
  c.slow_factor = 0.5;
  c.lost_timeout_s = 2.0;
  c.replan_max_progress_m = 0.5;
  c.teach_input_timeout_s = 1.0;
  c.mapper_save_timeout_s = 5.0;
  return c;
}

maps::PathGaussian gaussian(double weight, double hue) {
  maps::PathGaussian g;
  g.weight = weight;
  g.mean_hsv = {hue, 100.0, 120.0};
  g.cov_hsv = {25.0, 0.0, 0.0, 0.0, 16.0, 0.0, 0.0, 0.0, 9.0};
  return g;
}

maps::LandmarkSegment segment(double azimuth_rad, double length_m) {
  maps::LandmarkSegment s;
  s.azimuth_rad = azimuth_rad;
  s.length_m = length_m;
  maps::Landmark l;
  l.count = 2;
  l.first_distance_m = 0.0;
  l.last_distance_m = length_m;
  l.descriptor[0] = static_cast<std::uint8_t>(std::lround(length_m * 10.0));
  s.landmarks.push_back(l);
  return s;
}

maps::PathFollowingEdge path_edge(double length_m, std::optional<double> end_azimuth_rad = std::nullopt,
                                  PathModel appearance = {}) {
  maps::PathFollowingEdge p;
  p.length_m = length_m;
  p.end_azimuth_rad = end_azimuth_rad;
  p.appearance = std::move(appearance);
  return p;
}

// start -L0-> a -L1-> b -P2-> c -L3-> d: two landmark edges, a path edge (end azimuth 0.5 rad,
// one mixture element), a landmark edge.
maps::TopologicalMap hybrid_chain() {
  maps::TopologicalMap m;
  const auto start = m.add_node("start"), a = m.add_node("a"), b = m.add_node("b"), c = m.add_node("c"),
             d = m.add_node("d");
  m.add_edge(start, a, segment(0.0, 2.0));
  m.add_edge(a, b, segment(kPi / 2, 1.5));
  m.add_edge(b, c, path_edge(4.0, 0.5, {gaussian(500.0, 30.0)}));
  m.add_edge(c, d, segment(1.0, 1.0));
  return m;
}

// start -L0-> a -P1-> start: a loop.
maps::TopologicalMap loop_map() {
  maps::TopologicalMap m;
  const auto start = m.add_node("start"), a = m.add_node("a");
  m.add_edge(start, a, segment(0.0, 2.0));
  m.add_edge(a, start, path_edge(3.0, kPi));
  return m;
}

// Two ways from start to goal: start -P0(2 m)-> a -P1(2 m)-> goal (4 m), start -P2(3 m)-> b -P3(3 m)-> goal (6 m).
maps::TopologicalMap two_ways() {
  maps::TopologicalMap m;
  const auto start = m.add_node("start"), a = m.add_node("a"), b = m.add_node("b"), goal = m.add_node("goal");
  m.add_edge(start, a, path_edge(2.0));
  m.add_edge(a, goal, path_edge(2.0));
  m.add_edge(start, b, path_edge(3.0));
  m.add_edge(b, goal, path_edge(3.0));
  return m;
}

// The sequencer with its inputs, at an explicit time `t` (s) that only the test advances.
struct Rig {
  MissionSequencer m;
  double t = 0.0;
  Actions last;
  double odometer_m = 0.0, heading_rad = 0.0;

  explicit Rig(MissionConfig c = base_config()) : m(std::move(c)) { last = m.start(t); }

  Actions& command(K kind, const std::string& argument = "", double length_m = 0.0) {
    return last = m.command(Command{kind, argument, length_m}, t);
  }
  Actions& odom(double odometer, double heading) {
    odometer_m = odometer;
    heading_rad = heading;
    return last = m.odometry(Odometry{odometer, heading, odometer, 0.0}, t);
  }
  Actions& drive_to(double odometer) { return odom(odometer, heading_rad); }
  Actions& nav(const std::string& state, double confidence = 0.9, std::uint32_t segment = 0) {
    return last = m.navigator_status(NavigatorStatus{state, confidence, segment, 0, 0.0}, t);
  }
  Actions& detect(bool found, double confidence) {
    return last = m.path_detection(PathDetection{found, confidence, found ? "ok" : "no_path"}, t);
  }
  Actions& model(PathModel model) { return last = m.path_model(model, t); }
  Actions& mapper(const std::string& event, std::uint32_t segments, std::uint64_t frames,
                  const std::string& saved_path = "", bool learning = false) {
    return last = m.mapper_status(MapperStatus{event, learning, segments, frames, saved_path}, t);
  }
  Actions& tick() { return last = m.tick(t); }
  Actions& goal(const std::string& place) { return last = m.goal(place, t); }
  Actions& loaded(maps::TopologicalMap map, const std::string& dir = "/maps/hybrid") {
    return last = m.map_loaded(dir, std::move(map), t);
  }
  // START_REPLAY of `map` (answering the LoadMap it asks for).
  void replay(maps::TopologicalMap map) {
    command(K::kStartReplay);
    ASSERT_TRUE(last_of<LoadMap>(last)) << "START_REPLAY without a map asks to load map_path";
    loaded(std::move(map));
  }
  State state() const { return m.state(); }
};

}  // namespace

// ================================================================ configuration

TEST(MissionConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(MissionConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(mission_table()), 14U);
  EXPECT_EQ(mission_table().entries().size(), 12U) << "every MissionConfig field has an entry";
}

TEST(MissionConfig, GivenCrossFieldMistakes_ThenConfigErrorNamesTheField) {
  auto field_of = [](const MissionConfig& c) -> std::string {
    try {
      MissionSequencer m(c);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return "accepted";
  };
  MissionConfig c;
  c.start_place = "";
  EXPECT_EQ(field_of(c), "start_place");
  c.start_place = "two\nlines";
  EXPECT_EQ(field_of(c), "start_place");
  c = MissionConfig{};
  c.map_path = "/m";
  c.staging_dir = "/m";
  EXPECT_EQ(field_of(c), "staging_dir");
  c.staging_dir = "/s";
  EXPECT_EQ(field_of(c), "accepted");
  c = MissionConfig{};
  c.autostart = Autostart::kReplay;
  EXPECT_EQ(field_of(c), "map_path") << "autostart replay needs a map";
}

TEST(MissionConfig, GivenNoStagingDir_ThenTheMapDirectoryWithSuffixIsUsed) {
  MissionConfig c;
  EXPECT_EQ(c.staging_for("/maps/park"), "/maps/park_staging");
  EXPECT_EQ(c.staging_for("/maps/park/"), "/maps/park_staging");
  c.staging_dir = "/tmp/lmk";
  EXPECT_EQ(c.staging_for("/maps/park"), "/tmp/lmk");
}

// ================================================================ draft, merge, chain

TEST(HybridMap, WrapAngleIsInMinusPiToPi) {
  for (double a : {-10.0, -kPi, -1.0, 0.0, 1.0, kPi, 3.5, 10.0}) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi - 1e-12) << a;
    EXPECT_LE(w, kPi + 1e-12) << a;
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-9) << a;
  }
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12) << "(-pi, pi]: -pi is pi";
}

TEST(TeachDraft, GivenEdges_ThenNewPlacesAreAutoNamedAndNamesStayUnique) {
  TeachDraft d("home");
  d.add_landmark_edge(2.0);
  EXPECT_EQ(d.node(d.current()).name, "place_1");
  EXPECT_FALSE(d.name_current("place_2"));  // the operator takes the next auto name...
  d.add_path_edge(3.0, {}, 0.2);
  EXPECT_EQ(d.node(d.current()).name, "place_3") << "...so the next auto name skips it";
  EXPECT_EQ(d.landmark_count(), 1U);
  EXPECT_THROW(d.name_current(""), MissionError);
  EXPECT_THROW(d.name_current("a\nb"), MissionError);
  // place_3 is named by the operator: naming it "home" is a duplicate, not a loop closure.
  EXPECT_FALSE(d.name_current("gate"));
  try {
    d.name_current("home");
    FAIL() << "a duplicate name was accepted";
  } catch (const MissionError& e) {
    EXPECT_TRUE(contains(e.what(), "place 'home' exists")) << e.what();
  }
}

TEST(TeachDraft, GivenTheAutoNamedEndOfTheLastEdge_WhenNamedAsAnExistingPlace_ThenTheLoopCloses) {
  TeachDraft d("start");
  d.add_landmark_edge(2.0);
  d.add_path_edge(3.0, {}, kPi);
  ASSERT_EQ(d.nodes().size(), 3U);
  EXPECT_TRUE(d.name_current("start"));
  EXPECT_EQ(d.nodes().size(), 2U);
  EXPECT_EQ(d.current(), 0U);
  EXPECT_EQ(d.edges().back().to, 0U);
  // The loop's first place cannot be merged into the place the last edge came from (a self loop).
  d.add_landmark_edge(1.0);
  EXPECT_THROW(d.name_current("start"), MissionError);
}

TEST(TeachDraft, GivenBadPathEdges_ThenMissionErrorAndNothingAdded) {
  TeachDraft d("start");
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(d.add_path_edge(bad, {}, std::nullopt), MissionError) << bad;
  }
  EXPECT_THROW(d.add_path_edge(1.0, {}, std::nullopt, d.current()), MissionError) << "to itself";
  EXPECT_THROW(d.add_path_edge(1.0, {}, std::nullopt, 99U), MissionError) << "unknown place";
  EXPECT_TRUE(d.edges().empty());
  EXPECT_EQ(d.nodes().size(), 1U);
  EXPECT_THROW(TeachDraft(""), MissionError);
}

TEST(HybridMap, GivenADraftAndTheMappersSegments_ThenTheMapHasBothKindsInTheMapFrameAndRoundTrips) {
  TeachDraft d("start");
  d.add_landmark_edge(1.9);
  d.add_path_edge(4.0, {gaussian(300.0, 40.0)}, 0.7);
  d.add_landmark_edge(1.0);
  // The mapper's map: one segment taught before this teach, then the two of it (raw odometry
  // headings 0.3 and 0.3 + pi/2; the teach started at heading 0.3).
  maps::TopologicalMap staging;
  staging.append_edge(segment(2.0, 5.0));
  staging.append_edge(segment(0.3, 2.0));
  staging.append_edge(segment(0.3 + kPi / 2, 1.0));
  const maps::TopologicalMap m = build_hybrid_map(d, &staging, 1, 0.3);
  ASSERT_EQ(m.edges().size(), 3U);
  const auto& l0 = std::get<maps::LandmarkSegment>(m.edge(0).kind);
  EXPECT_NEAR(l0.azimuth_rad, 0.0, 1e-12) << "azimuths relative to the heading at START_TEACH";
  EXPECT_EQ(l0.length_m, 2.0) << "the mapper's s, not the mission's odometry";
  EXPECT_EQ(l0.landmarks, std::get<maps::LandmarkSegment>(staging.edge(1).kind).landmarks);
  const auto& p1 = std::get<maps::PathFollowingEdge>(m.edge(1).kind);
  EXPECT_EQ(p1.length_m, 4.0);
  EXPECT_EQ(p1.end_azimuth_rad, std::optional<double>(0.7));
  ASSERT_EQ(p1.appearance.size(), 1U);
  EXPECT_EQ(p1.appearance[0], gaussian(300.0, 40.0));
  EXPECT_NEAR(std::get<maps::LandmarkSegment>(m.edge(2).kind).azimuth_rad, kPi / 2, 1e-12);
  EXPECT_EQ(m.node(0).name, "start");
  // Through the storage (format version 3 for appearance and end azimuth).
  const auto dir = std::filesystem::temp_directory_path() / ("mission_core_map_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  maps::save_map(m, dir);
  EXPECT_EQ(maps::load_map(dir), m);
  std::filesystem::remove_all(dir);
}

TEST(HybridMap, GivenTheWrongNumberOfMapperSegments_ThenMissionErrorNamesTheCounts) {
  TeachDraft d("start");
  d.add_landmark_edge(1.0);
  d.add_landmark_edge(1.0);
  maps::TopologicalMap staging;
  staging.append_edge(segment(0.0, 1.0));
  try {
    build_hybrid_map(d, &staging, 0, 0.0);
    FAIL();
  } catch (const MissionError& e) {
    EXPECT_TRUE(contains(e.what(), "saved 1 segments, the mission expected 2")) << e.what();
  }
  EXPECT_THROW(build_hybrid_map(d, nullptr, 0, 0.0), MissionError) << "landmark edges without a mapper map";
  TeachDraft paths("start");
  paths.add_path_edge(2.0, {}, std::nullopt);
  EXPECT_EQ(build_hybrid_map(paths, nullptr, 0, 0.0).edges().size(), 1U) << "a path-only map needs no mapper";
}

TEST(HybridMap, ReplayChainFollowsTheOnlyEdgeAndRecognisesLoopsAndBranches) {
  const Chain open = replay_chain(hybrid_chain(), 0);
  EXPECT_EQ(open.edges, (std::vector<maps::EdgeId>{0, 1, 2, 3}));
  EXPECT_EQ(open.nodes, (std::vector<maps::NodeId>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(open.loop);
  const Chain loop = replay_chain(loop_map(), 0);
  EXPECT_EQ(loop.edges, (std::vector<maps::EdgeId>{0, 1}));
  EXPECT_TRUE(loop.loop);
  try {
    replay_chain(two_ways(), 0);
    FAIL();
  } catch (const MissionError& e) {
    EXPECT_TRUE(contains(e.what(), "branches at 'start' (edges 0, 2)")) << e.what();
  }
  EXPECT_THROW(replay_chain(hybrid_chain(), 4), MissionError) << "no edge leaves d";
  maps::TopologicalMap lasso;  // start -> a -> b -> a
  const auto s = lasso.add_node("start"), a = lasso.add_node("a"), b = lasso.add_node("b");
  lasso.add_edge(s, a, path_edge(1.0));
  lasso.add_edge(a, b, path_edge(1.0));
  lasso.add_edge(b, a, path_edge(1.0));
  EXPECT_THROW(replay_chain(lasso, s), MissionError);
}

TEST(MissionStatus, ChangeIgnoresOnlyTheContinuousFields) {
  Status a;
  Status b = a;
  b.edge_distance_m = 3.0;
  b.distance_left_m = 1.0;
  b.confidence = 0.5;
  EXPECT_FALSE(status_changed(a, b));
  b.state = State::kSlowed;
  EXPECT_TRUE(status_changed(a, b));
  b = a;
  b.message = "x";
  EXPECT_TRUE(status_changed(a, b));
}

// ================================================================ start

TEST(Mission, GivenStart_ThenNothingIsActiveAtFullScaleAndTheStateIsIdle) {
  Rig r;
  EXPECT_EQ(r.state(), State::kIdle);
  ASSERT_EQ(all_of<SetPrimitive>(r.last).size(), 1U);
  EXPECT_EQ(all_of<SetPrimitive>(r.last)[0].primitive, Primitive::kNone);
  ASSERT_EQ(all_of<SetSpeedScale>(r.last).size(), 1U);
  EXPECT_EQ(all_of<SetSpeedScale>(r.last)[0].scale, 1.0);
  EXPECT_TRUE(r.m.start(1.0).empty()) << "start once";
}

TEST(Mission, GivenAutostartTeach_ThenTeachingAtTheStartPlace) {
  MissionConfig c = base_config();
  c.autostart = Autostart::kTeach;
  c.start_place = "dock";
  Rig r(c);
  EXPECT_EQ(r.state(), State::kTeaching);
  EXPECT_EQ(r.m.status().from_place, "dock");
}

TEST(Mission, GivenAutostartReplay_ThenMapPathIsLoadedAndAFailedLoadFails) {
  MissionConfig c = base_config();
  c.autostart = Autostart::kReplay;
  Rig r(c);
  const auto load = last_of<LoadMap>(r.last);
  ASSERT_TRUE(load);
  EXPECT_EQ(load->dir, "/maps/hybrid");
  r.last = r.m.map_load_failed("/maps/hybrid", "map.yaml: no such file", r.t);
  EXPECT_EQ(r.state(), State::kFailed);
  EXPECT_TRUE(contains(r.m.status().message, "cannot load the map '/maps/hybrid': map.yaml: no such file"))
      << r.m.status().message;
}

// ================================================================ teaching

TEST(Mission, GivenACommandSequence_WhenTeaching_ThenTheMapHasLandmarkAndPathEdgesAndIsSaved) {
  Rig r;
  r.odom(0.0, 0.3);
  r.mapper("idle", 0, 10);
  // START_TEACH: teaching at "home"; the map frame is heading 0.3.
  r.command(K::kStartTeach, "home");
  EXPECT_EQ(r.state(), State::kTeaching);
  EXPECT_EQ(r.m.status().from_place, "home");
  // A landmark stretch is forwarded to the mapper.
  r.command(K::kStartSegment);
  ASSERT_TRUE(last_of<MapperCommand>(r.last));
  EXPECT_EQ(last_of<MapperCommand>(r.last)->kind, K::kStartSegment);
  r.odom(2.0, 0.3);
  r.command(K::kEndSegment);
  EXPECT_EQ(last_of<MapperCommand>(r.last)->kind, K::kEndSegment);
  EXPECT_EQ(r.m.status().from_place, "place_1");
  // A path edge: the path follower drives, the first model after the start is its appearance.
  r.model({gaussian(100.0, 10.0)});  // before the edge: not taken
  r.command(K::kStartPathEdge);
  ASSERT_TRUE(last_of<SetPrimitive>(r.last));
  EXPECT_EQ(last_of<SetPrimitive>(r.last)->primitive, Primitive::kPathFollower);
  EXPECT_EQ(r.m.status().primitive, Primitive::kPathFollower);
  r.model({gaussian(400.0, 30.0), gaussian(600.0, 35.0)});
  r.model({gaussian(900.0, 90.0)});  // later models: not taken
  r.odom(5.5, 0.3 + 1.0);
  EXPECT_NEAR(r.m.status().edge_distance_m, 3.5, 1e-9);
  r.command(K::kEndPathEdge);
  EXPECT_EQ(last_of<SetPrimitive>(r.last)->primitive, Primitive::kNone);
  r.command(K::kNamePlace, "gate");
  EXPECT_EQ(r.m.status().from_place, "gate");
  // A known path back home without driving: the map is a loop.
  r.command(K::kAddPathEdge, "home", 6.0);
  EXPECT_EQ(r.m.status().from_place, "home");
  EXPECT_EQ(count_level(r.last, LogLevel::kError), 0U);
  // SAVE_MAP: the mapper saves to the staging directory first.
  r.command(K::kSaveMap, "/maps/out");
  const auto save = last_of<MapperCommand>(r.last);
  ASSERT_TRUE(save);
  EXPECT_EQ(save->kind, K::kSaveMap);
  EXPECT_EQ(save->argument, "/maps/out_staging");
  EXPECT_FALSE(last_of<SaveHybridMap>(r.last));
  r.mapper("saved", 0, 12, "/maps/other");  // another directory: not ours
  EXPECT_FALSE(last_of<SaveHybridMap>(r.last));
  r.mapper("saved", 1, 12, "/maps/out_staging");
  const auto hybrid = last_of<SaveHybridMap>(r.last);
  ASSERT_TRUE(hybrid);
  EXPECT_EQ(hybrid->dir, "/maps/out");
  EXPECT_EQ(hybrid->staging_dir, "/maps/out_staging");
  // The shell loads the staging map and asks the core to merge it.
  maps::TopologicalMap staging;
  staging.append_edge(segment(0.3, 1.95));
  const maps::TopologicalMap map = r.m.build_hybrid_map(&staging);
  ASSERT_EQ(map.edges().size(), 3U);
  EXPECT_EQ(map.nodes().size(), 3U) << "home, place_1, gate";
  EXPECT_EQ(map.edge(0).from, 0U);
  EXPECT_NEAR(std::get<maps::LandmarkSegment>(map.edge(0).kind).azimuth_rad, 0.0, 1e-12);
  const auto& p = std::get<maps::PathFollowingEdge>(map.edge(1).kind);
  EXPECT_NEAR(p.length_m, 3.5, 1e-12);
  ASSERT_TRUE(p.end_azimuth_rad);
  EXPECT_NEAR(*p.end_azimuth_rad, 1.0, 1e-12) << "heading at the end minus heading at START_TEACH";
  ASSERT_EQ(p.appearance.size(), 2U);
  EXPECT_EQ(p.appearance[0].weight, 600.0) << "heaviest element first";
  const auto& back = std::get<maps::PathFollowingEdge>(map.edge(2).kind);
  EXPECT_EQ(back.length_m, 6.0);
  EXPECT_FALSE(back.end_azimuth_rad) << "not driven: no end azimuth";
  EXPECT_EQ(map.edge(2).to, 0U);
  EXPECT_EQ(map.node(map.edge(2).from).name, "gate");
  r.last = r.m.map_saved("/maps/out", map, r.t);
  EXPECT_EQ(r.state(), State::kTeaching) << "teaching goes on after a save";
  EXPECT_EQ(r.m.map_dir(), "/maps/out");
  ASSERT_TRUE(r.m.map());
  EXPECT_TRUE(contains(r.m.status().message, "map saved to '/maps/out'"));
  // STOP ends teaching; nothing unsaved.
  r.command(K::kStop);
  EXPECT_EQ(r.state(), State::kStopped);
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 0U);
}

TEST(Mission, GivenAnyTeachCommandWhileNotTeaching_ThenErrorAndNothingHappens) {
  for (K kind : {K::kStartSegment, K::kEndSegment, K::kStartPathEdge, K::kEndPathEdge, K::kAddPathEdge, K::kSaveMap,
                 K::kNamePlace}) {
    Rig r;
    r.odom(0.0, 0.0);
    r.command(kind, "x", 1.0);
    EXPECT_EQ(r.state(), State::kIdle) << to_string(kind);
    EXPECT_EQ(count_level(r.last, LogLevel::kError), 1U) << to_string(kind);
    EXPECT_FALSE(last_of<MapperCommand>(r.last)) << to_string(kind);
    EXPECT_FALSE(last_of<SetPrimitive>(r.last)) << to_string(kind);
    EXPECT_FALSE(last_of<SaveHybridMap>(r.last)) << to_string(kind);
    EXPECT_TRUE(contains(r.m.status().message, to_string(kind))) << r.m.status().message;
    EXPECT_FALSE(r.m.draft());
  }
}

// A bad command while teaching: an error naming the command and the reason, the draft unchanged.
Command cmd(K kind, const std::string& argument = "", double length_m = 0.0) { return Command{kind, argument, length_m}; }

struct BadTeachCase {
  const char* name;
  std::vector<Command> before;  // from START_TEACH at "start" with odometry at 0
  Command bad;
  const char* reason;
};

TEST(Mission, GivenBadCommandsWhileTeaching_ThenEachIsRefusedNamingTheReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadTeachCase> cases = {
      {"END_SEGMENT without START_SEGMENT", {}, cmd(K::kEndSegment), "no landmark segment is open"},
      {"START_SEGMENT twice", {cmd(K::kStartSegment)}, cmd(K::kStartSegment), "a landmark segment is open"},
      {"START_PATH_EDGE in a segment", {cmd(K::kStartSegment)}, cmd(K::kStartPathEdge), "a landmark segment is open"},
      {"START_SEGMENT on a path", {cmd(K::kStartPathEdge)}, cmd(K::kStartSegment), "a path edge is open"},
      {"START_PATH_EDGE twice", {cmd(K::kStartPathEdge)}, cmd(K::kStartPathEdge), "a path edge is open"},
      {"END_PATH_EDGE without START_PATH_EDGE", {}, cmd(K::kEndPathEdge), "no path edge is open"},
      {"END_PATH_EDGE in a segment", {cmd(K::kStartSegment)}, cmd(K::kEndPathEdge), "no path edge is open"},
      {"END_SEGMENT on a path", {cmd(K::kStartPathEdge)}, cmd(K::kEndSegment), "no landmark segment is open"},
      {"ADD_PATH_EDGE in a segment", {cmd(K::kStartSegment)}, cmd(K::kAddPathEdge, "b", 2.0), "a landmark segment is open"},
      {"ADD_PATH_EDGE of 0 m", {}, cmd(K::kAddPathEdge, "b", 0.0), "length_m must be finite and > 0"},
      {"ADD_PATH_EDGE of -1 m", {}, cmd(K::kAddPathEdge, "b", -1.0), "length_m must be finite and > 0"},
      {"ADD_PATH_EDGE of NaN m", {}, cmd(K::kAddPathEdge, "b", nan), "length_m must be finite and > 0"},
      {"ADD_PATH_EDGE of inf m", {}, cmd(K::kAddPathEdge, "b", std::numeric_limits<double>::infinity()),
       "length_m must be finite and > 0"},
      {"ADD_PATH_EDGE to itself", {}, cmd(K::kAddPathEdge, "start", 2.0), "to itself"},
      {"NAME_PLACE duplicate", {cmd(K::kAddPathEdge, "b", 2.0)}, cmd(K::kNamePlace, "start"), "place 'start' exists"},
      {"NAME_PLACE empty", {}, cmd(K::kNamePlace, ""), "must not be empty"},
      {"NAME_PLACE on a path", {cmd(K::kStartPathEdge)}, cmd(K::kNamePlace, "x"), "name the place at its end"},
      {"START_TEACH while teaching", {}, cmd(K::kStartTeach, "again"), "already teaching"},
      {"START_REPLAY while teaching", {}, cmd(K::kStartReplay), "teaching: SAVE_MAP and STOP first"},
      {"SAVE_MAP with nothing taught", {}, cmd(K::kSaveMap, "/maps/x"), "nothing taught yet"},
  };
  for (const auto& tc : cases) {
    Rig r;
    r.odom(0.0, 0.0);
    r.command(K::kStartTeach);
    for (const Command& c : tc.before) r.command(c.kind, c.argument, c.length_m);
    ASSERT_EQ(count_level(r.last, LogLevel::kError), 0U) << tc.name;
    const std::size_t edges = r.m.draft()->edges().size();
    const std::size_t nodes = r.m.draft()->nodes().size();
    const Primitive primitive = r.m.active_primitive();
    r.command(tc.bad.kind, tc.bad.argument, tc.bad.length_m);
    EXPECT_EQ(count_level(r.last, LogLevel::kError), 1U) << tc.name;
    EXPECT_TRUE(contains(error_text(r.last), to_string(tc.bad.kind))) << tc.name << ": " << error_text(r.last);
    EXPECT_TRUE(contains(error_text(r.last), tc.reason)) << tc.name << ": " << error_text(r.last);
    EXPECT_EQ(r.m.status().message, error_text(r.last)) << tc.name;
    EXPECT_EQ(r.state(), State::kTeaching) << tc.name;
    EXPECT_EQ(r.m.draft()->edges().size(), edges) << tc.name;
    EXPECT_EQ(r.m.draft()->nodes().size(), nodes) << tc.name;
    EXPECT_EQ(r.m.active_primitive(), primitive) << tc.name;
    EXPECT_FALSE(last_of<MapperCommand>(r.last)) << tc.name;
  }
}

TEST(Mission, GivenNoOdometry_ThenAPathEdgeCannotStartAndOneThatDidNotMoveIsNotRecorded) {
  Rig r;
  r.command(K::kStartTeach);
  r.command(K::kStartPathEdge);
  EXPECT_TRUE(contains(error_text(r.last), "no /odom received yet")) << error_text(r.last);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  r.odom(1.0, 0.0);
  r.command(K::kStartPathEdge);
  r.command(K::kEndPathEdge);  // not moved
  EXPECT_TRUE(contains(error_text(r.last), "did not move since START_PATH_EDGE")) << error_text(r.last);
  EXPECT_TRUE(r.m.draft()->edges().empty());
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone) << "the path follower no longer drives";
}

TEST(Mission, GivenSaveMapWithoutArgumentAndNoMapPath_ThenError) {
  MissionConfig c = base_config();
  c.map_path = "";
  Rig r(c);
  r.odom(0.0, 0.0);
  r.command(K::kStartTeach);
  r.command(K::kAddPathEdge, "", 2.0);
  r.command(K::kSaveMap);
  EXPECT_TRUE(contains(error_text(r.last), "parameter map_path is empty")) << error_text(r.last);
  EXPECT_FALSE(last_of<SaveHybridMap>(r.last));
}

TEST(Mission, GivenAPathOnlyTeach_WhenSaved_ThenTheMapIsWrittenWithoutTheMapper) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartTeach);
  r.command(K::kAddPathEdge, "far", 10.0);
  r.command(K::kSaveMap);
  EXPECT_FALSE(last_of<MapperCommand>(r.last));
  const auto s = last_of<SaveHybridMap>(r.last);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->dir, "/maps/hybrid") << "no argument: map_path";
  EXPECT_EQ(s->staging_dir, "");
  const maps::TopologicalMap map = r.m.build_hybrid_map(nullptr);
  EXPECT_EQ(map.node(map.edge(0).to).name, "far");
  r.last = r.m.map_save_failed("/maps/hybrid", "map.yaml.tmp: permission denied", r.t);
  EXPECT_TRUE(contains(error_text(r.last), "cannot save the hybrid map to '/maps/hybrid': map.yaml.tmp: permission"))
      << error_text(r.last);
  EXPECT_EQ(r.state(), State::kTeaching) << "the operator can save again";
  EXPECT_TRUE(contains(r.m.save_failure(), "permission denied")) << "the shell fails the run with it at stop";
  r.command(K::kSaveMap, "/maps/second");
  EXPECT_TRUE(last_of<SaveHybridMap>(r.last));
  r.last = r.m.map_saved("/maps/second", r.m.build_hybrid_map(nullptr), r.t);
  EXPECT_EQ(r.m.save_failure(), "") << "the last save succeeded";
}

TEST(Mission, GivenAnOpenStretch_WhenSaveMap_ThenItEndsFirst) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartTeach);
  r.command(K::kStartSegment);
  r.odom(1.0, 0.0);
  r.command(K::kSaveMap);
  const auto mapper = all_of<MapperCommand>(r.last);
  ASSERT_EQ(mapper.size(), 2U);
  EXPECT_EQ(mapper[0].kind, K::kEndSegment);
  EXPECT_EQ(mapper[1].kind, K::kSaveMap);
  EXPECT_EQ(r.m.draft()->edges().size(), 1U);
  r.command(K::kSaveMap);
  EXPECT_TRUE(contains(error_text(r.last), "is in progress")) << error_text(r.last);
}

TEST(Mission, GivenTheMapperFailsOrIsSilent_WhenSaving_ThenErrorAndNoMap) {
  {
    Rig r;
    r.odom(0.0, 0.0);
    r.command(K::kStartTeach);
    r.command(K::kStartSegment);
    r.command(K::kEndSegment);
    r.command(K::kSaveMap);
    r.mapper("save_failed", 1, 0);
    EXPECT_TRUE(contains(error_text(r.last), "could not save its segments to '/maps/hybrid_staging'"))
        << error_text(r.last);
    EXPECT_FALSE(last_of<SaveHybridMap>(r.last));
    EXPECT_FALSE(r.m.map());
    EXPECT_TRUE(contains(r.m.save_failure(), "could not save its segments"));
  }
  {
    Rig r;
    r.odom(0.0, 0.0);
    r.command(K::kStartTeach);
    r.command(K::kStartSegment);
    r.command(K::kEndSegment);
    r.command(K::kSaveMap);
    r.t = 4.9;
    r.tick();
    EXPECT_FALSE(contains(error_text(r.last), "did not report")) << "within mapper_save_timeout_s";
    r.t = 5.0;
    r.tick();
    EXPECT_TRUE(contains(error_text(r.last), "did not report saving to '/maps/hybrid_staging' within 5.0 s"))
        << error_text(r.last);
    r.mapper("saved", 1, 0, "/maps/hybrid_staging");  // too late: not merged
    EXPECT_FALSE(last_of<SaveHybridMap>(r.last));
  }
}

TEST(Mission, GivenTheMapperHadSegmentsBeforeStartTeach_ThenOnlyTheNewOnesAreMerged) {
  Rig r;
  r.odom(0.0, 0.0);
  r.mapper("idle", 2, 5);  // two segments from an earlier teach in this run
  r.command(K::kStartTeach);
  r.command(K::kStartSegment);
  r.command(K::kEndSegment);
  maps::TopologicalMap staging;
  staging.append_edge(segment(0.0, 9.0));
  staging.append_edge(segment(0.0, 8.0));
  staging.append_edge(segment(0.0, 1.0));
  EXPECT_EQ(std::get<maps::LandmarkSegment>(r.m.build_hybrid_map(&staging).edge(0).kind).length_m, 1.0);
  // The mapper was learning at START_TEACH: its open segment is ended and skipped too.
  Rig q;
  q.odom(0.0, 0.0);
  q.mapper("frame", 2, 5, "", true);
  q.command(K::kStartTeach);
  ASSERT_TRUE(last_of<MapperCommand>(q.last));
  EXPECT_EQ(last_of<MapperCommand>(q.last)->kind, K::kStop);
  q.command(K::kStartSegment);
  q.command(K::kEndSegment);
  staging.append_edge(segment(0.0, 0.5));
  EXPECT_EQ(std::get<maps::LandmarkSegment>(q.m.build_hybrid_map(&staging).edge(0).kind).length_m, 0.5);
}

TEST(Mission, GivenNoOdometryAtStartTeach_ThenTheFirstOdometryIsTheMapFrame) {
  Rig r;
  r.command(K::kStartTeach);
  r.odom(0.0, 1.2);
  r.command(K::kStartPathEdge);
  r.odom(2.0, 1.5);
  r.command(K::kEndPathEdge);
  EXPECT_NEAR(*std::get<maps::PathFollowingEdge>(r.m.build_hybrid_map(nullptr).edge(0).kind).end_azimuth_rad, 0.3, 1e-12);
}

TEST(Mission, GivenTeaching_WhenStop_ThenTheOpenSegmentEndsInTheMapperAndTheDraftIsDropped) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartTeach);
  r.command(K::kAddPathEdge, "", 2.0);
  r.command(K::kStartSegment);
  r.command(K::kStop);
  EXPECT_EQ(r.state(), State::kStopped);
  ASSERT_TRUE(last_of<MapperCommand>(r.last));
  EXPECT_EQ(last_of<MapperCommand>(r.last)->kind, K::kStop);
  EXPECT_FALSE(r.m.draft());
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 1U) << "unsaved stretches are dropped: warned";
  r.command(K::kSaveMap);
  EXPECT_TRUE(contains(error_text(r.last), "not teaching")) << error_text(r.last);
  // A path edge open at STOP: the path follower stops driving.
  Rig q;
  q.odom(0.0, 0.0);
  q.command(K::kStartTeach);
  q.command(K::kStartPathEdge);
  q.command(K::kStop);
  EXPECT_EQ(q.m.active_primitive(), Primitive::kNone);
  // START_TEACH again after the stop.
  q.command(K::kStartTeach, "again");
  EXPECT_EQ(q.state(), State::kTeaching);
}

TEST(Mission, GivenTeachingWithoutInputs_ThenRateLimitedWarningsThatClearOnRecovery) {
  Rig r;
  r.command(K::kStartTeach);  // t = 0, no odometry, no mapper status
  r.t = 0.9;
  r.tick();
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 0U) << "within teach_input_timeout_s";
  r.t = 1.1;
  r.tick();
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 2U) << "no /odom and no mapper status";
  EXPECT_FALSE(r.m.status().message.empty());
  r.t = 1.5;
  r.tick();
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 0U) << "rate-limited to one per timeout";
  r.t = 2.2;
  r.tick();
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 2U);
  // Odometry and frames come back: no warning, the message clears.
  r.odom(0.0, 0.0);
  r.mapper("idle", 0, 1);
  r.t = 2.3;
  r.mapper("idle", 0, 2);
  r.tick();
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 0U);
  EXPECT_EQ(r.m.status().message, "");
  // Frames stop growing (the camera died) while odometry continues.
  r.t = 3.4;
  r.odom(0.0, 0.0);
  r.mapper("idle", 0, 2);
  r.tick();
  ASSERT_EQ(count_level(r.last, LogLevel::kWarn), 1U);
  EXPECT_TRUE(contains(r.m.status().message, "no camera frame processed by the landmark_mapper"))
      << r.m.status().message;
  EXPECT_TRUE(contains(r.m.status().message, "frames_processed stays 2")) << r.m.status().message;
}

// ================================================================ replay

TEST(Mission, GivenNoMap_ThenStartReplayIsRefusedOrLoadsMapPath) {
  MissionConfig c = base_config();
  c.map_path = "";
  Rig r(c);
  r.command(K::kStartReplay);
  EXPECT_TRUE(contains(error_text(r.last), "START_REPLAY: no map")) << error_text(r.last);
  EXPECT_EQ(r.state(), State::kIdle);
  r.command(K::kStartReplay, "/maps/given");
  ASSERT_TRUE(last_of<LoadMap>(r.last));
  EXPECT_EQ(last_of<LoadMap>(r.last)->dir, "/maps/given");
  r.command(K::kStartReplay, "/maps/given");
  EXPECT_TRUE(contains(error_text(r.last), "a map is being loaded")) << error_text(r.last);
}

TEST(Mission, GivenAHybridChain_WhenReplayed_ThenLandmarkRunPathEdgeLandmarkRunWithTheOffsetFromTheEndAzimuth) {
  Rig r;
  r.odom(10.0, 0.1);  // replay starts facing 0.1 rad in this odometry frame
  r.replay(hybrid_chain());
  EXPECT_EQ(r.state(), State::kReplaying);
  // The route: the whole chain.
  const auto route = last_of<PlannedRoute>(r.last);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->edge_ids, (std::vector<maps::EdgeId>{0, 1, 2, 3}));
  EXPECT_EQ(route->places, (std::vector<std::string>{"start", "a", "b", "c", "d"}));
  EXPECT_EQ(route->primitives, (std::vector<Primitive>{Primitive::kLandmarkNavigator, Primitive::kLandmarkNavigator,
                                                       Primitive::kPathFollower, Primitive::kLandmarkNavigator}));
  EXPECT_DOUBLE_EQ(route->length_m, 8.5);
  EXPECT_EQ(route->goal, "");
  // The two landmark edges are one START_REPLAY with the start heading as offset.
  auto nav = last_of<NavigatorCommand>(r.last);
  ASSERT_TRUE(nav);
  EXPECT_EQ(nav->kind, NavigatorCommand::Kind::kStartReplay);
  EXPECT_EQ(nav->map_dir, "/maps/hybrid");
  EXPECT_EQ(nav->edge_ids, (std::vector<maps::EdgeId>{0, 1}));
  EXPECT_NEAR(nav->azimuth_offset_rad, 0.1, 1e-12);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kLandmarkNavigator);
  // The navigator turns, follows the first segment, turns to the second.
  r.nav("turning", 0.0, 0);
  r.nav("following", 0.8, 0);
  r.drive_to(12.0);
  EXPECT_EQ(r.m.status().edge_index, 0U);
  EXPECT_NEAR(r.m.status().edge_distance_m, 2.0, 1e-9);
  EXPECT_NEAR(r.m.status().distance_left_m, 6.5, 1e-9);
  r.nav("turning", 0.0, 1);
  EXPECT_EQ(r.m.status().edge_index, 1U);
  EXPECT_EQ(r.m.status().from_place, "a");
  EXPECT_EQ(*r.m.current_place(), 1U);
  r.nav("following", 0.8, 1);
  r.drive_to(13.5);
  r.odom(13.5, 0.9);  // odometry drifted: the heading at the path entrance
  // Done: the path edge, seeded with its appearance.
  r.nav("done", 0.0, 1);
  const auto seed = last_of<SeedModel>(r.last);
  ASSERT_TRUE(seed);
  ASSERT_EQ(seed->model.size(), 1U);
  EXPECT_EQ(seed->model[0], gaussian(500.0, 30.0));
  EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower);
  EXPECT_EQ(r.m.status().edge_index, 2U);
  r.detect(true, 0.9);
  // The path edge ends by odometry: not at 3.9 m, at 4.0 m.
  r.drive_to(13.5 + 3.9);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower);
  r.heading_rad = 0.8;  // at the end of the path the odometry says 0.8; teaching said 0.5
  r.drive_to(13.5 + 4.0);
  const auto clear = all_of<SeedModel>(r.last);
  ASSERT_EQ(clear.size(), 1U);
  EXPECT_TRUE(clear[0].model.empty()) << "the seed is cleared after the path edge";
  nav = last_of<NavigatorCommand>(r.last);
  ASSERT_TRUE(nav);
  EXPECT_EQ(nav->edge_ids, (std::vector<maps::EdgeId>{3}));
  EXPECT_NEAR(nav->azimuth_offset_rad, 0.3, 1e-12) << "wrap(heading now - end_azimuth_rad of the path edge)";
  EXPECT_EQ(r.m.active_primitive(), Primitive::kLandmarkNavigator);
  // A "done" still on its way from the previous run would not end this one: the navigator has
  // not acknowledged it yet.
  r.nav("done", 0.0, 0);
  EXPECT_EQ(r.state(), State::kReplaying);
  r.nav("turning", 0.0, 0);
  r.nav("following", 0.7, 0);
  r.nav("done", 0.0, 0);
  EXPECT_EQ(r.state(), State::kDone);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  EXPECT_EQ(*r.m.current_place(), 4U);
  EXPECT_EQ(r.m.status().message, "replay done");
}

TEST(Mission, GivenNoOdometry_WhenReplayStarts_ThenItWaitsForTheFirstOdometry) {
  Rig r;
  r.replay(hybrid_chain());
  EXPECT_FALSE(last_of<NavigatorCommand>(r.last));
  EXPECT_EQ(r.m.status().message, "waiting for /odom");
  r.odom(0.0, -0.4);
  const auto nav = last_of<NavigatorCommand>(r.last);
  ASSERT_TRUE(nav);
  EXPECT_NEAR(nav->azimuth_offset_rad, -0.4, 1e-12);
  EXPECT_EQ(r.m.status().message, "");
}

TEST(Mission, GivenALoopMap_ThenItIsReplayedLoopsTimesEachLoopItsOwnNavigatorRun) {
  MissionConfig c = base_config();
  c.loops = 3;
  Rig r(c);
  r.odom(0.0, 0.0);
  r.replay(loop_map());
  ASSERT_TRUE(last_of<PlannedRoute>(r.last));
  EXPECT_EQ(last_of<PlannedRoute>(r.last)->edge_ids, (std::vector<maps::EdgeId>{0, 1, 0, 1, 0, 1}));
  double odo = 0.0;
  for (std::uint32_t loop = 0; loop < 3; ++loop) {
    EXPECT_EQ(r.m.status().loop, loop);
    const auto nav = last_of<NavigatorCommand>(r.last);
    ASSERT_TRUE(nav) << loop;
    EXPECT_EQ(nav->edge_ids, (std::vector<maps::EdgeId>{0})) << loop;
    r.nav("turning", 0.0);
    r.nav("following", 0.9);
    odo += 2.0;
    r.drive_to(odo);
    r.nav("done");
    EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower) << loop;
    odo += 3.0;
    r.drive_to(odo);
  }
  EXPECT_EQ(r.state(), State::kDone);
  EXPECT_EQ(r.m.status().loop, 3U);
  EXPECT_EQ(r.m.status().message, "replay done after 3 loops");
  EXPECT_EQ(*r.m.current_place(), 0U);
}

TEST(Mission, GivenAnOpenChainAndLoops_ThenItIsDrivenOnce) {
  MissionConfig c = base_config();
  c.loops = 2;
  Rig r(c);
  r.odom(0.0, 0.0);
  r.replay(hybrid_chain());
  EXPECT_EQ(last_of<PlannedRoute>(r.last)->edge_ids.size(), 4U);
}

TEST(Mission, GivenABranchingMap_ThenStartReplayIsRefusedNamingThePlace) {
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(two_ways());
  EXPECT_TRUE(contains(error_text(r.last), "branches at 'start'")) << error_text(r.last);
  EXPECT_EQ(r.state(), State::kIdle);
  EXPECT_FALSE(last_of<NavigatorCommand>(r.last));
}

TEST(Mission, GivenReplaying_ThenStartReplayStartTeachAndGoalAreRefused) {
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(hybrid_chain());
  for (K kind : {K::kStartReplay, K::kStartTeach}) {
    r.command(kind);
    EXPECT_TRUE(contains(error_text(r.last), "STOP first")) << to_string(kind) << ": " << error_text(r.last);
  }
  r.goal("d");
  EXPECT_TRUE(contains(error_text(r.last), "goal 'd': the robot is replaying: STOP first")) << error_text(r.last);
  EXPECT_EQ(r.state(), State::kReplaying);
}

TEST(Mission, GivenTheNavigatorFailsOrGoesIdle_WhenReplaying_ThenFailed) {
  for (const char* state : {"failed", "idle"}) {
    Rig r;
    r.odom(0.0, 0.0);
    r.replay(hybrid_chain());
    r.nav("idle");  // before it acknowledged: stale, ignored
    EXPECT_EQ(r.state(), State::kReplaying);
    r.nav("turning", 0.0);
    r.nav(state);
    EXPECT_EQ(r.state(), State::kFailed) << state;
    EXPECT_TRUE(contains(r.m.status().message, "landmark_navigator")) << r.m.status().message;
    EXPECT_TRUE(contains(r.m.status().message, "edge 0 ('start' -> 'a')")) << r.m.status().message;
    EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
    ASSERT_TRUE(last_of<NavigatorCommand>(r.last));
    EXPECT_EQ(last_of<NavigatorCommand>(r.last)->kind, NavigatorCommand::Kind::kStop);
  }
}

TEST(Mission, GivenReplaying_WhenStop_ThenStoppedAndThePrimitivesStop) {
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(hybrid_chain());
  r.nav("turning", 0.0);
  r.nav("following", 0.9);
  r.drive_to(1.0);
  r.command(K::kStop);
  EXPECT_EQ(r.state(), State::kStopped);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  ASSERT_TRUE(last_of<NavigatorCommand>(r.last));
  EXPECT_EQ(last_of<NavigatorCommand>(r.last)->kind, NavigatorCommand::Kind::kStop);
  EXPECT_TRUE(contains(r.m.status().message, "after 1.00 m")) << r.m.status().message;
  EXPECT_FALSE(r.m.current_place()) << "stopped inside an edge: the place is unknown";
  r.command(K::kStop);
  EXPECT_EQ(count_level(r.last, LogLevel::kError), 0U) << "STOP when stopped is harmless";
  // START_REPLAY again from the start place.
  r.command(K::kStartReplay);
  EXPECT_EQ(r.state(), State::kReplaying);
}

// ================================================================ lost

TEST(Mission, GivenAPathEdge_WhenConfidenceDrops_ThenSlowedRecoversAndLostAfterTheTimeout) {
  maps::TopologicalMap m;
  const auto s = m.add_node("start"), a = m.add_node("a");
  m.add_edge(s, a, path_edge(10.0));
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(std::move(m));
  EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower);
  r.detect(true, 0.9);
  EXPECT_EQ(r.state(), State::kReplaying);
  // Below path_min_confidence (0.4): slowed to slow_factor.
  r.t = 1.0;
  r.detect(true, 0.2);
  EXPECT_EQ(r.state(), State::kSlowed);
  ASSERT_TRUE(last_of<SetSpeedScale>(r.last));
  EXPECT_EQ(last_of<SetSpeedScale>(r.last)->scale, 0.5);
  EXPECT_EQ(count_level(r.last, LogLevel::kWarn), 1U);
  // Back above: full speed, replaying again.
  r.t = 2.0;
  r.detect(true, 0.6);
  EXPECT_EQ(r.state(), State::kReplaying);
  EXPECT_EQ(last_of<SetSpeedScale>(r.last)->scale, 1.0);
  // No path (found false counts as 0) continuously for lost_timeout_s (2 s): lost.
  r.t = 3.0;
  r.detect(false, 0.9);
  EXPECT_EQ(r.state(), State::kSlowed);
  r.t = 4.9;
  r.detect(false, 0.9);
  r.tick();
  EXPECT_EQ(r.state(), State::kSlowed);
  r.t = 5.0;
  r.tick();
  EXPECT_EQ(r.state(), State::kLost);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  EXPECT_EQ(last_of<SetSpeedScale>(r.last)->scale, 0.0);
  const std::string message = r.m.status().message;
  EXPECT_TRUE(contains(message, "path_follower confidence 0.00 below path_min_confidence 0.40")) << message;
  ASSERT_TRUE(last_of<SeedModel>(r.last));
  EXPECT_TRUE(last_of<SeedModel>(r.last)->model.empty());
  // Lost is kept: nothing restarts by itself.
  r.t = 6.0;
  r.detect(true, 0.9);
  EXPECT_EQ(r.state(), State::kLost);
}

TEST(Mission, GivenALandmarkEdge_ThenTurningNeverSlowsAndLowFollowingConfidenceLoses) {
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(hybrid_chain());
  // Turning for longer than the timeout with confidence 0: not lost (no confidence while turning).
  for (double t = 0.0; t <= 6.0; t += 0.5) {
    r.t = t;
    r.nav("turning", 0.0);
    r.tick();
  }
  EXPECT_EQ(r.state(), State::kReplaying);
  r.t = 6.5;
  r.nav("following", 0.1);  // below landmark_min_confidence 0.3
  EXPECT_EQ(r.state(), State::kSlowed);
  r.t = 8.5;
  r.nav("following", 0.1);
  EXPECT_EQ(r.state(), State::kLost);
  EXPECT_TRUE(contains(r.m.status().message, "landmark_navigator confidence 0.10 below landmark_min_confidence 0.30"))
      << r.m.status().message;
  ASSERT_TRUE(last_of<NavigatorCommand>(r.last));
  EXPECT_EQ(last_of<NavigatorCommand>(r.last)->kind, NavigatorCommand::Kind::kStop);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  EXPECT_EQ(r.m.speed_scale(), 0.0);
}

TEST(Mission, GivenNoDetectionAtAll_ThenSlowedAfterTheTimeoutAndLostAfterTwice) {
  maps::TopologicalMap m;
  const auto s = m.add_node("start"), a = m.add_node("a");
  m.add_edge(s, a, path_edge(10.0));
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(std::move(m));
  r.t = 2.0;
  r.tick();
  EXPECT_EQ(r.state(), State::kReplaying);
  r.t = 2.1;
  r.tick();
  EXPECT_EQ(r.state(), State::kSlowed);
  r.t = 4.1;
  r.tick();
  EXPECT_EQ(r.state(), State::kLost);
  EXPECT_TRUE(contains(r.m.status().message, "no path_follower confidence")) << r.m.status().message;
}

// ================================================================ go to a place

TEST(Mission, GivenBadGoals_ThenEachIsRefusedNamingTheReason) {
  {
    MissionConfig c = base_config();
    c.map_path = "";
    Rig r(c);
    r.goal("a");
    EXPECT_TRUE(contains(error_text(r.last), "goal 'a': no map loaded and parameter map_path is empty"))
        << error_text(r.last);
  }
  Rig r;
  r.odom(0.0, 0.0);
  r.goal("a");  // no map yet: map_path is loaded first
  ASSERT_TRUE(last_of<LoadMap>(r.last));
  r.loaded(hybrid_chain());
  EXPECT_EQ(r.state(), State::kGoing) << "the pending goal runs once the map is there";
  r.command(K::kStop);
  EXPECT_EQ(*r.m.current_place(), 0U) << "stopped before moving: still at start";
  r.goal("nowhere");
  EXPECT_TRUE(contains(error_text(r.last), "goal 'nowhere': no such place in the map (places: start, a, b, c, d)"))
      << error_text(r.last);
  r.goal("start");
  EXPECT_TRUE(contains(error_text(r.last), "goal 'start': the robot is already there")) << error_text(r.last);
  r.goal("");
  EXPECT_TRUE(contains(error_text(r.last), "empty place name")) << error_text(r.last);
  // Directed edges: from d nothing leads back.
  r.command(K::kNamePlace, "d");  // the operator says where the robot is
  EXPECT_EQ(*r.m.current_place(), 4U);
  r.goal("a");
  EXPECT_TRUE(contains(error_text(r.last), "goal 'a': no route from 'd' to 'a'")) << error_text(r.last);
  EXPECT_EQ(r.state(), State::kStopped);
  r.command(K::kNamePlace, "elsewhere");
  EXPECT_TRUE(contains(error_text(r.last), "the map has no such place")) << error_text(r.last);
  // Teaching: no goals.
  r.command(K::kStartTeach);
  r.goal("a");
  EXPECT_TRUE(contains(error_text(r.last), "goal 'a': teaching")) << error_text(r.last);
}

TEST(Mission, GivenAGoal_ThenTheShortestRouteIsPublishedAndDrivenEdgeByEdge) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartReplay);
  r.loaded(two_ways());  // START_REPLAY refused (branches); the map stays loaded
  ASSERT_TRUE(r.m.map());
  r.goal("goal");
  EXPECT_EQ(r.state(), State::kGoing);
  const auto route = last_of<PlannedRoute>(r.last);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->goal, "goal");
  EXPECT_EQ(route->edge_ids, (std::vector<maps::EdgeId>{0, 1}));
  EXPECT_EQ(route->places, (std::vector<std::string>{"start", "a", "goal"}));
  EXPECT_EQ(route->replans, 0U);
  EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower);
  EXPECT_EQ(r.m.status().goal, "goal");
  r.detect(true, 0.9);
  r.drive_to(2.0);
  EXPECT_EQ(r.m.status().edge_index, 1U);
  EXPECT_EQ(*r.m.current_place(), 1U);
  r.drive_to(4.0);
  EXPECT_EQ(r.state(), State::kDone);
  EXPECT_EQ(r.m.status().message, "arrived at 'goal'");
  EXPECT_EQ(*r.m.current_place(), 3U);
}

TEST(Mission, GivenAnEdgeFailsNearItsStart_ThenItIsBlockedAndTheOtherBranchIsPlanned) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartReplay);
  r.loaded(two_ways());
  r.goal("goal");
  r.t = 1.0;
  r.detect(true, 0.1);
  r.drive_to(0.25);  // within replan_max_progress_m (0.5)
  r.t = 3.0;
  r.tick();
  EXPECT_EQ(r.state(), State::kGoing) << "replanned, going again";
  const auto route = last_of<PlannedRoute>(r.last);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->edge_ids, (std::vector<maps::EdgeId>{2, 3}));
  EXPECT_EQ(route->replans, 1U);
  EXPECT_EQ(r.m.status().replans, 1U);
  EXPECT_TRUE(contains(r.m.status().message, "replanned after lost")) << r.m.status().message;
  EXPECT_EQ(r.m.active_primitive(), Primitive::kPathFollower);
  EXPECT_EQ(r.m.speed_scale(), 1.0);
  // The new route is driven from the edge's start (the robot has not left it).
  r.detect(true, 0.9);
  r.drive_to(0.25 + 3.0);
  r.drive_to(0.25 + 6.0);
  EXPECT_EQ(r.state(), State::kDone);
}

TEST(Mission, GivenEveryBranchFails_ThenFailedNamingThePlacesAndTheBlockedEdges) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartReplay);
  r.loaded(two_ways());
  r.goal("goal");
  r.t = 1.0;
  r.detect(false, 0.0);
  r.t = 3.0;
  r.tick();  // edge 0 lost: route over 2
  ASSERT_EQ(r.state(), State::kGoing);
  r.t = 4.0;
  r.detect(false, 0.0);
  r.t = 6.0;
  r.tick();  // edge 2 lost: nothing left
  EXPECT_EQ(r.state(), State::kFailed);
  EXPECT_TRUE(contains(r.m.status().message, "no route from 'start' to 'goal': edges [0, 2] blocked"))
      << r.m.status().message;
  EXPECT_EQ(r.m.active_primitive(), Primitive::kNone);
  // A new goal clears the blocked edges.
  r.goal("goal");
  EXPECT_EQ(r.state(), State::kGoing);
  EXPECT_EQ(last_of<PlannedRoute>(r.last)->edge_ids, (std::vector<maps::EdgeId>{0, 1}));
}

TEST(Mission, GivenAnEdgeFailsFarFromItsStart_ThenLostWithoutReplanningAndThePlaceIsUnknown) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartReplay);
  r.loaded(two_ways());
  r.goal("goal");
  r.detect(true, 0.9);
  r.drive_to(1.2);  // more than replan_max_progress_m into edge 0
  r.t = 1.0;
  r.detect(true, 0.1);
  r.t = 3.0;
  r.tick();
  EXPECT_EQ(r.state(), State::kLost);
  EXPECT_TRUE(contains(r.m.status().message, "more than replan_max_progress_m 0.50 m from 'start', not planned again"))
      << r.m.status().message;
  EXPECT_FALSE(r.m.current_place());
  r.goal("goal");
  EXPECT_TRUE(contains(error_text(r.last), "where the robot is is unknown")) << error_text(r.last);
  r.command(K::kNamePlace, "a");  // the operator put the robot at a
  r.goal("goal");
  EXPECT_EQ(r.state(), State::kGoing);
  EXPECT_EQ(last_of<PlannedRoute>(r.last)->edge_ids, (std::vector<maps::EdgeId>{1}));
}

TEST(Mission, GivenANavigatorFailureWhileGoing_ThenTheEdgeIsBlockedAndFailedWhenNoneIsLeft) {
  Rig r;
  r.odom(0.0, 0.0);
  r.replay(hybrid_chain());
  r.command(K::kStop);
  r.goal("b");
  ASSERT_EQ(r.state(), State::kGoing);
  EXPECT_EQ(last_of<NavigatorCommand>(r.last)->edge_ids, (std::vector<maps::EdgeId>{0, 1}));
  r.nav("failed");
  EXPECT_EQ(r.state(), State::kFailed);
  EXPECT_TRUE(contains(r.m.status().message, "no route from 'start' to 'b': edges [0] blocked (last: "
                                             "landmark_navigator failed"))
      << r.m.status().message;
}

TEST(Mission, GivenATeachJustSaved_WhenAGoalIsGiven_ThenItDrivesTheNewMapInTheTeachFrame) {
  Rig r;
  r.odom(0.0, 0.7);
  r.command(K::kStartTeach);
  r.command(K::kStartSegment);
  r.odom(2.0, 0.7);
  r.command(K::kEndSegment);
  r.command(K::kNamePlace, "far");
  r.command(K::kSaveMap);
  r.mapper("saved", 1, 3, "/maps/hybrid_staging");
  maps::TopologicalMap staging;
  staging.append_edge(segment(0.7, 2.0));
  r.last = r.m.map_saved("/maps/hybrid", r.m.build_hybrid_map(&staging), r.t);
  r.command(K::kStop);
  EXPECT_EQ(*r.m.current_place(), 1U) << "the robot is where teaching ended";
  r.command(K::kNamePlace, "start");  // carried back to the start
  r.odom(2.0, 0.7 + 0.05);
  r.goal("far");
  const auto nav = last_of<NavigatorCommand>(r.last);
  ASSERT_TRUE(nav);
  EXPECT_EQ(nav->edge_ids, (std::vector<maps::EdgeId>{0}));
  EXPECT_NEAR(nav->azimuth_offset_rad, 0.7, 1e-12) << "the map frame is the heading at START_TEACH";
}

TEST(Mission, GivenDone_ThenAGoalAndAReplayStartAgainAndAGoalSlowsLikeAReplay) {
  Rig r;
  r.odom(0.0, 0.0);
  r.command(K::kStartReplay);
  r.loaded(two_ways());
  r.goal("a");
  r.detect(true, 0.9);
  r.drive_to(2.0);
  ASSERT_EQ(r.state(), State::kDone);
  EXPECT_EQ(*r.m.current_place(), 1U);
  // done -> going, and going <-> slowed.
  r.goal("goal");
  EXPECT_EQ(r.state(), State::kGoing);
  EXPECT_EQ(last_of<PlannedRoute>(r.last)->edge_ids, (std::vector<maps::EdgeId>{1}));
  r.t = 1.0;
  r.detect(true, 0.1);
  EXPECT_EQ(r.state(), State::kSlowed);
  EXPECT_EQ(r.m.status().goal, "goal");
  r.t = 1.5;
  r.detect(true, 0.9);
  EXPECT_EQ(r.state(), State::kGoing);
  r.drive_to(4.0);
  ASSERT_EQ(r.state(), State::kDone);
  // done -> replaying (a chain map loaded by START_REPLAY with its directory).
  r.command(K::kStartReplay, "/maps/chain");
  ASSERT_TRUE(last_of<LoadMap>(r.last));
  r.loaded(hybrid_chain(), "/maps/chain");
  EXPECT_EQ(r.state(), State::kReplaying);
  EXPECT_EQ(r.m.status().goal, "") << "a replay has no goal";
  EXPECT_EQ(last_of<NavigatorCommand>(r.last)->map_dir, "/maps/chain");
}
