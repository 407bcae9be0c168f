// Every tool on the command-line layer, run as a user runs it: --help exits 0 with the help on
// stdout; a bad number, an unknown flag or a renamed flag exits 2 with one line on stderr that
// names the flag. The tools are the programs in EXABOT_CLI_TOOLS (comma list: those this build has).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/testkit/child_process.hpp"

namespace {

struct ToolRun {
  int status;
  std::string out, err;
};

ToolRun run_tool(const std::string& tool, const std::vector<std::string>& args) {
  static int n = 0;
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("exabot_cli_tools_" + std::to_string(::getpid()) + "_" + std::to_string(n++)))
                               .string();
  std::vector<std::string> argv{std::string(EXABOT_BIN_DIR) + "/" + tool};
  argv.insert(argv.end(), args.begin(), args.end());
  exabot::testing::ChildProcess child(argv, {.stdout_path = base + ".out", .stderr_path = base + ".err"});
  ToolRun r{child.wait(std::chrono::seconds(20)), child.out(), child.err()};
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return r;
}

std::vector<std::string> built_tools() {
  std::vector<std::string> tools;
  std::stringstream ss(EXABOT_CLI_TOOLS);
  std::string t;
  while (std::getline(ss, t, ',')) {
    if (!t.empty()) tools.push_back(t);
  }
  return tools;
}

// Per tool: arguments that are right except one number flag's value, and that flag.
struct BadNumber {
  std::vector<std::string> args;
  std::string flag;
};
const std::map<std::string, BadNumber>& bad_numbers() {
  static const std::map<std::string, BadNumber> m{
      {"exabot_topic", {{"hz", "/t", "--wait-s", "soon"}, "--wait-s"}},
      {"exabot_bag", {{"record", "--all", "--chunk-size", "big"}, "--chunk-size"}},
      {"exabot_bag_test_pub", {{"--count", "many"}, "--count"}},
      {"exabot_bench_bag", {{"--duration-s", "1s"}, "--duration-s"}},
      {"exabot_sim_render", {{"--world", "w", "--pose", "start", "--out", "o.png", "--frame", "1.5"}, "--frame"}},
      {"exabot_bench_sim_render", {{"--frames", "lots"}, "--frames"}},
      {"exabot_sim_crop_texture",
       {{"--image", "i", "--rect", "0,0,1,1", "--out", "o.jpg", "--quality", "high"}, "--quality"}},
      {"exabot_bench_transport", {{"--rate-hz", "fast"}, "--rate-hz"}},
      {"exabot_bench_bridge", {{"--rate-hz", "fast"}, "--rate-hz"}},
      {"exabot_sim_robot", {{"--slip", "0.1x"}, "--slip"}},
      {"exabot_path_eval", {{"--images", "d", "--process-width", "wide"}, "--process-width"}},
      {"exabot_bench_path", {{"--passes", "three"}, "--passes"}},
      {"exabot_experiment", {{"--scenario", "square_convergence", "--json", "x.json", "--loops", "many"}, "--loops"}},
      {"exabot_replay_eval", {{"--teach", "t", "--repeat", "r", "--distance-per-frame", "far"}, "--distance-per-frame"}},
      {"exabot_bench_replay", {{"--landmarks", "many"}, "--landmarks"}},
      {"exabot_feature_eval", {{"--dataset", "d", "--features", "many"}, "--features"}},
      {"exabot_train_grief", {{"--dataset", "d", "--out", "o", "--generations", "lots"}, "--generations"}},
      {"exabot_bench_features", {{"--passes", "three"}, "--passes"}},
      {"exabot_map", {{"add-path", "d", "a", "b", "--length-m", "far"}, "--length-m"}},
      {"exabot_bench_graph", {{"--primitive", "path_follower", "--frames", "many"}, "--frames"}},
      {"exabot_mission", {{"status", "--wait-s", "soon"}, "--wait-s"}},
      {"exabot_node", {{"list", "--wait-s", "soon"}, "--wait-s"}},
      {"exabot_param", {{"get", "/n", "x", "--wait-s", "soon"}, "--wait-s"}},
      {"exabot_service", {{"list", "--wait-s", "soon"}, "--wait-s"}},
  };
  return m;
}

