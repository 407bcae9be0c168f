// The exabot_executor program: exit codes and one message naming component, key and reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_support.hpp"

using exabot::testing::Child;
using exabot::testing::write_file;
namespace fs = std::filesystem;

namespace {

// Every executor started here (--check and --describe-class create a participant) runs in this
// process's claimed domain (children inherit ROS_DOMAIN_ID).
[[maybe_unused]] const bool kDomainClaimed = (exabot::testing::claim_domain(), true);

const std::string kLib = EXABOT_TEST_COMPONENTS_LIB;
const std::string kTestLibPath = "EXABOT_COMPONENT_PATH=" + std::string(EXABOT_TEST_LIB_DIR);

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

TEST(ExecutorCli, GivenList_ThenTheInstalledClassesOnly_AndWithAll_ThenTestClassesApart) {
  // GIVEN the test components' folder on the search path (their classes register as testing)
  Child plain = Child::spawn({EXABOT_EXECUTOR, "--list"}, {kTestLibPath});
  EXPECT_EQ(plain.wait(), 0) << plain.err();
  // THEN --list shows the robot's classes and only counts the test classes
  EXPECT_NE(plain.out().find("exabot_cmd_mux_component: exabot::cmd_mux::CmdMuxComponent"), std::string::npos) << plain.out();
  EXPECT_EQ(plain.out().find("exabot::testing::Talker"), std::string::npos) << plain.out();
  EXPECT_NE(plain.out().find("not shown: --list --all"), std::string::npos) << plain.out();
  // AND --list --all lists them under their own heading, after the installed ones
  Child all = Child::spawn({EXABOT_EXECUTOR, "--list", "--all"}, {kTestLibPath});
  EXPECT_EQ(all.wait(), 0) << all.err();
  const std::string out = all.out();
  const auto heading = out.find("classes of tests, benchmarks and experiments");
  ASSERT_NE(heading, std::string::npos) << out;
  EXPECT_GT(out.find("exabot_test_components_component: exabot::testing::Talker"), heading) << out;
  EXPECT_LT(out.find("exabot::cmd_mux::CmdMuxComponent"), heading) << out;
}

TEST(ExecutorCli, GivenDescribe_ThenIntegerRangesPrintAsIntegers) {
  Child c = Child::spawn({EXABOT_EXECUTOR, write_file("describe.yaml", probe("")), "--check", "--describe"});
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.out().find("count (int) = 3  [default 3, range [1, 10]]"), std::string::npos) << c.out();
  EXPECT_NE(c.out().find("gain (double) = 0.5  [default 0.5, range [0, 1], 1/px]"), std::string::npos) << c.out();
}

TEST(ExecutorCli, GivenDescribeClass_ThenTheDeclarations_AndWithMarkdown_ThenExactlyTheReadmeBlock) {
  Child text = Child::spawn({EXABOT_EXECUTOR, "--describe-class", "exabot::testing::ParamProbe"}, {kTestLibPath});
  EXPECT_EQ(text.wait(), 0) << text.err();
  EXPECT_EQ(text.out().rfind("class exabot::testing::ParamProbe\n", 0), 0u) << text.out();
  EXPECT_NE(text.out().find("count (int) = 3  [default 3, range [1, 10]]"), std::string::npos) << text.out();

  Child md = Child::spawn({EXABOT_EXECUTOR, "--describe-class", "exabot::testing::ParamProbe", "--markdown"}, {kTestLibPath});
  EXPECT_EQ(md.wait(), 0) << md.err();
  EXPECT_EQ(md.out(),
            "<!-- parameters: exabot::testing::ParamProbe -->\n"
            "| parameter | type | default | range | unit | description |\n"
            "|---|---|---|---|---|---|\n"
            "| `gain` | double | 0.5 | [0, 1] | 1/px | a bounded double |\n"
            "| `count` | int | 3 | [1, 10] |  | a bounded int |\n"
            "| `enabled` | bool | false |  |  | a bool |\n"
            "| `mode` | string | fast | [fast, slow] |  | one of two |\n"
            "| `weights` | double[] | [1, 2] | [0, 100] |  | a list |\n"
            "<!-- /parameters -->\n");

  Child unknown = Child::spawn({EXABOT_EXECUTOR, "--describe-class", "exabot::NoSuchClass"}, {kTestLibPath});
  EXPECT_EQ(unknown.wait(), 1);
  EXPECT_NE(unknown.err().find("class 'exabot::NoSuchClass'"), std::string::npos) << unknown.err();
  Child usage = Child::spawn({EXABOT_EXECUTOR, "--markdown"});
  EXPECT_EQ(usage.wait(), 2);
  Child with_file = Child::spawn({EXABOT_EXECUTOR, "--describe-class", "exabot::testing::ParamProbe", "x.yaml"});
  EXPECT_EQ(with_file.wait(), 2);
}

