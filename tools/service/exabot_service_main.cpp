// exabot_service: ROS 2 services on the domain, like `ros2 service`: list [-t], type NAME,
// call NAME TYPE 'YAML'. Names and types come from discovery (the rq/<name>Request and
// rr/<name>Reply topics of rmw_fastrtps' mapping); a call's request is built from YAML with the
// project's definitions (exabot_cdr_text) and sent by the raw client of service_client.hpp.
#include <cstdio>
#include <iostream>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/cdr_text/cdr_text.hpp"
#include "exabot/cdr_text/ros_name.hpp"
#include "exabot/cli/cli.hpp"
#include "ros_graph.hpp"
#include "service_client.hpp"

namespace cli = exabot::cli;
namespace rg = exabot::rosgraph;
using namespace std::chrono;

namespace {

struct Args {
  std::string verb, name, type, values = "{}";
  bool show_types = false;
  double wait_s = -1.0;  // < 0: the verb's default
};

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  auto* list = root.add_subcommand("list", "every service on the domain (servers and clients), one name a line");
  list->add_flag("-t,--show-types", a.show_types, "print each service's type after its name: /name [pkg/srv/Type]");
  cli::add_number(*list, "--wait-s", a.wait_s, "S", "wait S seconds for discovery (default 2; up to 3.5 s more while no other participant is known)")
      ->check(cli::in_range(0.0, 3600.0));
  auto* type = root.add_subcommand("type", "the type of service NAME (pkg/srv/Type)");
  type->add_option("NAME", a.name, "service name: /node/service or node/service")->required();
  cli::add_number(*type, "--wait-s", a.wait_s, "S", "wait up to S seconds for the service to appear (default 5)")
      ->check(cli::in_range(0.0, 3600.0));
  auto* call = root.add_subcommand(
      "call",
      "sends one request to service NAME and prints the reply, as `ros2 service call`; the request's fields are "
      "given as YAML (missing fields take their defaults)");
  call->add_option("NAME", a.name, "service name: /node/service or node/service")->required();
  call->add_option("TYPE", a.type, "service type, e.g. std_srvs/srv/SetBool")->required();
  call->add_option("VALUES", a.values, "the request as YAML, e.g. '{data: true}' (default '{}': all defaults)");
  cli::add_number(*call, "--wait-s", a.wait_s, "S",
                  "wait up to S seconds for the service, and again for its reply (default 5)")
      ->check(cli::in_range(0.0, 3600.0));
  for (CLI::App* sub : {list, type, call}) sub->callback([&a, sub] { a.verb = sub->get_name(); });
  app.footer(
      "ROS_DOMAIN_ID selects the domain. `exabot_service VERB --help` lists a verb's flags.\n"
      "Example: exabot_service call /image_source/get_parameters rcl_interfaces/srv/GetParameters "
      "'{names: [rate_hz]}'\n"
      "Exit status: 0 ok, 1 failed (no such service, no reply), 2 bad usage (also an unknown type or YAML that "
      "does not fit the request).");
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: list, type or call");
  if (a.wait_s < 0.0) a.wait_s = a.verb == "list" ? 2.0 : 5.0;
  const auto wait = milliseconds(static_cast<long>(a.wait_s * 1000));
  std::string service;
  if (a.verb != "list") {
    std::string why;
    const auto resolved = exabot::cdr_text::resolve_cli_name(a.name, &why);
    if (!resolved) throw cli::UsageError("NAME: " + why);
    service = *resolved;
  }
  exabot::bag::MsgDefinitions defs;
  std::vector<uint8_t> request;
  if (a.verb == "call") {
    if (!rg::service_dds_types(a.type)) throw cli::UsageError("TYPE: '" + a.type + "' is not a service type pkg/srv/Name");
    defs.add_embedded();
    if (!defs.has(a.type + "_Request") || !defs.has(a.type + "_Response")) {
      throw cli::UsageError("TYPE: " + a.type + " is not one of the project's service types (idl/*/srv/)");
    }
    try {
      request = exabot::cdr_text::encode_cdr(defs, a.type + "_Request", a.values);
    } catch (const exabot::cdr_text::CdrTextError& e) {
      throw cli::UsageError(std::string("VALUES: ") + e.what());
    }
  }

  rg::Graph graph(exabot::bag::domain_from_env(), "exabot_service");
  if (a.verb == "list") {
    graph.wait_for_discovery(wait);
    for (const auto& [name, type] : graph.services()) {
      if (a.show_types) std::printf("%s [%s]\n", name.c_str(), type.c_str());
      else std::printf("%s\n", name.c_str());
    }
    return 0;
  }
  if (a.verb == "type") {
    std::string type;
    const auto deadline = steady_clock::now() + wait;
    while (true) {
      const auto services = graph.services();
      if (const auto it = services.find(service); it != services.end()) type = it->second;
      if (!type.empty() || steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(milliseconds(20));
    }
    if (type.empty()) {
      std::cerr << "exabot_service: no service " << service << " on the domain (waited " << a.wait_s << " s)\n";
      return 1;
    }
    std::printf("%s\n", type.c_str());
    return 0;
  }

  exabot::service::RawServiceClient client(graph.participant(), service, a.type);
  if (!client.wait_for_service(milliseconds(200))) {
    std::cerr << "waiting for service to become available...\n";
    if (!client.wait_for_service(wait)) {
      std::cerr << "exabot_service: service " << service << " [" << a.type << "] did not appear within " << a.wait_s
                << " s\n";
      return 1;
    }
  }
  std::printf("requester: making request: %s\n\n",
              exabot::cdr_text::repr_cdr(defs, a.type + "_Request", request).c_str());
  std::fflush(stdout);
  const auto reply = client.call(request, wait);
  if (!reply) {
    std::cerr << "exabot_service: no reply from " << service << " within " << a.wait_s << " s\n";
    return 1;
  }
  try {
    std::printf("response:\n%s\n\n", exabot::cdr_text::repr_cdr(defs, a.type + "_Response", *reply).c_str());
  } catch (const exabot::cdr_text::CdrTextError& e) {
    std::cerr << "exabot_service: the reply is not a " << a.type << "_Response: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_service", "ROS 2 services on the DDS domain, like `ros2 service`: list, type, call.");
  Args a;
  add_flags(app, a);
  return app.run(argc, argv, [&] { return run(a); });
}
