// exabot_mission: the operator's command line of the hybrid mission (components/mission).
//   goto PLACE          /mission/goal
//   replay [--map DIR]  /teach/command START_REPLAY
//   stop                /teach/command STOP
//   name PLACE          /teach/command NAME_PLACE
//   status [--once]     prints /mission/status
// A command waits for the mission's answer on /mission/status and exits 0 when it was taken,
// 1 when refused or when no answer came. The DDS side is a one-component executor in this process
// (the project's own publishers and subscriptions), so the tool speaks exactly what the mission does.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "exabot/cli/cli.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/executor/messages.hpp"

namespace cli = exabot::cli;
namespace TC = exabot_msgs::msg::TeachCommand_Constants;
using Status = exabot_msgs::msg::MissionStatus;
using namespace std::chrono;

namespace exabot::mission_cli {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// The tool's DDS endpoints; the main thread publishes and reads the queue.
class MissionClient : public Component {
 public:
  explicit MissionClient(Context& ctx)
      : goal(ctx.create_publisher<std_msgs::msg::String>("/mission/goal")),
        command(ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/teach/command")) {
    QoS deep = QoS::default_profile();
    deep.depth = 100;
    status_sub_ = ctx.create_subscription<Status>("/mission/status", deep, [this](std::shared_ptr<const Status> m) {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(m));
    });
  }

  // The next status received (nullptr after `timeout` or SIGINT).
  std::shared_ptr<const Status> next(steady_clock::time_point deadline) {
    while (!g_stop && steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!queue_.empty()) {
          auto m = queue_.front();
          queue_.pop_front();
          return m;
        }
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
    return nullptr;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  std::size_t status_writers() const { return status_sub_->publisher_count(); }

  Publisher<std_msgs::msg::String>::SharedPtr goal;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr command;

 private:
  Subscription<Status>::SharedPtr status_sub_;
  std::mutex mutex_;
  std::deque<std::shared_ptr<const Status>> queue_;
};

struct Args {
  std::string verb, place, map_dir;
  double wait_s = 5.0;
  std::uint32_t domain = 0;
  bool domain_given = false, once = false;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// One line: state, primitive, edge i/n, from->to, distance done/left, confidence, goal, message.
std::string status_line(const Status& s) {
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, "%.2f/%.2f m, left %.2f m, confidence %.2f", s.edge_distance_m(),
                s.edge_length_m(), s.distance_left_m(), s.confidence());
  std::ostringstream os;
  os << s.state() << "  primitive " << (s.active_primitive().empty() ? "-" : s.active_primitive());
  if (s.edge_count() > 0) {
    os << "  edge " << s.edge_index() + 1 << "/" << s.edge_count() << " " << s.from_place() << "->" << s.to_place();
  } else {
    os << "  edge -";
  }
  os << "  " << numbers;
  if (!s.goal().empty()) os << "  goal " << s.goal();
  if (s.replans() > 0) os << "  replans " << s.replans();
  if (!s.message().empty()) os << "  : " << s.message();
  return os.str();
}

// How a command's answer reads on /mission/status: `taken` when the status shows it done,
// `refused_prefix` starts the mission's rejection message of this command ("<what>: <reason>").
struct Expectation {
  std::function<bool(const Status&)> taken;
  std::string refused_prefix;
};

bool is_state(const Status& s, std::initializer_list<const char*> states) {
  for (const char* st : states)
    if (s.state() == st) return true;
  return false;
}

Expectation expectation_of(const Args& a) {
  if (a.verb == "goto") {
    const std::string p = a.place;
    return {[p](const Status& s) { return s.goal() == p && is_state(s, {"going", "slowed"}); },
            "goal " + quoted(p) + ":"};
  }
  if (a.verb == "replay") {
    return {[](const Status& s) { return s.goal().empty() && is_state(s, {"replaying", "slowed"}); },
            "START_REPLAY"};
  }
  if (a.verb == "stop") {
    return {[](const Status& s) { return s.state() == "stopped"; }, "STOP"};
  }
  // name: outside teaching the answer is "the robot is at 'P'"; while teaching the current place
  // takes the name (the status's place of the current edge, or a message naming it).
  const std::string p = a.place;
  return {[p](const Status& s) {
            return s.message().rfind("NAME_PLACE", 0) != 0 &&
                   (s.message().find(quoted(p)) != std::string::npos || s.to_place() == p ||
                    (s.state() == "teaching" && s.from_place() == p));
          },
          "NAME_PLACE"};
}

// Waits until the publisher has a reader and /mission/status a writer (at most wait_s).
bool wait_matched(MissionClient& c, const std::function<std::size_t()>& readers, const std::string& topic,
                  double wait_s) {
  const auto deadline = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(wait_s));
  while (!g_stop && steady_clock::now() < deadline) {
    if (readers() > 0 && c.status_writers() > 0) return true;
    std::this_thread::sleep_for(milliseconds(10));
  }
  if (readers() == 0) {
    std::cerr << "exabot_mission: no subscriber of " << topic << " within " << wait_s << " s (is the mission running?)\n";
  } else {
    std::cerr << "exabot_mission: no writer of /mission/status within " << wait_s << " s\n";
  }
  return false;
}

int run_status(MissionClient& c, const Args& a) {
  const auto deadline = a.once ? steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(a.wait_s))
                               : steady_clock::time_point::max();
  std::size_t printed = 0;
  while (!g_stop) {
    auto s = c.next(deadline);
    if (!s) break;
    std::cout << status_line(*s) << "\n" << std::flush;
    ++printed;
    if (a.once) return cli::kExitOk;
  }
  if (a.once && printed == 0) {
    std::cerr << "exabot_mission: no mission answered on /mission/status within " << a.wait_s << " s\n";
    return cli::kExitFailed;
  }
  return cli::kExitOk;
}

