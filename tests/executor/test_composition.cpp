// Composition loading: every error names the component, the key and the reason (typed).
#include <gtest/gtest.h>

#include "exabot/executor/executor.hpp"
#include "test_components.hpp"
#include "test_support.hpp"

using namespace exabot;
using exabot::testing::write_file;

namespace {

std::string probe_yaml(const std::string& params, const std::string& extra = "") {
  return std::string("threads: 1\ncomponents:\n  - name: probe\n    plugin: {library: ") + EXABOT_TEST_COMPONENTS_LIB +
         ", class: exabot::testing::ParamProbe}\n" + extra + "    parameters: {" + params + "}\n";
}

// Loads `yaml` and returns the error message (empty if it loaded).
template <class Error>
std::string load_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    CompositionSpec spec = parse_composition(yaml, "test.yaml");
    for (auto& s : sets) apply_set_override(spec, s);
    Executor ex(spec);
    ex.load();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class CompositionTest : public ::testing::Test {
 protected:
  void SetUp() override { exabot::testing::claim_domain(); }
  void TearDown() override { exabot::testing::claim_domain(); }  // undoes a test's own ROS_DOMAIN_ID
};

TEST_F(CompositionTest, GivenMalformedYaml_WhenParsed_ThenCompositionErrorNamesTheFile) {
  std::string msg = load_error<CompositionError>("components: [ {name: a, plugin: ");
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenUnknownTopLevelKey_ThenItIsNamed) {
  std::string msg = load_error<CompositionError>("threds: 2\ncomponents: []\n");
  EXPECT_NE(msg.find("'threds'"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenUnknownComponentKey_ThenItIsNamed) {
  std::string msg = load_error<CompositionError>(
      "components:\n  - name: a\n    plugin: {library: x, class: y}\n    parameterz: {}\n");
  EXPECT_NE(msg.find("component 'a'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'parameterz'"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenMistypedThreads_ThenTheKeyAndValueAreNamed) {
  std::string msg = load_error<CompositionError>("threads: many\ncomponents: []\n");
  EXPECT_NE(msg.find("threads"), std::string::npos) << msg;
  EXPECT_NE(msg.find("many"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenMissingLibrary_ThenLoadErrorNamesComponentAndLibrary) {
  std::string msg = load_error<LoadError>(
      "components:\n  - name: cam\n    plugin: {library: exabot_no_such_component, class: A}\n");
  EXPECT_NE(msg.find("component 'cam'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exabot_no_such_component"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenUnknownClass_ThenLoadErrorNamesTheClass) {
  std::string msg = load_error<LoadError>(std::string("components:\n  - name: x\n    plugin: {library: ") +
                                          EXABOT_TEST_COMPONENTS_LIB + ", class: exabot::testing::Nope}\n");
  EXPECT_NE(msg.find("component 'x'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exabot::testing::Nope"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exabot::testing::Talker"), std::string::npos) << "lists the registered classes: " << msg;
}

TEST_F(CompositionTest, GivenUnknownParameter_ThenParameterErrorNamesIt) {
  std::string msg = load_error<ParameterError>(probe_yaml("gian: 0.1"));
  EXPECT_NE(msg.find("component 'probe'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'gian'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown parameter"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenMistypedParameters_ThenEachIsRejectedWithItsType) {
  struct Case {
    std::string params, key, expected;
  };
  for (const Case& c : {Case{"gain: fast", "'gain'", "expected double"}, Case{"count: 2.5", "'count'", "expected int"},
                        Case{"enabled: 1", "'enabled'", "expected bool"},
                        Case{"weights: 3", "'weights'", "double[]"}}) {
    std::string msg = load_error<ParameterError>(probe_yaml(c.params));
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.params << ": " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.params << ": " << msg;
  }
}

TEST_F(CompositionTest, GivenOutOfRangeOrNotAllowedValues_ThenRejectedNotClamped) {
  EXPECT_NE(load_error<ParameterError>(probe_yaml("gain: 1.5")).find("out of range"), std::string::npos);
  EXPECT_NE(load_error<ParameterError>(probe_yaml("count: 0")).find("out of range"), std::string::npos);
  EXPECT_NE(load_error<ParameterError>(probe_yaml("weights: [1, 200]")).find("out of range"), std::string::npos);
  EXPECT_NE(load_error<ParameterError>(probe_yaml("mode: medium")).find("not one of"), std::string::npos);
}

TEST_F(CompositionTest, GivenSetOverride_WhenOutOfRange_ThenRejected_AndWhenValid_ThenApplied) {
  EXPECT_NE(load_error<ParameterError>(probe_yaml(""), {"probe.gain=7"}).find("'gain'"), std::string::npos);
  EXPECT_NE(load_error<CompositionError>(probe_yaml(""), {"nobody.gain=0.1"}).find("no component named 'nobody'"),
            std::string::npos);
  EXPECT_NE(load_error<CompositionError>(probe_yaml(""), {"probe_gain"}).find("COMPONENT.PARAM=VALUE"),
            std::string::npos);

  CompositionSpec spec = parse_composition(probe_yaml("gain: 0.25, weights: [3, 4.5]"), "test.yaml");
  apply_set_override(spec, "probe.count=7");
  apply_set_override(spec, "probe.mode=slow");
  Executor ex(spec);
  ex.load();
  auto* probe = dynamic_cast<exabot::testing::ParamProbe*>(ex.component("probe"));
  ASSERT_NE(probe, nullptr);
  EXPECT_DOUBLE_EQ(probe->gain, 0.25);
  EXPECT_EQ(probe->count, 7);
  EXPECT_EQ(probe->mode, "slow");
  EXPECT_FALSE(probe->enabled);  // default kept
  EXPECT_EQ(probe->weights, (std::vector<double>{3.0, 4.5}));
}

TEST_F(CompositionTest, GivenInvalidTopicInRemapping_ThenTopicNameErrorNamesIt) {
  for (std::string bad : {"/cmd vel", "/1abc", "/a//b", "/a/"}) {
    std::string msg = load_error<TopicNameError>(probe_yaml("", "    remappings: {cmd_vel: \"" + bad + "\"}\n"));
    EXPECT_NE(msg.find(bad), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find("component 'probe'"), std::string::npos) << msg;
  }
}

TEST_F(CompositionTest, GivenDuplicateNamesOrBadQos_ThenRejected) {
  std::string lib = EXABOT_TEST_COMPONENTS_LIB;
  std::string dup = "components:\n  - {name: a, plugin: {library: " + lib + ", class: exabot::testing::Ticker}}\n"
                    "  - {name: a, plugin: {library: " + lib + ", class: exabot::testing::Ticker}}\n";
  EXPECT_NE(load_error<CompositionError>(dup).find("duplicate"), std::string::npos);
  std::string qos = "components:\n  - name: t\n    plugin: {library: " + lib + ", class: exabot::testing::Talker}\n"
                    "    qos: {image_raw: {preset: fastest}}\n";
  std::string msg = load_error<CompositionError>(qos);
  EXPECT_NE(msg.find("fastest"), std::string::npos) << msg;
}

TEST_F(CompositionTest, GivenComponentFailingAtStart_ThenComponentErrorNamesIt) {
  CompositionSpec spec = parse_composition(std::string("components:\n  - name: cam\n    plugin: {library: ") +
                                               EXABOT_TEST_COMPONENTS_LIB + ", class: exabot::testing::FailingStart}\n",
                                           "t.yaml");
  Executor ex(spec);
  ex.load();
  try {
    ex.start();
    FAIL() << "start() should throw";
  } catch (const ComponentError& e) {
    EXPECT_NE(std::string(e.what()).find("component 'cam'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dev/video99"), std::string::npos) << e.what();
  }
}

TEST_F(CompositionTest, GivenRosDomainId_ThenItOverridesTheFile) {
  setenv("ROS_DOMAIN_ID", "77", 1);  // parsed only: no participant joins domain 77
  CompositionSpec spec = parse_composition("domain: 3\ncomponents: []\n", "t.yaml");
  EXPECT_EQ(spec.options.domain_id, 77);
  setenv("ROS_DOMAIN_ID", "x7", 1);
  EXPECT_THROW(parse_composition("components: []\n", "t.yaml"), CompositionError);
}

}  // namespace
