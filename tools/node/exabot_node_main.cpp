// exabot_node: the nodes on the domain, like `ros2 node list` / `ros2 node info`: names from
// ros_discovery_info (what our executors and every ROS 2 process announce), joined with the
// discovered readers and writers.
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/cdr_text/ros_name.hpp"
#include "exabot/cli/cli.hpp"
#include "ros_graph.hpp"

namespace cli = exabot::cli;
namespace rg = exabot::rosgraph;
using namespace std::chrono;

namespace {

struct Args {
  std::string verb, node;
  double wait_s = -1.0;  // < 0: the verb's default
};

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  auto* list = root.add_subcommand("list", "every node announced on the domain (ros_discovery_info), one full name a line");
  auto* info = root.add_subcommand(
      "info", "NODE's subscribers, publishers, service servers and clients with their types, as `ros2 node info`");
  info->add_option("NODE", a.node, "node name: /ns/name, or name (relative names are resolved to /name)")->required();
  cli::add_number(*list, "--wait-s", a.wait_s, "S", "wait S seconds for discovery (default 2; up to 3.5 s more while no other participant is known)")
      ->check(cli::in_range(0.0, 3600.0));
  cli::add_number(*info, "--wait-s", a.wait_s, "S", "wait up to S seconds for NODE and its endpoints (default 5)")
      ->check(cli::in_range(0.0, 3600.0));
  for (CLI::App* sub : {list, info}) sub->callback([&a, sub] { a.verb = sub->get_name(); });
  app.footer(
      "ROS_DOMAIN_ID selects the domain. `exabot_node VERB --help` lists a verb's flags.\n"
      "Exit status: 0 ok, 1 failed (e.g. the node is not on the domain), 2 bad usage.");
}

void print_section(const char* title, const std::map<std::string, std::string>& items) {
  std::printf("  %s:\n", title);
  for (const auto& [name, type] : items) std::printf("    %s: %s\n", name.c_str(), type.c_str());
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: list or info");
  if (a.wait_s < 0.0) a.wait_s = a.verb == "list" ? 2.0 : 5.0;
  std::string node_name;
  if (a.verb == "info") {
    std::string why;
    const auto resolved = exabot::cdr_text::resolve_cli_name(a.node, &why);
    if (!resolved) throw cli::UsageError("NODE: " + why);
    node_name = *resolved;
  }
  rg::Graph graph(exabot::bag::domain_from_env(), "exabot_node");
  const auto wait = milliseconds(static_cast<long>(a.wait_s * 1000));
  if (a.verb == "list") {
    graph.wait_for_discovery(wait);
    for (const auto& n : graph.nodes()) std::printf("%s\n", n.full_name().c_str());
    return 0;
  }
  if (!graph.wait_for_node(node_name, wait)) {
    std::cerr << "exabot_node: node " << node_name << " is not on the domain (waited " << a.wait_s
              << " s; `exabot_node list` shows the nodes)\n";
    return 1;
  }
  // The node is announced; give discovery the rest of the time to bring all its endpoints.
  const auto deadline = steady_clock::now() + wait;
  std::optional<rg::Node> node = graph.find_node(node_name);
  while (node && graph.undiscovered(*node) > 0 && steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(20));
    node = graph.find_node(node_name);
  }
  if (!node) {
    std::cerr << "exabot_node: node " << node_name << " left the domain\n";
    return 1;
  }
  const rg::NodeEndpoints e = graph.endpoints_of(*node);
  std::printf("%s\n", node_name.c_str());
  print_section("Subscribers", e.subscribers);
  print_section("Publishers", e.publishers);
  print_section("Service Servers", e.service_servers);
  print_section("Service Clients", e.service_clients);
  print_section("Action Servers", {});
  print_section("Action Clients", {});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_node", "the nodes on the DDS domain, like `ros2 node`: list, info NODE.");
  Args a;
  add_flags(app, a);
  return app.run(argc, argv, [&] { return run(a); });
}
