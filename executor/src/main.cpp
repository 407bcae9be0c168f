// exabot_executor: loads the components of a composition YAML into one process and runs them.
#include <iostream>
#include <string>
#include <vector>

#include "exabot/executor/executor.hpp"

namespace {

const char* kUsage = R"(usage: exabot_executor COMPOSITION.yaml [--set COMPONENT.PARAM=VALUE ...] [--check] [--describe]
       exabot_executor --list
       exabot_executor --help

Loads the components listed in COMPOSITION.yaml (shared libraries) into one process with one
DDS participant, runs their callbacks on executor threads and stops them in reverse order on
SIGINT/SIGTERM.

options:
  --set C.P=V   override parameter P of component C (V is YAML: 10, 0.5, true, [1, 2], text)
  --check       load and validate the composition and every parameter, start nothing, exit
  --describe    print every component's declared parameters (type, default, value, range, unit)
  --list        list the component classes found on the search path
  --help        this text

environment:
  ROS_DOMAIN_ID          DDS domain (overrides the file's 'domain'), as in ROS 2
  EXABOT_COMPONENT_PATH  ':'-separated folders searched first for component libraries
  EXABOT_LOG_LEVEL       debug | info | warn | error
  ROS_LOCALHOST_ONLY     1: keep DDS traffic on the loopback interface, as in ROS 2

exit status: 0 on a clean shutdown, 1 on a composition, parameter or load error, 2 on bad usage.)";

void describe(const exabot::Executor& ex) {
  for (const auto& [name, decls] : ex.parameters()) {
    std::cout << "component " << name << "\n";
    for (const auto& d : decls) {
      std::cout << "  " << d.name << " (" << d.type << ") = " << exabot::param_to_string(d.value)
                << "  [default " << exabot::param_to_string(d.default_value);
      if (d.info.min || d.info.max) {
        std::cout << ", range " << (d.info.min ? std::to_string(*d.info.min) : "-inf") << ".."
                  << (d.info.max ? std::to_string(*d.info.max) : "inf");
      }
      if (!d.info.unit.empty()) std::cout << ", " << d.info.unit;
      std::cout << "]  " << d.info.description << "\n";
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string file;
  std::vector<std::string> sets;
  bool check = false, list = false, show = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    } else if (a == "--set") {
      if (i + 1 >= args.size()) {
        std::cerr << "exabot_executor: --set needs COMPONENT.PARAM=VALUE\n";
        return 2;
      }
      sets.push_back(args[++i]);
    } else if (a.rfind("--set=", 0) == 0) {
      sets.push_back(a.substr(6));
    } else if (a == "--check") {
      check = true;
    } else if (a == "--describe") {
      show = true;
    } else if (a == "--list") {
      list = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "exabot_executor: unknown option '" << a << "' (see --help)\n";
      return 2;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "exabot_executor: more than one composition file given ('" << file << "', '" << a << "')\n";
      return 2;
    }
  }
  if (list) {
    for (auto& line : exabot::list_available_components()) std::cout << line << "\n";
    return 0;
  }
  if (file.empty()) {
    std::cerr << "exabot_executor: no composition file given (see --help)\n";
    return 2;
  }
  exabot::Executor::install_signal_handlers();
  try {
    exabot::CompositionSpec spec = exabot::load_composition_file(file);
    for (auto& s : sets) exabot::apply_set_override(spec, s);
    if (check) spec.options.announce_ros_graph = false;
    exabot::Executor executor(std::move(spec));
    executor.load();
    if (show) describe(executor);
    if (check) {
      std::cout << file << ": OK (" << executor.spec().components.size() << " components)\n";
      return 0;
    }
    executor.start();
    int code = executor.spin();
    executor.shutdown();
    return code;
  } catch (const exabot::RuntimeError& e) {
    std::cerr << "exabot_executor: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "exabot_executor: " << e.what() << "\n";
    return 1;
  }
}