int run_command(MissionClient& c, const Args& a) {
  const bool is_goal = a.verb == "goto";
  const std::string topic = is_goal ? "/mission/goal" : "/teach/command";
  const std::function<std::size_t()> readers = is_goal ? std::function<std::size_t()>([&] { return c.goal->subscription_count(); })
                                                       : std::function<std::size_t()>([&] { return c.command->subscription_count(); });
  if (!wait_matched(c, readers, topic, a.wait_s)) return cli::kExitFailed;
  // The last status before the command: a refusal still standing from an earlier command is not
  // this command's answer.
  std::string standing_message;
  while (auto old = c.next(steady_clock::now())) standing_message = old->message();

  if (is_goal) {
    std_msgs::msg::String m;
    m.data(a.place);
    c.goal->publish(m);
  } else {
    exabot_msgs::msg::TeachCommand m;
    m.command(a.verb == "replay" ? TC::START_REPLAY : a.verb == "stop" ? TC::STOP : TC::NAME_PLACE);
    m.argument(a.verb == "replay" ? a.map_dir : a.verb == "name" ? a.place : std::string());
    c.command->publish(m);
  }
  const Expectation e = expectation_of(a);
  const auto sent = steady_clock::now();
  const auto deadline = sent + duration_cast<steady_clock::duration>(duration<double>(a.wait_s));
  while (auto s = c.next(deadline)) {
    if (e.taken(*s)) {
      std::cout << status_line(*s) << "\n";
      return cli::kExitOk;
    }
    const bool refusal = s->message().rfind(e.refused_prefix, 0) == 0;
    // The same refusal text as before the command counts once the mission had time to answer
    // (status comes on every change: a fresh refusal with the same text changes nothing).
    if (refusal && (s->message() != standing_message || steady_clock::now() - sent > milliseconds(500))) {
      std::cout << status_line(*s) << "\n";
      std::cerr << "exabot_mission: refused: " << s->message() << "\n";
      return cli::kExitFailed;
    }
  }
  std::cerr << "exabot_mission: no mission answered on /mission/status within " << a.wait_s << " s\n";
  return cli::kExitFailed;
}

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  auto* go = root.add_subcommand("goto", "drive to PLACE: publishes it on /mission/goal, prints the mission's answer");
  go->add_option("PLACE", a.place, "a place (node name) of the mission's map")->required();
  auto* replay = root.add_subcommand("replay", "TeachCommand START_REPLAY: replay the map's chain from its start place");
  replay->add_option("--map", a.map_dir, "map directory (default: the loaded map or the mission's map_path)")
      ->type_name("DIR");
  auto* stop = root.add_subcommand("stop", "TeachCommand STOP: stop teaching, replaying or going");
  auto* name = root.add_subcommand(
      "name", "TeachCommand NAME_PLACE: name the current place while teaching, or tell the mission where the robot is");
  name->add_option("PLACE", a.place, "the place's name")->required();
  auto* status = root.add_subcommand("status", "print /mission/status, one line per message, until SIGINT");
  status->add_flag("--once", a.once, "print the first message and exit (1 when none within --wait-s)");
  for (CLI::App* sub : {go, replay, stop, name, status}) {
    cli::add_number(*sub, "--wait-s", a.wait_s, "S",
                    "wait up to S seconds for discovery and again for the mission's answer (default 5)")
        ->check(cli::in_range(0.0, 3600.0));
    cli::add_domain_flag(*sub, a.domain)->each([&a](const std::string&) { a.domain_given = true; });
    sub->callback([&a, sub] { a.verb = sub->get_name(); });
  }
  app.footer(
      "Examples:\n"
      "  exabot_mission goto far            # exit 0 when the mission is going there\n"
      "  exabot_mission name start          # the robot stands at 'start'\n"
      "  exabot_mission replay --map maps/garden\n"
      "  exabot_mission status --once\n"
      "A command prints the mission's answer (a /mission/status line). `exabot_mission VERB --help` lists a verb's "
      "flags.\n"
      "Exit status: 0 the mission took the command, 1 refused or no answer within --wait-s, 2 bad usage.");
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: goto, replay, stop, name or status");
  if ((a.verb == "goto" || a.verb == "name") && a.place.empty()) throw cli::UsageError("PLACE: empty place name");
  // ROS_DOMAIN_ID wins over a composition's domain: --domain sets it for this process.
  if (a.domain_given) ::setenv("ROS_DOMAIN_ID", std::to_string(a.domain).c_str(), 1);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Executor ex(parse_composition(
      "name: exabot_mission\nthreads: 1\ntransport: default\ncomponents:\n"
      "  - name: exabot_mission\n    plugin: {library: builtin, class: exabot::mission_cli::MissionClient}\n",
      "exabot_mission"));
  ex.load();
  ex.start();
  auto* client = dynamic_cast<MissionClient*>(ex.component("exabot_mission"));
  int rc = cli::kExitFailed;
  if (client != nullptr) rc = a.verb == "status" ? run_status(*client, a) : run_command(*client, a);
  ex.shutdown();
  return rc;
}

}  // namespace exabot::mission_cli

EXABOT_REGISTER_COMPONENT(exabot::mission_cli::MissionClient)

int main(int argc, char** argv) {
  cli::App app("exabot_mission", "the operator's command line of the hybrid mission: goals, replay, stop, places, status.");
  exabot::mission_cli::Args a;
  exabot::mission_cli::add_flags(app, a);
  return app.run(argc, argv, [&] { return exabot::mission_cli::run(a); });
}
