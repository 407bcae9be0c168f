#pragma once
// Loading and running a composition: the YAML file, component libraries, one DDS participant,
// executor threads, clean shutdown in reverse load order. Used by exabot_executor, and by tests
// and tools that run a composition inside their own process.
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "exabot/executor/context.hpp"
#include "exabot/executor/runtime_options.hpp"

namespace exabot {

struct ComponentSpec {
  std::string name;
  std::string ns = "/";
  // "exabot_image_source_component" -> libexabot_image_source_component.so, a path, or
  // "builtin" for a class linked into the running program (tests, tools).
  std::string library;
  std::string class_name;  // as registered, e.g. "exabot::image_source::ImageSource"
  YAML::Node parameters;   // map; values checked against the declarations at load
  std::map<std::string, std::string> remappings;
  std::map<std::string, YAML::Node> qos;  // topic -> {preset, reliability, durability, depth}
};

struct CompositionSpec {
  std::string source;  // file name, for messages
  std::string base_dir;  // folder of the file (relative library paths resolve from here)
  RuntimeOptions options;
  std::vector<ComponentSpec> components;
};

// Parses a composition; throws CompositionError naming the file, the key and the reason.
CompositionSpec parse_composition(const std::string& yaml_text, const std::string& source);
CompositionSpec load_composition_file(const std::string& path);
// Applies "COMPONENT.PARAM=VALUE" (VALUE parsed as YAML: 10, 0.5, true, [1, 2], text).
void apply_set_override(CompositionSpec& spec, const std::string& assignment);

// Folders searched for component libraries: $EXABOT_COMPONENT_PATH (':'-separated), then the
// lib/ folder beside the running program's bin/ folder, then the build tree it was built in.
std::vector<std::string> component_search_path();
// Loads every libexabot_*_component.so found on the search path; returns "library: class" lines.
std::vector<std::string> list_available_components();

namespace detail {
class Runtime;
class ComponentNode;
}  // namespace detail

class Executor {
 public:
  explicit Executor(CompositionSpec spec);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Creates the participant, loads the libraries and constructs the components in order,
  // validating their parameters. Throws LoadError / ParameterError / CompositionError / ...
  void load();
  // Starts each component (start()), then the executor threads and timers.
  void start();
  // Blocks until SIGINT/SIGTERM (when install_signal_handlers was called) or a component's
  // request_shutdown; returns the exit code.
  int spin();
  // Stops callbacks, calls stop() in reverse load order, destroys components. Idempotent.
  void shutdown();
  void request_shutdown(const std::string& reason, int exit_code = 0);

  const CompositionSpec& spec() const { return spec_; }
  // Declared parameters per component, in load order (valid after load()).
  std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> parameters() const;
  // The component object, for in-process tests (nullptr if absent).
  Component* component(const std::string& name) const;

  // Routes SIGINT/SIGTERM to the executor currently spinning.
  static void install_signal_handlers();

 private:
  struct Loaded;
  CompositionSpec spec_;
  std::unique_ptr<detail::Runtime> runtime_;
  std::vector<std::unique_ptr<Loaded>> loaded_;
  bool started_ = false;
  bool shut_down_ = false;
};

}  // namespace exabot
