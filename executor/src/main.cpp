// exabot_executor: loads the components of a composition YAML into one process and runs them.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "exabot/executor/executor.hpp"

namespace {

const char* kUsage = R"(usage: exabot_executor COMPOSITION.yaml [--profile NAME ...] [--set COMPONENT.PARAM=VALUE ...]
                       [--check [--no-device-check]] [--describe]
       exabot_executor --list [--all]
       exabot_executor --describe-class CLASS [--markdown]
       exabot_executor --help

Loads the components listed in COMPOSITION.yaml (shared libraries) into one process with one
DDS participant, runs their callbacks on executor threads and stops them in reverse order on
SIGINT/SIGTERM.

A parameter's value is, from lowest to highest precedence: the component's default, the profiles
(the file's `profiles: [...]`, then each --profile, in order), the composition's own
`parameters:`, --set. A relative file or folder path in the composition or a profile is relative
to that file's folder; in --set, to the working directory. Devices are never resolved.

options:
  --profile NAME     apply one more profile: a name is COMPOSITION's folder/profiles/NAME.yaml,
                     a path (with '/' or .yaml) is relative to the working directory
  --set C.P=V        override parameter P of component C (V is YAML: 10, 0.5, true, [1, 2], text)
  --check            load and validate the composition and every parameter, check that input
                     files and folders, output folders and devices exist; start nothing, exit
  --no-device-check  with --check: do not check devices (a machine without the robot's hardware)
  --describe         print every component's declared parameters (type, value, default, range, unit)
  --list             list the component classes found on the search path (--all: also the
                     classes of tests, benchmarks and experiments)
  --describe-class CLASS
                     construct one CLASS component with default parameters and print its
                     declarations (--markdown: the README parameter table block)
  --help             this text

environment:
  ROS_DOMAIN_ID          DDS domain (overrides the file's 'domain'), as in ROS 2
  EXABOT_COMPONENT_PATH  ':'-separated folders searched first for component libraries
  EXABOT_LOG_LEVEL       debug | info | warn | error
  ROS_LOCALHOST_ONLY     1: keep DDS traffic on the loopback interface, as in ROS 2

exit status: 0 on a clean shutdown, 1 on a composition, parameter, path or load error, 2 on bad usage.)";

void describe(const exabot::Executor& ex) {
  for (const auto& [name, decls] : ex.parameters()) {
    std::cout << "component " << name << "\n" << exabot::config::describe_text(decls);
  }
}

int list(bool all) {
  const exabot::ComponentListing found = exabot::list_available_components();
  std::size_t testing = 0;
  std::cout << "component classes (library: class):\n";
  for (const auto& c : found.classes) {
    if (c.testing) ++testing;
    else std::cout << "  " << c.library << ": " << c.class_name << "\n";
  }
  if (all) {
    std::cout << "classes of tests, benchmarks and experiments (library: class):\n";
    for (const auto& c : found.classes) {
      if (c.testing) std::cout << "  " << c.library << ": " << c.class_name << "\n";
    }
  } else if (testing > 0) {
    std::cout << "(" << testing << " classes of tests, benchmarks and experiments not shown: --list --all)\n";
  }
  for (const auto& e : found.load_errors) std::cerr << "exabot_executor: warning: " << e << "\n";
  return 0;
}

int describe_class(const std::string& class_name, bool markdown) {
  const auto decls = exabot::describe_class(class_name);
  if (markdown) {
    std::cout << "<!-- parameters: " << class_name << " -->\n"
              << exabot::config::markdown_table(decls) << "<!-- /parameters -->\n";
  } else {
    std::cout << "class " << class_name << "\n" << exabot::config::describe_text(decls);
  }
  return 0;
}

int usage(const std::string& message) {
  std::cerr << "exabot_executor: " << message << " (see --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string file, describe_class_name;
  std::vector<std::string> sets, profiles;
  bool check = false, device_check = true, list_classes = false, all = false, show = false, markdown = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&](std::string& out) {  // the flag's argument
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    } else if (a == "--set") {
      if (!value(v)) return usage("--set needs COMPONENT.PARAM=VALUE");
      sets.push_back(v);
    } else if (a.rfind("--set=", 0) == 0) {
      sets.push_back(a.substr(6));
    } else if (a == "--profile") {
      if (!value(v) || v.empty()) return usage("--profile needs a profile name or path");
      profiles.push_back(v);
    } else if (a.rfind("--profile=", 0) == 0) {
      profiles.push_back(a.substr(10));
    } else if (a == "--describe-class") {
      if (!value(v) || v.empty()) return usage("--describe-class needs a class name");
      describe_class_name = v;
    } else if (a == "--check") {
      check = true;
    } else if (a == "--no-device-check") {
      device_check = false;
    } else if (a == "--describe") {
      show = true;
    } else if (a == "--list") {
      list_classes = true;
    } else if (a == "--all") {
      all = true;
    } else if (a == "--markdown") {
      markdown = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage("unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usage("more than one composition file given ('" + file + "', '" + a + "')");
    }
  }
  if (list_classes && !describe_class_name.empty()) return usage("--list and --describe-class exclude each other");
  if ((list_classes || !describe_class_name.empty()) && !file.empty()) {
    return usage(std::string(list_classes ? "--list" : "--describe-class") + " takes no composition file");
  }
  if (all && !list_classes) return usage("--all needs --list");
  if (markdown && describe_class_name.empty()) return usage("--markdown needs --describe-class");
  if (!device_check && !check) return usage("--no-device-check needs --check");
  if (list_classes) return list(all);
  try {
    if (!describe_class_name.empty()) return describe_class(describe_class_name, markdown);
  } catch (const std::exception& e) {
    std::cerr << "exabot_executor: " << e.what() << "\n";
    return 1;
  }
  if (file.empty()) return usage("no composition file given");
  exabot::Executor::install_signal_handlers();
  try {
    exabot::CompositionSpec spec = exabot::load_composition_file(file);
    std::error_code ec;
    const std::string cwd = std::filesystem::current_path(ec).string();
    for (const auto& p : profiles) exabot::apply_profile(spec, exabot::profile_file(p, spec.base_dir, cwd));
    for (const auto& s : sets) exabot::apply_set_override(spec, s);
    if (check) spec.options.announce_ros_graph = false;
    exabot::Executor executor(std::move(spec));
    executor.load();
    if (show) describe(executor);
    if (check) {
      const auto problems = exabot::check_paths(executor.parameters(), device_check);
      for (const auto& p : problems) std::cerr << "exabot_executor: " << p.text() << "\n";
      if (!problems.empty()) return 1;
      std::cout << file << ": OK (" << executor.spec().components.size() << " components)\n";
      return 0;
    }
    executor.start();
    int code = executor.spin();
    executor.shutdown();
    // A failure reported while stopping (e.g. a save at shutdown) still fails the run.
    return code == 0 && executor.failed() ? 1 : code;
  } catch (const std::exception& e) {
    std::cerr << "exabot_executor: " << e.what() << "\n";
    return 1;
  }
}