// A composition of the PathProbe test component in `dir`, its parameters `params`.
std::string paths_composition(const fs::path& dir, const std::string& params, const std::string& top = "") {
  fs::create_directories(dir);
  const fs::path file = dir / "paths.yaml";
  std::ofstream(file) << top << "components:\n  - name: paths\n    plugin: {library: " << kLib
                      << ", class: exabot::testing::PathProbe}\n    parameters: {" << params << "}\n";
  return file.string();
}

TEST(ExecutorCli, GivenCheckFromAnotherFolder_ThenRelativePathsResolveAgainstTheFile) {
  // GIVEN a composition whose folder has data/ and frames.txt beside it, checked from /
  const fs::path dir = fs::path(exabot::testing::temp_dir()) / "cli_relative" / "params";
  fs::create_directories(dir / "data");
  std::ofstream(dir / "frames.txt") << "x";
  const std::string file = paths_composition(dir, "input_dir: data, input_file: ./frames.txt, output: out.json");
  exabot::testing::WorkingDirectory root("/");
  Child c = Child::spawn({EXABOT_EXECUTOR, file, "--check", "--describe"});
  // THEN it passes, and --describe shows the resolved paths
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.out().find("input_dir (string) = " + (dir / "data").string()), std::string::npos) << c.out();
  EXPECT_NE(c.out().find(": OK (1 components)"), std::string::npos) << c.out();
}

TEST(ExecutorCli, GivenCheckWithAMissingFolder_ThenExitOneWithOneLineNamingComponentKeyAndPath) {
  const fs::path dir = fs::path(exabot::testing::temp_dir()) / "cli_missing";
  const std::string file = paths_composition(dir, "input_dir: no_such_folder");
  Child c = Child::spawn({EXABOT_EXECUTOR, file, "--check"});
  EXPECT_EQ(c.wait(), 1);
  const std::string err = c.err();
  EXPECT_EQ(err, "exabot_executor: component 'paths': parameter 'input_dir': folder '" + (dir / "no_such_folder").string() +
                     "' does not exist\n");
}

TEST(ExecutorCli, GivenCheckWithAMissingDevice_ThenExitOne_AndWithNoDeviceCheck_ThenOk) {
  const std::string file = paths_composition(fs::path(exabot::testing::temp_dir()) / "cli_device", "device: /dev/ttyNOPE9");
  Child checked = Child::spawn({EXABOT_EXECUTOR, file, "--check"});
  EXPECT_EQ(checked.wait(), 1);
  EXPECT_NE(checked.err().find("parameter 'device': device '/dev/ttyNOPE9' does not exist"), std::string::npos)
      << checked.err();
  Child skipped = Child::spawn({EXABOT_EXECUTOR, file, "--check", "--no-device-check"});
  EXPECT_EQ(skipped.wait(), 0) << skipped.err();
  Child usage = Child::spawn({EXABOT_EXECUTOR, file, "--no-device-check"});
  EXPECT_EQ(usage.wait(), 2);
}

TEST(ExecutorCli, GivenProfileFlag_ThenItAppliesAfterTheFilesProfiles_AndAMissingOneIsNamed) {
  // GIVEN a composition with profile `a`, and --profile b (by name: beside the composition)
  const fs::path dir = fs::path(exabot::testing::temp_dir()) / "cli_profile";
  fs::create_directories(dir / "profiles");
  std::ofstream(dir / "profiles" / "a.yaml") << "probe: {count: 4, gain: 0.2}\n";
  std::ofstream(dir / "profiles" / "b.yaml") << "probe: {count: 5}\n";
  const fs::path file = dir / "comp.yaml";
  std::ofstream(file) << "profiles: [a]\ncomponents:\n  - name: probe\n    plugin: {library: " << kLib
                      << ", class: exabot::testing::ParamProbe}\n";
  Child c = Child::spawn({EXABOT_EXECUTOR, file.string(), "--profile", "b", "--check", "--describe"});
  // THEN b's count wins over a's, a's gain stays
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.out().find("count (int) = 5"), std::string::npos) << c.out();
  EXPECT_NE(c.out().find("gain (double) = 0.2"), std::string::npos) << c.out();
  // AND a missing profile is one error line naming its file
  Child missing = Child::spawn({EXABOT_EXECUTOR, file.string(), "--profile", "nothere", "--check"});
  EXPECT_EQ(missing.wait(), 1);
  const std::string err = missing.err();
  EXPECT_NE(err.find((dir / "profiles" / "nothere.yaml").string()), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
