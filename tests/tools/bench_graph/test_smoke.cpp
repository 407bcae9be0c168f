// exabot_bench_graph run as a program for a few frames of each primitive: it exits 0 and its
// JSON has every field, with frames matched to datagrams. No timing is asserted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/cli/json.hpp"

namespace fs = std::filesystem;

namespace {

exabot::cli::Json run_tool(const std::string& primitive, std::string& log) {
  const auto& domain = exabot::testing::claim_domain();
  const fs::path dir = fs::temp_directory_path() / ("exabot_bench_graph_smoke_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path json = dir / (primitive + ".json");
  const fs::path out = dir / (primitive + ".log");
  exabot::testing::ChildProcess child({EXABOT_BENCH_GRAPH, "--primitive", primitive, "--frames", "20",
                                       "--warmup-frames", "10", "--domain", domain.text(), "--json", json.string()},
                                      {{}, out.string(), out.string()});
  const int rc = child.wait(std::chrono::milliseconds(60000));
  log = child.output_tail();
  EXPECT_EQ(rc, 0) << log;
  exabot::cli::Json j;
  if (std::ifstream in(json); in) {
    j = exabot::cli::Json::parse(in);
  } else {
    ADD_FAILURE() << "no JSON written: " << log;
  }
  fs::remove_all(dir);
  return j;
}

void expect_fields(const exabot::cli::Json& j, const std::string& log) {
  for (const char* key : {"p50_ms", "p90_ms", "p99_ms", "max_ms", "frames", "processed", "matched", "dropped",
                          "unchanged", "superseded", "unmatched", "rate_hz", "command_rate_hz", "telemetry_hz",
                          "frame_size", "stages", "cpu", "machine"}) {
    EXPECT_TRUE(j.contains(key)) << "missing " << key << "\n" << log;
  }
  ASSERT_TRUE(j.contains("cpu") && j.contains("machine") && j.contains("stages")) << log;
  for (const char* key : {"user_s_per_s", "sys_s_per_s", "total_s_per_s"}) EXPECT_TRUE(j["cpu"].contains(key)) << key;
  for (const char* key : {"kernel", "cores", "load_average_1min_at_start"}) EXPECT_TRUE(j["machine"].contains(key)) << key;
  for (const char* key : {"frame_to_primitive_cmd", "mux_cmd_to_datagram", "primitive_processing"}) {
    EXPECT_TRUE(j["stages"].contains(key)) << key;
  }
  EXPECT_EQ(j.value("frames", 0), 20) << log;
  EXPECT_GT(j.value("matched", 0), 0) << log;
  EXPECT_LE(j.value("matched", 0), j.value("processed", 0));
  EXPECT_EQ(j.value("processed", 0) + j.value("dropped", 0), j.value("frames", 0));
  EXPECT_GT(j.value("p99_ms", 0.0), 0.0) << "matched frames have a latency";
}

}  // namespace

TEST(BenchGraphSmoke, GivenPathFollowingThenFramesAreMatchedToDatagramsAndTheJsonHasEveryField) {
  std::string log;
  const auto j = run_tool("path_follower", log);
  expect_fields(j, log);
  EXPECT_EQ(j.value("primitive", ""), "path_follower");
}

TEST(BenchGraphSmoke, GivenLandmarkNavigationThenFramesAreMatchedToDatagramsAndTheJsonHasEveryField) {
  std::string log;
  const auto j = run_tool("landmark_navigator", log);
  expect_fields(j, log);
  EXPECT_EQ(j.value("primitive", ""), "landmark_navigator");
}
