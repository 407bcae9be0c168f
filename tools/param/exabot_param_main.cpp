// exabot_param: the parameters of running nodes, like `ros2 param`: list, get, set, describe,
// dump, over each node's ROS 2 parameter services (rcl_interfaces, rmw_fastrtps' request/reply
// mapping; the client is tools/service's raw one, independent of the executor's server code).
#include <cstdio>
#include <iostream>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/cdr_text/ros_name.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/executor/atomic_file.hpp"
#include "param_client.hpp"
#include "param_text.hpp"
#include "ros_graph.hpp"

namespace cli = exabot::cli;
namespace prm = exabot::param;
namespace rg = exabot::rosgraph;
using namespace std::chrono;

namespace {

struct Args {
  std::string verb, node, name, value, output_file, format = "profile";
  std::vector<std::string> names;
  double wait_s = -1.0;  // < 0: the verb's default
};

const char* kDumpHelp =
    "Reading a dump back into exabot_executor (its parameter precedence, lowest first: defaults, profiles, the "
    "composition's own `parameters:`, --set):\n"
    "  --format profile (default): `exabot_executor COMPOSITION.yaml --profile DUMP.yaml` sets every parameter the "
    "composition does not set itself; or paste the node's block under the component's `parameters:` in the "
    "composition.\n"
    "  --format set: one `--set=COMPONENT.NAME=VALUE` a line, which wins over everything: "
    "`mapfile -t sets < DUMP; exabot_executor COMPOSITION.yaml \"${sets[@]}\"`.\n"
    "  --format ros2: the ROS 2 params file shape (/node:\\n  ros__parameters:), for ROS 2 nodes (`--ros-args "
    "--params-file`); exabot_executor does not read it.";

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  const std::string node_help = "node name: /ns/name, or name (resolved to /name)";
  auto* list = root.add_subcommand("list", "the parameter names of NODE, or of every node on the domain");
  list->add_option("NODE", a.node, node_help);
  auto* get = root.add_subcommand("get", "the value of NODE's parameter NAME: \"Double value is: 0.5\"");
  get->add_option("NODE", a.node, node_help)->required();
  get->add_option("NAME", a.name, "parameter name")->required();
  auto* set = root.add_subcommand(
      "set",
      "sets NODE's parameter NAME to VALUE while it runs (VALUE is YAML: 0.5, 10, true, [1.0, 2.0], text; an "
      "integer for a double parameter is taken as that double). The node checks it (type, range, whether it may "
      "change at run time): \"Set parameter successful\" or \"Setting parameter failed: <reason>\" (exit 1)");
  set->add_option("NODE", a.node, node_help)->required();
  set->add_option("NAME", a.name, "parameter name")->required();
  set->add_option("VALUE", a.value, "the new value, as YAML")->required();
  auto* describe = root.add_subcommand("describe", "type, description and constraints of NODE's parameters NAME...");
  describe->add_option("NODE", a.node, node_help)->required();
  describe->add_option("NAME", a.names, "parameter names")->required();
  auto* dump = root.add_subcommand("dump", "every parameter of NODE with its current value, as YAML");
  dump->add_option("NODE", a.node, node_help)->required();
  dump->add_option("--output-file", a.output_file, "write the dump to FILE (atomically) instead of stdout")
      ->type_name("FILE");
  cli::add_choice(*dump, "--format", a.format, "NAME", "profile (default), set or ros2: see below",
                  {"profile", "set", "ros2"});
  dump->footer(kDumpHelp);
  for (CLI::App* sub : {list, get, set, describe, dump}) {
    cli::add_number(*sub, "--wait-s", a.wait_s, "S",
                    "wait up to S seconds for the node's parameter services, and again for each reply (default 5; "
                    "list without NODE: S seconds of discovery, default 2, up to 3.5 s more while no other participant is known)")
        ->check(cli::in_range(0.0, 3600.0));
    sub->callback([&a, sub] { a.verb = sub->get_name(); });
  }
  app.footer(
      "ROS_DOMAIN_ID selects the domain. `exabot_param VERB --help` lists a verb's flags (dump: how to read a dump "
      "back).\nExit status: 0 ok, 1 failed (no such node, parameter not set, a value refused), 2 bad usage.");
}

