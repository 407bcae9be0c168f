// exabot_mission (tools/mission_cli) against the REAL mission component over Fast DDS: the mission
// runs in this test's executor with a small hybrid map written by maps::save_map (start -> mid ->
// far over path edges); the tool runs as a child process, as the operator runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../../executor/test_support.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/executor/messages.hpp"
#include "exabot/maps/map_storage.hpp"

using namespace exabot;
using exabot::testing::Child;
using exabot::testing::eventually;
namespace fs = std::filesystem;

namespace {

// Records /mission/route (transient-local, as the mission publishes it).
class RouteProbe : public Component {
 public:
  explicit RouteProbe(Context& ctx)
      : sub_(ctx.create_subscription<exabot_msgs::msg::MissionRoute>(
            "/mission/route", QoS::transient_local(10), [this](std::shared_ptr<const exabot_msgs::msg::MissionRoute> m) {
              std::lock_guard<std::mutex> lock(mutex_);
              routes_.push_back(std::move(m));
            })) {}
  std::shared_ptr<const exabot_msgs::msg::MissionRoute> last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return routes_.empty() ? nullptr : routes_.back();
  }

 private:
  Subscription<exabot_msgs::msg::MissionRoute>::SharedPtr sub_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const exabot_msgs::msg::MissionRoute>> routes_;
};

// start -> mid -> far, path edges of 2 m and 3 m (no driving needed to plan and start a goal).
fs::path write_map() {
  const fs::path dir = fs::path(exabot::testing::temp_dir()) / "map";
  maps::TopologicalMap map;
  const auto start = map.add_node("start");
  const auto mid = map.add_node("mid");
  const auto far = map.add_node("far");
  maps::PathFollowingEdge two_m, three_m;
  two_m.length_m = 2.0;
  three_m.length_m = 3.0;
  map.add_edge(start, mid, two_m);
  map.add_edge(mid, far, three_m);
  maps::save_map(map, dir);
  return dir;
}

Child tool(const std::vector<std::string>& args) {
  std::vector<std::string> argv{EXABOT_MISSION_TOOL};
  argv.insert(argv.end(), args.begin(), args.end());
  return Child::spawn(argv, {exabot::testing::claim_domain().env()});
}

}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(RouteProbe)

TEST(ExabotMission, GivenTheRealMission_WhenGoalsAreSent_ThenTheToolReportsTheAnswerAndTheRouteIsPublished) {
  exabot::testing::claim_domain();
  const fs::path map_dir = write_map();
  Executor mission(parse_composition(
      "threads: 2\ntransport: default\ncomponents:\n"
      "  - name: mission\n"
      "    plugin: {library: " EXABOT_MISSION_LIB ", class: exabot::mission::Mission}\n"
      "    parameters: {map_path: " + map_dir.string() + ", status_rate_hz: 2.0}\n"
      "    remappings: {odom: /odom}\n"
      "  - name: probe\n"
      "    plugin: {library: builtin, class: RouteProbe}\n",
      "mission.yaml"));
  mission.load();
  mission.start();
  auto* probe = dynamic_cast<RouteProbe*>(mission.component("probe"));
  ASSERT_NE(probe, nullptr);

  // An unknown place: refused, exit 1, the refusal names the place.
  {
    Child c = tool({"goto", "nowhere", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 1) << c.output_tail();
    EXPECT_NE(c.err().find("'nowhere'"), std::string::npos) << c.output_tail();
    EXPECT_NE(c.err().find("no such place"), std::string::npos) << c.output_tail();
  }
  EXPECT_EQ(probe->last(), nullptr) << "a refused goal plans no route";

  // A place of the map: the mission is going there, the route start -> mid -> far is published.
  {
    Child c = tool({"goto", "far", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 0) << c.output_tail();
    EXPECT_NE(c.out().find("goal far"), std::string::npos) << c.output_tail();
  }
  ASSERT_TRUE(eventually([&] { return probe->last() != nullptr; }));
  EXPECT_EQ(probe->last()->goal(), "far");
  EXPECT_EQ(probe->last()->places(), (std::vector<std::string>{"start", "mid", "far"}));

  // A status line, then STOP: the mission is stopped.
  {
    Child c = tool({"status", "--once", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 0) << c.output_tail();
    EXPECT_NE(c.out().find("goal far"), std::string::npos) << c.output_tail();
  }
  {
    Child c = tool({"stop", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 0) << c.output_tail();
    EXPECT_EQ(c.out().rfind("stopped", 0), 0U) << c.output_tail();
  }
  // Told where the robot is, then the chain replayed from there.
  {
    Child c = tool({"name", "start", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 0) << c.output_tail();
    EXPECT_NE(c.out().find("the robot is at 'start'"), std::string::npos) << c.output_tail();
  }
  {
    Child c = tool({"replay", "--wait-s", "10"});
    EXPECT_EQ(c.wait(), 0) << c.output_tail();
    EXPECT_EQ(c.out().rfind("replaying", 0), 0U) << c.output_tail();
  }
  mission.shutdown();
}

TEST(ExabotMission, GivenNoMission_ThenAGoalFailsNamingTheTopic) {
  exabot::testing::claim_domain();
  Child c = tool({"goto", "far", "--wait-s", "1"});
  EXPECT_EQ(c.wait(), 1) << c.output_tail();
  EXPECT_NE(c.err().find("/mission/goal"), std::string::npos) << c.output_tail();
}

TEST(ExabotMission, GivenBadUsage_ThenItExitsTwo) {
  Child no_place = tool({"goto"});
  EXPECT_EQ(no_place.wait(), 2) << no_place.output_tail();
  Child bad_wait = tool({"status", "--wait-s", "soon"});
  EXPECT_EQ(bad_wait.wait(), 2) << bad_wait.output_tail();
  EXPECT_NE(bad_wait.err().find("--wait-s"), std::string::npos) << bad_wait.output_tail();
  Child help = tool({"goto", "--help"});
  EXPECT_EQ(help.wait(), 0) << help.output_tail();
  EXPECT_NE(help.out().find("PLACE"), std::string::npos);
}
