// teleop over DDS: words on /teleop/key -> turn-move Twists on /teleop/cmd_vel and teach
// commands on /teach/command (stdin is not a terminal under ctest: the topic is the input); the
// keyboard of a terminal the executor owns, and the terminal left alone when it does not (in the
// background of a terminal, without one).
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <filesystem>

#include "../../executor/test_support.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/messages.hpp"
#include "exabot/testkit/terminal_executor.hpp"
#include "exabot/testkit/test_domain.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
namespace TC = exabot_msgs::msg::TeachCommand_Constants;

namespace {
const std::string kLib = EXABOT_TELEOP_LIB;

// A composition of teleop alone with the keyboard on, as params/teach.yaml has it.
std::string keyboard_composition(const std::string& file) {
  return exabot::testing::write_file(file, "components:\n  - name: teleop\n    plugin: {library: " + kLib +
                                               ", class: exabot::teleop::Teleop}\n    parameters: {keyboard: true, "
                                               "publish_rate_hz: 20}\n");
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// An exabot_executor with teleop, started the way `start` says, must run, say once that the
// keyboard is off (`line`), and drive from words on /teleop/key; `stop` ends it (exit code).
void expect_runs_on_the_key_topic(const std::function<std::string()>& log, const std::string& line,
                                  const std::function<void()>& extra_checks, const std::function<int()>& stop) {
  Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                   "{string_pub: [/teleop/key], twist_sub: [/teleop/cmd_vel]}"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  ASSERT_TRUE(eventually([&] { return probe.matched(); }, 15000ms)) << log();
  std::this_thread::sleep_for(500ms);  // the child's writers learn of our readers a little later
  EXPECT_TRUE(eventually([&] { return log().find(line) != std::string::npos; }, 5000ms)) << log();
  extra_checks();
  // WHEN "forward" on the topic THEN it drives: the process runs (a stopped one would not answer)
  auto& twists = probe.twists["/teleop/cmd_vel"];
  probe.string_pub["/teleop/key"]->publish(exabot::testing::string_message("forward"));
  EXPECT_TRUE(eventually([&] {
    auto t = twists.last();
    return t && t->linear().x() == 0.2;
  })) << log();
  probe.string_pub["/teleop/key"]->publish(exabot::testing::string_message("stop"));
  EXPECT_TRUE(eventually([&] {
    auto t = twists.last();
    return t && t->linear().x() == 0.0;
  })) << log();
  for (const auto& t : twists.copy()) EXPECT_EQ(t->angular().z(), 0.0) << "a key typed on the terminal turned it";
  EXPECT_EQ(stop(), 0) << log();
  EXPECT_EQ(occurrences(log(), line), 1u) << "said once\n" << log();
  probe_ex.shutdown();
}
}  // namespace

TEST(TeleopComponent, GivenWordsOnTheKeyTopic_ThenTurnMoveCommandsAndTeachCommandsArePublished) {
  exabot::testing::claim_domain();
  Executor teleop(exabot::testing::one_component("teleop", kLib, "exabot::teleop::Teleop",
                                                 "{keyboard: true, forward_speed_mps: 0.2, speed_step_mps: 0.05, "
                                                 "turn_speed_radps: 0.5, publish_rate_hz: 20, map_path: /tmp/taught}"));
  Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                   "{string_pub: [/teleop/key], twist_sub: [/teleop/cmd_vel], "
                                                   "teach_sub: [/teach/command]}"));
  teleop.start();
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  ASSERT_TRUE(eventually([&] {
    return probe.string_pub["/teleop/key"]->subscription_count() > 0 && probe.publishers_of["/teleop/cmd_vel"]() > 0 &&
           probe.publishers_of["/teach/command"]() > 0;
  }));
  std::this_thread::sleep_for(300ms);  // the writers learn of our readers a little after we see them
  auto& twists = probe.twists["/teleop/cmd_vel"];
  auto& teach = probe.teach["/teach/command"];
  auto say = [&](const std::string& w) {
    std_msgs::msg::String m;
    m.data(w);
    probe.string_pub["/teleop/key"]->publish(m);
  };
  auto last_twist_is = [&](double v, double w) {
    return eventually([&] {
      auto t = twists.last();
      return t && std::abs(t->linear().x() - v) < 1e-9 && std::abs(t->angular().z() - w) < 1e-9;
    }, 10000ms);
  };
  auto teach_count = [&](uint8_t cmd) {
    int n = 0;
    for (const auto& c : teach.copy()) n += c->command() == cmd ? 1 : 0;
    return n;
  };

  // WHEN "forward" THEN drive at 0.2 m/s, repeated while moving, and a segment starts
  say("forward");
  EXPECT_TRUE(last_twist_is(0.2, 0.0));
  EXPECT_TRUE(eventually([&] { return teach_count(TC::START_SEGMENT) == 1; }));
  const std::size_t n = twists.size();
  EXPECT_TRUE(eventually([&] { return twists.size() >= n + 4; }, 10000ms)) << "repeated at publish_rate_hz";
  // WHEN "faster" THEN 0.25 m/s, no new segment
  say("faster");
  EXPECT_TRUE(last_twist_is(0.25, 0.0));
  // WHEN "left" THEN the segment ends and the robot turns in place
  say("left");
  EXPECT_TRUE(last_twist_is(0.0, 0.5));
  EXPECT_TRUE(eventually([&] { return teach_count(TC::END_SEGMENT) == 1; }));
  say("right");
  EXPECT_TRUE(last_twist_is(0.0, -0.5));
  // WHEN "stop" THEN one zero command, then silence (so that cmd_mux hands control back)
  say("stop");
  EXPECT_TRUE(last_twist_is(0.0, 0.0));
  std::this_thread::sleep_for(200ms);
  const std::size_t stopped = twists.size();
  std::this_thread::sleep_for(300ms);
  EXPECT_LE(twists.size(), stopped) << "nothing is repeated while stopped";
  // WHEN explicit teach words THEN the commands, SAVE_MAP with the configured map path
  say("start_segment");
  say("end_segment");
  say("save");
  ASSERT_TRUE(eventually([&] { return teach_count(TC::SAVE_MAP) == 1; }));
  EXPECT_EQ(teach_count(TC::START_SEGMENT), 2);
  EXPECT_EQ(teach_count(TC::END_SEGMENT), 2);
  for (const auto& c : teach.copy()) {
    if (c->command() == TC::SAVE_MAP) {
      EXPECT_EQ(c->argument(), "/tmp/taught");
    }
  }
  // WHEN an unknown word THEN nothing moves
  const std::size_t before = twists.size();
  say("jump");
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(twists.size(), before);
  // WHEN shut down while driving THEN stop() sends a last zero command
  say("forward");
  ASSERT_TRUE(last_twist_is(0.2 + 0.05, 0.0));
  teleop.shutdown();
  EXPECT_TRUE(last_twist_is(0.0, 0.0));
  probe_ex.shutdown();
}