std::string resolve(const std::string& text, const char* what) {
  std::string why;
  const auto r = exabot::cdr_text::resolve_cli_name(text, &why);
  if (!r) throw cli::UsageError(std::string(what) + ": " + why);
  return *r;
}

int list_all(rg::Graph& graph, milliseconds discovery, milliseconds timeout) {
  graph.wait_for_discovery(discovery);
  const auto services = graph.services();
  int rc = 0;
  for (const auto& node : graph.nodes()) {
    if (services.count(node.full_name() + "/list_parameters") == 0) continue;
    prm::ParamClient client(graph.participant(), node.full_name(), timeout);
    try {
      const auto names = client.list();
      std::printf("%s:\n", node.full_name().c_str());
      for (const auto& n : names) std::printf("  %s\n", n.c_str());
    } catch (const prm::ParamServiceError& e) {
      std::cerr << "exabot_param: " << e.what() << "\n";
      rc = 1;
    }
  }
  return rc;
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: list, get, set, describe or dump");
  const bool all_nodes = a.verb == "list" && a.node.empty();
  if (a.wait_s < 0.0) a.wait_s = all_nodes ? 2.0 : 5.0;
  const auto wait = milliseconds(static_cast<long>(a.wait_s * 1000));
  const std::string node = all_nodes ? "" : resolve(a.node, "NODE");

  rg::Graph graph(exabot::bag::domain_from_env(), "exabot_param");
  if (all_nodes) return list_all(graph, wait, milliseconds(5000));
  prm::ParamClient client(graph.participant(), node, wait);
  if (a.verb == "list") {
    for (const auto& n : client.list()) std::printf("  %s\n", n.c_str());
  } else if (a.verb == "get") {
    const auto values = client.get({a.name});
    if (values.size() != 1 || values[0].type() == prm::kNotSet) {
      std::printf("Parameter not set.\n");
      return 1;
    }
    std::printf("%s\n", prm::get_line(values[0]).c_str());
  } else if (a.verb == "set") {
    rcl_interfaces::msg::Parameter p;
    p.name(a.name);
    p.value(prm::fit_to(prm::parse_value(a.value), client.types({a.name})[0]));
    const auto r = client.set({p})[0];
    if (!r.successful()) {
      std::cerr << "Setting parameter failed" << (r.reason().empty() ? "" : ": " + r.reason()) << "\n";
      return 1;
    }
    std::printf("Set parameter successful%s\n", r.reason().empty() ? "" : (": " + r.reason()).c_str());
  } else if (a.verb == "describe") {
    const auto ds = client.describe(a.names);
    for (const auto& d : ds) std::printf("%s", prm::describe_block(d).c_str());
  } else {  // dump
    const auto names = client.list();
    const auto values = names.empty() ? std::vector<rcl_interfaces::msg::ParameterValue>{} : client.get(names);
    if (values.size() != names.size()) {
      throw prm::ParamServiceError(node + "/get_parameters answered " + std::to_string(values.size()) +
                                   " values for the " + std::to_string(names.size()) + " names it lists");
    }
    std::vector<prm::NamedValue> named;
    for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) named.push_back({names[k], values[k]});
    const auto format = a.format == "set" ? prm::DumpFormat::set
                        : a.format == "ros2" ? prm::DumpFormat::ros2
                                             : prm::DumpFormat::profile;
    const std::string text = prm::dump_text(node, named, format);
    if (a.output_file.empty()) std::printf("%s", text.c_str());
    else exabot::write_file_atomically(a.output_file, std::string_view(text));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_param", "the parameters of running nodes, like `ros2 param`: list, get, set, describe, dump.");
  Args a;
  add_flags(app, a);
  return app.run(argc, argv, [&] {
    try {
      return run(a);
    } catch (const prm::ParamServiceError& e) {
      std::cerr << "exabot_param: " << e.what() << "\n";
      return 1;
    }
  });
}
