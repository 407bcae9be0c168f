// exabot_param against a running composition: every verb over the node's parameter services, and
// a dump that exabot_executor reads back (as a profile and as --set arguments).
#include <gtest/gtest.h>

#include "../../executor/test_support.hpp"

using exabot::testing::Child;
using namespace std::chrono_literals;

namespace {

const std::string kPlugin =
    "    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}\n";

std::string data_dir() { return std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00"; }

Child param(const std::vector<std::string>& args, const std::string& domain) {
  std::vector<std::string> argv{EXABOT_PARAM};
  argv.insert(argv.end(), args.begin(), args.end());
  return Child::spawn(argv, {domain});
}

TEST(ExabotParam, GivenARunningImageSource_ThenEachVerbWorksAndADumpReadsBack) {
  const std::string domain = exabot::testing::claim_domain().env();
  const std::string comp = exabot::testing::write_file(
      "param_src.yaml", "components:\n  - name: image_source\n    namespace: /robot\n" + kPlugin +
                            "    parameters: {path: " + data_dir() + ", rate_hz: 5.0, width: 320, height: 120}\n");
  Child ex = Child::spawn({EXABOT_EXECUTOR, comp}, {domain});

  Child list = param({"list", "/robot/image_source", "--wait-s", "15"}, domain);
  ASSERT_EQ(list.wait(20000ms), 0) << list.err();
  EXPECT_NE(list.out().find("  rate_hz\n"), std::string::npos) << list.out();
  EXPECT_NE(list.out().find("  width\n"), std::string::npos) << list.out();

  Child get = param({"get", "robot/image_source", "rate_hz"}, domain);  // relative: /robot/image_source
  ASSERT_EQ(get.wait(20000ms), 0) << get.err();
  EXPECT_EQ(get.out(), "Double value is: 5.0\n");

  Child set = param({"set", "/robot/image_source", "rate_hz", "12"}, domain);  // an integer for a double
  ASSERT_EQ(set.wait(20000ms), 0) << set.err();
  EXPECT_EQ(set.out().rfind("Set parameter successful", 0), 0u) << set.out();
  Child again = param({"get", "/robot/image_source", "rate_hz"}, domain);
  ASSERT_EQ(again.wait(20000ms), 0) << again.err();
  EXPECT_EQ(again.out(), "Double value is: 12.0\n");

  Child too_fast = param({"set", "/robot/image_source", "rate_hz", "1000.0"}, domain);
  EXPECT_EQ(too_fast.wait(20000ms), 1);
  EXPECT_EQ(too_fast.err().rfind("Setting parameter failed: ", 0), 0u) << too_fast.err();
  EXPECT_NE(too_fast.err().find("1000"), std::string::npos) << too_fast.err();
  Child read_only = param({"set", "/robot/image_source", "width", "10"}, domain);
  EXPECT_EQ(read_only.wait(20000ms), 1);
  EXPECT_EQ(read_only.err().rfind("Setting parameter failed: ", 0), 0u) << read_only.err();
  Child still = param({"get", "/robot/image_source", "rate_hz"}, domain);
  ASSERT_EQ(still.wait(20000ms), 0) << still.err();
  EXPECT_EQ(still.out(), "Double value is: 12.0\n");  // refused values changed nothing

  Child describe = param({"describe", "/robot/image_source", "rate_hz", "path"}, domain);
  ASSERT_EQ(describe.wait(20000ms), 0) << describe.err();
  EXPECT_EQ(describe.out().rfind("Parameter name: rate_hz\n  Type: double\n", 0), 0u) << describe.out();
  EXPECT_NE(describe.out().find("    Min value: 0.1\n    Max value: 240.0\n"), std::string::npos) << describe.out();
  EXPECT_NE(describe.out().find("Parameter name: path\n  Type: string\n"), std::string::npos) << describe.out();
  EXPECT_NE(describe.out().find("    Read only: true\n"), std::string::npos) << describe.out();

  Child unset = param({"get", "/robot/image_source", "no_such_parameter"}, domain);
  EXPECT_EQ(unset.wait(20000ms), 1);
  EXPECT_EQ(unset.out(), "Parameter not set.\n");

  Child all = param({"list", "--wait-s", "3"}, domain);
  ASSERT_EQ(all.wait(20000ms), 0) << all.err();
  EXPECT_NE(all.out().find("/robot/image_source:\n"), std::string::npos) << all.out();
  EXPECT_NE(all.out().find("  rate_hz\n"), std::string::npos) << all.out();

  // A profile dump, read back by a composition that sets nothing itself.
  const std::string profile = exabot::testing::temp_dir() + "/dump_profile.yaml";
  Child dump = param({"dump", "/robot/image_source", "--output-file", profile}, domain);
  ASSERT_EQ(dump.wait(20000ms), 0) << dump.err();
  const std::string bare = exabot::testing::write_file(
      "param_bare.yaml", "components:\n  - name: image_source\n    namespace: /robot\n" + kPlugin);
  Child check = Child::spawn({EXABOT_EXECUTOR, bare, "--profile", profile, "--check", "--describe"}, {domain});
  ASSERT_EQ(check.wait(20000ms), 0) << check.err() << exabot::testing::read_file(profile);
  EXPECT_NE(check.out().find("rate_hz (double) = 12 "), std::string::npos) << check.out();
  EXPECT_NE(check.out().find("width (int) = 320 "), std::string::npos) << check.out();

  // --set lines win over the composition's own rate_hz: 5.0.
  Child sets = param({"dump", "/robot/image_source", "--format", "set"}, domain);
  ASSERT_EQ(sets.wait(20000ms), 0) << sets.err();
  std::vector<std::string> argv{EXABOT_EXECUTOR, comp, "--check", "--describe"};
  std::istringstream lines(sets.out());
  for (std::string line; std::getline(lines, line);) argv.push_back(line);
  ASSERT_GT(argv.size(), 6u) << sets.out();
  Child check_sets = Child::spawn(argv, {domain});
  ASSERT_EQ(check_sets.wait(20000ms), 0) << check_sets.err() << sets.out();
  EXPECT_NE(check_sets.out().find("rate_hz (double) = 12 "), std::string::npos) << check_sets.out();

  Child ros2 = param({"dump", "/robot/image_source", "--format", "ros2"}, domain);
  ASSERT_EQ(ros2.wait(20000ms), 0) << ros2.err();
  EXPECT_EQ(ros2.out().rfind("/robot/image_source:\n  ros__parameters:\n", 0), 0u) << ros2.out();
  EXPECT_NE(ros2.out().find("    rate_hz: 12.0\n"), std::string::npos) << ros2.out();

  ex.signal(SIGINT);
  EXPECT_EQ(ex.wait(10000ms), 0) << ex.err();
}

TEST(ExabotParam, GivenMistakes_ThenAMissingNodeFailsAndBadUsageExits2) {
  const std::string domain = exabot::testing::claim_domain().env();
  Child missing = param({"get", "/nobody", "x", "--wait-s", "1"}, domain);
  EXPECT_EQ(missing.wait(20000ms), 1);
  EXPECT_NE(missing.err().find("/nobody"), std::string::npos) << missing.err();
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"get", "/n"}, {"set", "/n", "x"}, {"dump", "/n", "--format", "yaml"}, {"set", "~/x", "a", "1"},
           {"describe", "/n"}, {"get", "/n", "x", "--wait-s", "-1"}, {}}) {
    Child c = param(bad, domain);
    EXPECT_EQ(c.wait(20000ms), 2) << (bad.empty() ? "(no verb)" : bad[0]) << ": " << c.err();
  }
  Child help = param({"dump", "--help"}, domain);
  ASSERT_EQ(help.wait(20000ms), 0);
  EXPECT_NE(help.out().find("--profile DUMP.yaml"), std::string::npos) << help.out();
}

}  // namespace