// Names the tools had before the layer (the same thing now has one name everywhere).
const std::multimap<std::string, std::vector<std::string>>& old_names() {
  static const std::multimap<std::string, std::vector<std::string>> m{
      {"exabot_bag", {"record", "--all", "--duration", "1"}},
      {"exabot_bag_test_pub", {"--hz", "30"}},
      {"exabot_bench_bag", {"--seconds", "1"}},
      {"exabot_bench_bag", {"--hz", "30"}},
      {"exabot_sim_robot", {"--duration", "1"}},
      {"exabot_sim_render", {"--world", "w", "--pose", "start", "--out", "o.png", "--time", "1"}},
      {"exabot_sim_render", {"--world", "w", "--pose", "start", "--out", "o.png", "--height", "0.4"}},
      {"exabot_bench_path", {"--repeat", "3"}},
      {"exabot_experiment", {"--scenario", "square_convergence", "--json", "x.json", "--duration", "40"}},
      {"exabot_experiment", {"--scenario", "square_convergence", "--json", "x.json", "--repeat", "2"}},
      {"exabot_replay_eval", {"--teach", "t", "--repeat", "r", "--max-features", "1000"}},
      {"exabot_bench_replay", {"--max-features", "1000"}},
      {"exabot_bench_replay", {"--repeats", "3"}},
      {"exabot_feature_eval", {"--dataset", "d", "--descriptor", "brief"}},
      {"exabot_bench_features", {"--repeats", "3"}},
  };
  return m;
}

TEST(ToolExitStatus, GivenHelpThenEveryToolExitsZeroWithItsUsageOnStdout) {
  ASSERT_FALSE(built_tools().empty());
  for (const std::string& tool : built_tools()) {
    const ToolRun r = run_tool(tool, {"--help"});
    EXPECT_EQ(r.status, 0) << tool << ": " << r.err;
    EXPECT_NE(r.out.find("Usage: " + tool), std::string::npos) << tool << ": " << r.out;
    EXPECT_EQ(r.err, "") << tool;
  }
}

TEST(ToolExitStatus, GivenABadNumberThenEveryToolExitsTwoWithOneLineNamingTheFlag) {
  for (const std::string& tool : built_tools()) {
    const auto it = bad_numbers().find(tool);
    ASSERT_NE(it, bad_numbers().end()) << tool << " has no bad-number case in this test";
    const ToolRun r = run_tool(tool, it->second.args);
    EXPECT_EQ(r.status, 2) << tool << ": " << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": " + it->second.flag + ": '", 0), 0U) << tool << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << tool << ": " << r.err;
  }
}

TEST(ToolExitStatus, GivenAnUnknownFlagThenEveryToolExitsTwoNamingIt) {
  for (const std::string& tool : built_tools()) {
    // The tool's required arguments (those of the bad-number case without its last flag), then
    // the unknown flag: a missing required flag is reported first.
    std::vector<std::string> args = bad_numbers().at(tool).args;
    args.resize(args.size() - 2);
    // exabot_map's only number is its required --length-m: keep it, with a good value.
    if (tool == "exabot_map") args.insert(args.end(), {"--length-m", "1"});
    args.push_back("--no-such-flag");
    const ToolRun r = run_tool(tool, args);
    EXPECT_EQ(r.status, 2) << tool << ": " << r.err;
    EXPECT_NE(r.err.find("--no-such-flag"), std::string::npos) << tool << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << tool << ": " << r.err;
  }
}

TEST(ToolExitStatus, GivenAFlagNameFromBeforeTheLayerThenTheToolRefusesIt) {
  for (const std::string& tool : built_tools()) {
    const auto [first, last] = old_names().equal_range(tool);
    for (auto it = first; it != last; ++it) {
      const ToolRun r = run_tool(tool, it->second);
      EXPECT_EQ(r.status, 2) << tool << " " << it->second[it->second.size() - 2] << ": " << r.err;
    }
  }
}

}  // namespace
