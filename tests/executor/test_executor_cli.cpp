// The exabot_executor program: exit codes and one message naming component, key and reason.
#include <gtest/gtest.h>

#include "test_support.hpp"

using exabot::testing::Child;
using exabot::testing::write_file;

namespace {

const std::string kLib = EXABOT_TEST_COMPONENTS_LIB;

std::string probe(const std::string& params) {
  return "components:\n  - name: probe\n    plugin: {library: " + kLib +
         ", class: exabot::testing::ParamProbe}\n    parameters: {" + params + "}\n";
}

TEST(ExecutorCli, GivenHelp_ThenUsageAndExitZero) {
  Child c = Child::spawn({EXABOT_EXECUTOR, "--help"});
  EXPECT_EQ(c.wait(), 0);
  EXPECT_NE(c.out().find("usage: exabot_executor"), std::string::npos);
}

TEST(ExecutorCli, GivenValidCompositionAndCheck_ThenOkAndExitZero) {
  Child c = Child::spawn({EXABOT_EXECUTOR, write_file("ok.yaml", probe("gain: 0.1")), "--check", "--describe"});
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.out().find("gain (double) = 0.1"), std::string::npos) << c.out();
}

TEST(ExecutorCli, GivenBadInputs_ThenExitOneWithOneLineNamingKeyAndReason) {
  struct Case {
    std::vector<std::string> extra;
    std::string yaml, must_contain;
  };
  std::vector<Case> cases = {
      {{}, probe("gain: 3"), "parameter 'gain'"},
      {{"--set", "probe.count=99"}, probe(""), "parameter 'count'"},
      {{"--set", "probe.mode=1"}, probe(""), "parameter 'mode'"},
      {{}, probe("speed: 1"), "parameter 'speed': unknown parameter"},
      {{}, "components: [", "malformed YAML"},
      {{}, "components:\n  - {name: a, plugin: {library: nope_lib, class: X}}\n", "library 'nope_lib' not found"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv{EXABOT_EXECUTOR, write_file("bad.yaml", c.yaml)};
    argv.insert(argv.end(), c.extra.begin(), c.extra.end());
    Child child = Child::spawn(argv);
    EXPECT_EQ(child.wait(), 1) << c.yaml;
    std::string err = child.err();
    EXPECT_NE(err.find(c.must_contain), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one message: " << err;
  }
}

TEST(ExecutorCli, GivenMissingFileOrBadOption_ThenNonZero) {
  Child a = Child::spawn({EXABOT_EXECUTOR, "/nonexistent/comp.yaml"});
  EXPECT_EQ(a.wait(), 1);
  EXPECT_NE(a.err().find("cannot open"), std::string::npos);
  Child b = Child::spawn({EXABOT_EXECUTOR, "--frobnicate"});
  EXPECT_EQ(b.wait(), 2);
}

TEST(ExecutorCli, GivenList_ThenTestComponentsAreFound) {
  Child c = Child::spawn({EXABOT_EXECUTOR, "--list"}, {"EXABOT_COMPONENT_PATH=" + std::string(EXABOT_TEST_LIB_DIR)});
  EXPECT_EQ(c.wait(), 0);
  EXPECT_NE(c.out().find("exabot::testing::Talker"), std::string::npos) << c.out();
}

}  // namespace
