// The test kit itself (executor/testkit): simulated time stepped by the harness reaches the
// component's timers one period per step; the parameter check fails when a value is accepted or
// refused naming another key; the probe refuses topics it does not have; the README's test is
// test_readme_component.cpp.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "exabot/testkit/harness.hpp"
#include "test_components.hpp"  // tests/executor: Ticker (a timer on the context clock)

using namespace std::chrono_literals;
using exabot::testing::ComponentUnderTest;

namespace {
const ComponentUnderTest kTicker{.name = "ticker", .library = EXABOT_TEST_COMPONENTS_LIB,
                                 .cls = "exabot::testing::Ticker", .parameters = "{period_s: 0.1}"};
}  // namespace

TEST(Testkit, GivenSimulatedTime_WhenSteppedOnePeriodAtATime_ThenTheTimerTicksOncePerStepAtThatTime) {
  exabot::testing::HarnessOptions sim;
  sim.use_sim_time = true;
  sim.start_time_ns = 5'000'000'000;
  exabot::testing::Harness h(kTicker, "{}", sim);
  auto& ticker = h.component<exabot::testing::Ticker>();
  EXPECT_EQ(h.now().ns, 5'000'000'000);
  // The first /clock may fire the timer once (it was created at time 0); wait for that to pass.
  exabot::testing::eventually([&] { return ticker.last_tick_ns.load() == 5'000'000'000; }, 1000ms);
  const int before = ticker.ticks.load();
  for (int k = 1; k <= 5; ++k) {
    ASSERT_TRUE(h.step(100ms));
    ASSERT_TRUE(exabot::testing::eventually([&] { return ticker.ticks.load() == before + k; })) << "step " << k;
    EXPECT_EQ(ticker.last_tick_ns.load(), 5'000'000'000 + k * 100'000'000) << "the tick runs at the stepped time";
  }
  // WHEN time stands still THEN no tick (simulated time is the timer's only clock)
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(ticker.ticks.load(), before + 5);
  // advance(): five more periods, one tick each, answered before the next step
  int answered = 0;
  EXPECT_TRUE(h.advance(500ms, 100ms, [&](int k) {
    answered += exabot::testing::eventually([&] { return ticker.ticks.load() == before + 5 + k; }) ? 1 : 0;
  }));
  EXPECT_EQ(answered, 5);
  EXPECT_EQ(h.now().ns, 6'000'000'000);
}

TEST(Testkit, GivenTheParameterCheck_ThenItFailsWhenAValueIsAcceptedOrAnotherKeyIsNamed) {
  EXPECT_TRUE(exabot::testing::refuses_parameter(kTicker, "{period_s: 0}"));
  EXPECT_TRUE(exabot::testing::refuses_parameter(kTicker, "{period_s: 11}", "period_s"));
  EXPECT_FALSE(exabot::testing::refuses_parameter(kTicker, "{period_s: 0.5}")) << "a valid value";
  EXPECT_FALSE(exabot::testing::refuses_parameter(kTicker, "{period_s: 0}", "other_key"));
  const auto r = exabot::testing::refuses_parameter(kTicker, "{period_s: 0}");
  EXPECT_NE(std::string(r.message()).find("period_s"), std::string::npos) << "the error names the key: " << r.message();
}

TEST(Testkit, GivenTheProbe_WhenATopicIsNotItsOwn_ThenItSaysSoInsteadOfWaiting) {
  exabot::testing::Harness h(kTicker, "{twist_pub: [/a], twist_sub: [/b]}");
  auto& probe = h.probe();
  EXPECT_THROW(probe.matched({"/c"}), std::invalid_argument);
  EXPECT_THROW(h.publish("/b", exabot::testing::twist_message(0, 0)), std::invalid_argument);
  EXPECT_THROW(h.recorded<geometry_msgs::msg::Twist>("/a"), std::invalid_argument);
  EXPECT_FALSE(probe.matched()) << "nobody subscribes /a nor publishes /b";
  EXPECT_THROW(h.now(), std::logic_error) << "no simulated time asked";
}

TEST(Testkit, GivenTheReadme_ThenItsComponentTestIsTheOneCtestRuns) {
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string readme = read(std::string(EXABOT_SOURCE_DIR) + "/README.md");
  std::string test = read(std::string(EXABOT_SOURCE_DIR) + "/tests/executor/testkit/test_readme_component.cpp");
  ASSERT_NE(test.find("#include"), std::string::npos);
  test = test.substr(test.find("#include"));  // after the file's own comment
  EXPECT_NE(readme.find("## Writing a component"), std::string::npos);
  EXPECT_NE(readme.find("```cpp\n" + test + "```"), std::string::npos)
      << "README.md, \"Writing a component\": its test must equal test_readme_component.cpp from #include on";
}
