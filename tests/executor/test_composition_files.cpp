// Compositions as files: profiles (precedence, lookup, mistakes), relative paths resolved against
// the file that gives them, and the path checks of `--check`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "exabot/executor/executor.hpp"
#include "test_components.hpp"
#include "test_support.hpp"

using namespace exabot;
namespace fs = std::filesystem;

namespace {

// A fresh folder under the tests' temp folder.
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(exabot::testing::temp_dir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

std::string component(const std::string& name, const std::string& cls, const std::string& params) {
  return std::string("  - name: ") + name + "\n    plugin: {library: " + EXABOT_TEST_COMPONENTS_LIB +
         ", class: exabot::testing::" + cls + "}\n    parameters: {" + params + "}\n";
}

class CompositionFilesTest : public ::testing::Test {
 protected:
  void SetUp() override { exabot::testing::claim_domain(); }
};

TEST_F(CompositionFilesTest, GivenProfiles_ThenDefaultsLoseToProfilesInOrderWhichLoseToTheFileWhichLosesToSet) {
  // GIVEN a composition listing profile `a` (by name) and `b.yaml` (by path), which set what the
  // composition sets too, and a --set
  const fs::path dir = fresh_dir("precedence");
  write(dir / "profiles" / "a.yaml", "probe: {gain: 0.2, count: 4, mode: slow, enabled: true}\n");
  write(dir / "b.yaml", "probe: {count: 5, weights: [7]}\n");
  write(dir / "profiles" / "c.yaml", "probe: {gain: 0.3, mode: slow}\n");
  const fs::path file = write(dir / "comp.yaml", "profiles: [a, b.yaml]\ncomponents:\n" +
                                                     component("probe", "ParamProbe", "mode: fast"));
  // WHEN it is loaded, --set gives enabled, and one more profile comes after (as --profile c)
  CompositionSpec spec = load_composition_file(file.string());
  apply_set_override(spec, "probe.enabled=false");
  apply_profile(spec, profile_file("c", spec.base_dir, "/nowhere"));
  Executor ex(spec);
  ex.load();
  // THEN each value is the one of highest precedence that gives it
  const auto* probe = dynamic_cast<exabot::testing::ParamProbe*>(ex.component("probe"));
  ASSERT_NE(probe, nullptr);
  EXPECT_DOUBLE_EQ(probe->gain, 0.3);                        // profile c, the last profile
  EXPECT_EQ(probe->count, 5);                                // profile b over profile a
  EXPECT_EQ(probe->mode, "fast");                            // the composition over every profile
  EXPECT_FALSE(probe->enabled);                              // --set, even before a profile
  EXPECT_EQ(probe->weights, (std::vector<double>{7.0}));     // profile b
  EXPECT_EQ(spec.profiles, (std::vector<std::string>{(dir / "profiles" / "a.yaml").string(), (dir / "b.yaml").string(),
                                                       (dir / "profiles" / "c.yaml").string()}));
}

TEST_F(CompositionFilesTest, GivenAMissingProfile_ThenTheErrorNamesTheCompositionAndTheProfileFile) {
  const fs::path dir = fresh_dir("missing_profile");
  const fs::path file =
      write(dir / "comp.yaml", "profiles: [nothere]\ncomponents:\n" + component("probe", "ParamProbe", ""));
  try {
    load_composition_file(file.string());
    FAIL() << "a missing profile must not load";
  } catch (const CompositionError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find((dir / "profiles" / "nothere.yaml").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  }
}

TEST_F(CompositionFilesTest, GivenAProfileSectionForAnAbsentComponent_ThenANote_AndWhenNoneIsPresent_ThenAnError) {
  const fs::path dir = fresh_dir("absent_component");
  // GIVEN a profile for a teach and a replay composition, applied to the one with `probe` only
  write(dir / "profiles" / "shared.yaml", "probe: {count: 6}\nnavigator: {count: 2}\n");
  write(dir / "profiles" / "other.yaml", "navigator: {count: 2}\n");
  const fs::path file = write(dir / "comp.yaml", "profiles: [shared]\ncomponents:\n" + component("probe", "ParamProbe", ""));
  CompositionSpec spec = load_composition_file(file.string());
  // THEN its `probe` section applies and the other is one note naming the profile and component
  EXPECT_EQ(spec.components[0].parameters["count"].as<int>(), 6);
  ASSERT_EQ(spec.notes.size(), 1u);
  EXPECT_NE(spec.notes[0].find("'navigator'"), std::string::npos) << spec.notes[0];
  EXPECT_NE(spec.notes[0].find((dir / "profiles" / "shared.yaml").string()), std::string::npos) << spec.notes[0];
  // WHEN a profile names no component of the composition at all THEN it is the wrong profile: an error
  try {
    apply_profile(spec, profile_file("other", spec.base_dir, spec.base_dir));
    FAIL() << "a profile for none of the components must be refused";
  } catch (const CompositionError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find((dir / "profiles" / "other.yaml").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("navigator"), std::string::npos) << msg;
  }
}

TEST_F(CompositionFilesTest, GivenAnUnknownParameterInAProfile_ThenTheErrorNamesKeyAndProfile) {
  const fs::path dir = fresh_dir("profile_typo");
  write(dir / "profiles" / "typo.yaml", "probe: {gian: 0.1}\n");
  const fs::path file = write(dir / "comp.yaml", "profiles: [typo]\ncomponents:\n" + component("probe", "ParamProbe", ""));
  Executor ex(load_composition_file(file.string()));
  try {
    ex.load();
    FAIL() << "an unknown parameter in a profile must not load";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.key(), "gian");
    EXPECT_NE(msg.find("profiles/typo.yaml"), std::string::npos) << msg;
  }
}

TEST_F(CompositionFilesTest, GivenRelativePaths_ThenEachResolvesAgainstTheFileThatGivesIt_AndSetAgainstTheWorkingDirectory) {
  // GIVEN a composition in dir/sub, a profile in dir/sub/profiles, a --set, and a working
  // directory elsewhere
  const fs::path dir = fresh_dir("relative");
  const fs::path cwd = fresh_dir("relative_cwd");
  write(dir / "sub" / "profiles" / "p.yaml", "paths: {input_file: ../files/f.txt, input_files: [a.txt, /abs/b.txt]}\n");
  const fs::path file = write(dir / "sub" / "comp.yaml",
                              "profiles: [p]\ncomponents:\n" +
                                  component("paths", "PathProbe", "input_dir: ../data, device: ttyUSB0, source: '0'"));
  exabot::testing::WorkingDirectory in(cwd);
  CompositionSpec spec = load_composition_file(fs::relative(file, cwd).string());
  apply_set_override(spec, "paths.output=out/result.json");
  Executor ex(spec);
  ex.load();
  const auto* p = dynamic_cast<exabot::testing::PathProbe*>(ex.component("paths"));
  ASSERT_NE(p, nullptr);
  // THEN
  EXPECT_EQ(p->input_dir, (dir / "data").string());                          // the composition's folder
  EXPECT_EQ(p->input_file, (dir / "sub" / "files" / "f.txt").string());      // the profile's folder
  EXPECT_EQ(p->input_files, (std::vector<std::string>{(dir / "sub" / "profiles" / "a.txt").string(), "/abs/b.txt"}));
  EXPECT_EQ(p->output, (cwd / "out" / "result.json").string());               // --set: the working directory
  EXPECT_EQ(p->device, "ttyUSB0");                                            // a device is never resolved
  EXPECT_EQ(p->source, "0");                                                  // nor a device index
}

TEST_F(CompositionFilesTest, GivenAValueReplacedByCode_ThenItIsTakenAsGiven) {
  // GIVEN a composition value that a program (e.g. exabot_experiment) replaces after loading
  const fs::path dir = fresh_dir("replaced");
  const fs::path file = write(dir / "comp.yaml", "components:\n" + component("paths", "PathProbe", "input_dir: data"));
  CompositionSpec spec = load_composition_file(file.string());
  spec.components[0].parameters["input_dir"] = "elsewhere/data";
  Executor ex(spec);
  ex.load();
  // THEN the file's folder no longer applies to it
  EXPECT_EQ(dynamic_cast<exabot::testing::PathProbe*>(ex.component("paths"))->input_dir, "elsewhere/data");
}

TEST(ResolvePathValue, GivenEachRole_ThenOnlyRelativeFileAndFolderPathsAreResolved) {
  EXPECT_EQ(resolve_path_value("../x", PathRole::kInputDir, "/a/b"), "/a/x");
  EXPECT_EQ(resolve_path_value("x.yaml", PathRole::kInputFile, "/a"), "/a/x.yaml");
  EXPECT_EQ(resolve_path_value("out/m", PathRole::kOutput, "/a"), "/a/out/m");
  EXPECT_EQ(resolve_path_value("/abs/x", PathRole::kInputDir, "/a"), "/abs/x");
  EXPECT_EQ(resolve_path_value("", PathRole::kInputDir, "/a"), "");
  EXPECT_EQ(resolve_path_value("x", PathRole::kInputDir, ""), "x");        // no folder: as given
  EXPECT_EQ(resolve_path_value("x", PathRole::kNone, "/a"), "x");
  EXPECT_EQ(resolve_path_value("ttyS0", PathRole::kDevice, "/a"), "ttyS0");
  EXPECT_EQ(resolve_path_value("2", PathRole::kInputOrDevice, "/a"), "2");
  EXPECT_EQ(resolve_path_value("/dev/video0", PathRole::kInputOrDevice, "/a"), "/dev/video0");
  EXPECT_EQ(resolve_path_value("frames", PathRole::kInputOrDevice, "/a"), "/a/frames");
}

std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> one(const std::string& key, PathRole role,
                                                                       ParamValue value) {
  ParamDeclaration d{key, param_type_name(value), value, value, ParamInfo("", "").names(role)};
  return {{"c", {d}}};
}

TEST(CheckPaths, GivenEachRole_ThenAMissingOrWrongKindOfPathIsNamedWithKeyAndReason) {
  const fs::path dir = fresh_dir("check");
  write(dir / "file.txt", "x");
  const std::string d = dir.string(), f = (dir / "file.txt").string(), none = (dir / "none").string();
  // What exists as its role says passes.
  EXPECT_TRUE(check_paths(one("k", PathRole::kInputDir, d), true).empty());
  EXPECT_TRUE(check_paths(one("k", PathRole::kInputFile, f), true).empty());
  EXPECT_TRUE(check_paths(one("k", PathRole::kOutput, none), true).empty());  // written later; its folder exists
  EXPECT_TRUE(check_paths(one("k", PathRole::kDevice, "/dev/null"), true).empty());
  EXPECT_TRUE(check_paths(one("k", PathRole::kInputOrDevice, d), true).empty());
  EXPECT_TRUE(check_paths(one("k", PathRole::kInputOrDevice, "3"), true).empty());  // an index: not checked
  EXPECT_TRUE(check_paths(one("k", PathRole::kInputDir, ""), true).empty());       // none given
  EXPECT_TRUE(check_paths(one("k", PathRole::kNone, none), true).empty());
  // What does not is one problem naming component, key, path and reason.
  auto p = check_paths(one("map_path", PathRole::kInputDir, none), true);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].text(), "component 'c': parameter 'map_path': folder '" + none + "' does not exist");
  EXPECT_EQ(check_paths(one("k", PathRole::kInputDir, f), true).at(0).reason, "'" + f + "' is not a folder");
  EXPECT_EQ(check_paths(one("k", PathRole::kInputFile, none), true).at(0).reason, "file '" + none + "' does not exist");
  EXPECT_EQ(check_paths(one("k", PathRole::kInputFile, d), true).at(0).reason, "'" + d + "' is a folder, not a file");
  EXPECT_EQ(check_paths(one("k", PathRole::kOutput, none + "/x.json"), true).at(0).reason,
            "folder '" + none + "' of '" + none + "/x.json' does not exist");
  EXPECT_EQ(check_paths(one("k", PathRole::kInputOrDevice, none), true).at(0).reason, "'" + none + "' does not exist");
  EXPECT_EQ(check_paths(one("k", PathRole::kInputFile, std::vector<std::string>{f, none}), true).size(), 1u);
  // Devices: checked unless told not to.
  EXPECT_EQ(check_paths(one("device", PathRole::kDevice, "/dev/ttyNOPE"), true).at(0).reason,
            "device '/dev/ttyNOPE' does not exist");
  EXPECT_EQ(check_paths(one("path", PathRole::kInputOrDevice, "/dev/video77"), true).size(), 1u);
  EXPECT_TRUE(check_paths(one("device", PathRole::kDevice, "/dev/ttyNOPE"), false).empty());
  EXPECT_TRUE(check_paths(one("path", PathRole::kInputOrDevice, "/dev/video77"), false).empty());
}

}  // namespace