TEST(TeleopComponent, GivenInvalidSpeeds_ThenLoadingFails) {
  exabot::testing::claim_domain();
  Executor ex(exabot::testing::one_component("teleop", kLib, "exabot::teleop::Teleop",
                                             "{forward_speed_mps: 0.8, max_forward_speed_mps: 0.6}"));
  try {
    ex.load();
    FAIL() << "a forward speed above its maximum must be rejected";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("forward_speed_mps"), std::string::npos) << e.what();
  }
}

// The keyboard: an exabot_executor process whose stdin is a pseudo-terminal, as when a person
// runs params/teach.yaml in a terminal.
TEST(TeleopComponent, GivenAnExecutorInATerminal_WhenKeysAreTyped_ThenItDrivesAndCtrlCRestoresTheTerminal) {
  exabot::testing::claim_domain();
  const std::string composition = exabot::testing::write_file(
      "teleop_tty.yaml", "components:\n  - name: teleop\n    plugin: {library: " + kLib +
                             ", class: exabot::teleop::Teleop}\n    parameters: {keyboard: true, publish_rate_hz: 20}\n");
  Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                   "{twist_sub: [/teleop/cmd_vel], teach_sub: [/teach/command]}"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);

  int master = -1;
  const std::string err_path = exabot::testing::temp_dir() + "/teleop_tty.err";
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (!freopen(err_path.c_str(), "w", stderr)) _exit(126);
    execl(EXABOT_EXECUTOR, EXABOT_EXECUTOR, composition.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  auto type = [&](char c) { ASSERT_EQ(::write(master, &c, 1), 1); };
  ASSERT_TRUE(eventually([&] {
    return probe.publishers_of["/teleop/cmd_vel"]() > 0 && probe.publishers_of["/teach/command"]() > 0;
  }, 15000ms))
      << exabot::testing::read_file(err_path);
  std::this_thread::sleep_for(500ms);  // the child's writers learn of our readers a little later
  // The component switched the terminal to raw mode (no echo, no line buffering) ...
  ASSERT_TRUE(eventually([&] {
    termios t{};
    return ::tcgetattr(master, &t) == 0 && (t.c_lflag & (ICANON | ECHO)) == 0;
  }, 5000ms));
  auto& twists = probe.twists["/teleop/cmd_vel"];
  auto last_twist_is = [&](double v, double w) {
    return eventually([&] {
      auto t = twists.last();
      return t && std::abs(t->linear().x() - v) < 1e-9 && std::abs(t->angular().z() - w) < 1e-9;
    }, 10000ms);
  };
  // ... so single key presses act without Enter.
  type('w');
  EXPECT_TRUE(last_twist_is(0.2, 0.0));
  type('a');
  EXPECT_TRUE(last_twist_is(0.0, 0.5));
  type(' ');
  EXPECT_TRUE(last_twist_is(0.0, 0.0));
  EXPECT_TRUE(eventually([&] { return probe.teach["/teach/command"].size() >= 2; })) << "START and END of a segment";
  // WHEN Ctrl-C THEN SIGINT (ISIG kept) stops the executor cleanly and the terminal is restored.
  type('\x03');
  int status = -1;
  const bool exited = eventually([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 10000ms);
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(exited) << exabot::testing::read_file(err_path);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << exabot::testing::read_file(err_path);
  termios t{};
  if (::tcgetattr(master, &t) == 0) {
    EXPECT_NE(t.c_lflag & ECHO, 0u) << "echo restored";
  }
  ::close(master);
  probe_ex.shutdown();
}

// `exabot_executor teach.yaml &` from a shell: the executor's process group is not the
// terminal's foreground. Touching the terminal would stop it (SIGTTOU); it must leave the
// terminal as it is and take keys from /teleop/key only.
TEST(TeleopComponent, GivenAnExecutorInTheBackgroundOfATerminal_ThenItLeavesTheTerminalAloneAndTakesKeysFromTheTopic) {
  exabot::testing::claim_domain();
  const std::filesystem::path log = exabot::testing::temp_dir() + "/teleop_background.log";
  exabot::testing::TerminalExecutor ex(EXABOT_EXECUTOR, {keyboard_composition("teleop_background.yaml")}, log,
                                       exabot::testing::TerminalJob::kBackground);
  expect_runs_on_the_key_topic(
      [&] { return ex.output(); }, "not in the foreground of its terminal",
      [&] {
        EXPECT_FALSE(ex.raw()) << "the terminal keeps its modes (echo, lines)";
        ex.type('a');  // a key on the terminal: the foreground's, never the background job's
        std::this_thread::sleep_for(300ms);
      },
      [&] { return ex.interrupt(); });
}

// Under a launcher or a service manager: stdin is no terminal at all.
TEST(TeleopComponent, GivenAnExecutorWithoutATerminal_ThenItSaysSoOnceAndTakesKeysFromTheTopic) {
  exabot::testing::claim_domain();
  const std::string log = exabot::testing::temp_dir() + "/teleop_no_tty.log";
  exabot::testing::ChildProcess ex({EXABOT_EXECUTOR, keyboard_composition("teleop_no_tty.yaml")},
                                   exabot::testing::ChildOptions{{}, log, log, "/dev/null"});
  expect_runs_on_the_key_topic([&] { return ex.out(); }, "stdin is not a terminal", [] {}, [&] { return ex.terminate(); });
}
