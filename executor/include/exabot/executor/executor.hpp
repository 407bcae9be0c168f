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

// Where a given parameter value came from, so that a relative path in it resolves against the
// folder of the file that says it (the composition or a profile) or, for `--set`, against the
// working directory.
struct ParamOrigin {
  std::string source;    // the composition file, the profile file, or "--set"
  std::string dir;       // absolute folder a relative path resolves against ("": left as given)
  std::string text;      // the value as given there; the origin holds only while the value is this
  bool profile = false;  // from a profile: the composition's own parameters and --set win over it
};

struct ComponentSpec {
  std::string name;
  std::string ns = "/";
  // "exabot_image_source_component" -> libexabot_image_source_component.so, a path, or
  // "builtin" for a class linked into the running program (tests, tools).
  std::string library;
  std::string class_name;  // as registered, e.g. "exabot::image_source::ImageSource"
  YAML::Node parameters;   // map; values checked against the declarations at load
  // key -> where its value came from. Code that replaces a value in `parameters` need not update
  // it: an origin whose text no longer matches the value is ignored (the value is taken as
  // given, i.e. a relative path is relative to the working directory).
  std::map<std::string, ParamOrigin> origins;
  std::map<std::string, std::string> remappings;
  std::map<std::string, YAML::Node> qos;  // topic -> {preset, reliability, durability, depth}
};

struct CompositionSpec {
  std::string source;    // file name, for messages
  std::string base_dir;  // absolute folder of the file: relative library, profile and path values resolve from here
  RuntimeOptions options;
  std::vector<ComponentSpec> components;
  std::vector<std::string> profiles;  // profile files applied, in order
  // Said once at load, at info level: e.g. a profile section for a component not here (normal
  // for a profile shared by the teach and the replay composition, a typo otherwise).
  std::vector<std::string> notes;
};

// Parses a composition; throws CompositionError naming the file, the key and the reason.
// `base_dir`: the folder relative paths in it resolve against ("" = the working directory); the
// profiles it lists (top-level `profiles: [NAME or PATH, ...]`) are applied from there.
CompositionSpec parse_composition(const std::string& yaml_text, const std::string& source,
                                  const std::string& base_dir = "");
// Reads and parses a composition file; `base_dir` is the file's folder.
CompositionSpec load_composition_file(const std::string& path);
// Applies "COMPONENT.PARAM=VALUE" (VALUE parsed as YAML: 10, 0.5, true, [1, 2], text); it wins
// over the composition and its profiles; a relative path in it is relative to the working
// directory.
void apply_set_override(CompositionSpec& spec, const std::string& assignment);

// The profile file `name_or_path` names: a name ("seasonal") is `<composition_dir>/profiles/
// <name>.yaml`; a path (with '/' or ending in .yaml) is relative to `path_dir` (in a
// composition: its folder; on the command line: the working directory).
std::string profile_file(const std::string& name_or_path, const std::string& composition_dir,
                         const std::string& path_dir);
// Applies a profile file: a map from component name to a map of parameters. Its values win over
// the components' defaults and earlier profiles, never over the composition's own parameters or
// --set. A profile section naming a component that the composition lacks is skipped with a note
// (spec.notes; one profile serves the teach and the replay composition, which have different
// components); a profile none of whose components is in the composition is an error. Throws CompositionError
// naming the profile file (and the component) otherwise: unreadable, malformed, not a map.
void apply_profile(CompositionSpec& spec, const std::string& file);

// The value of a path parameter with `role`, given in a file of folder `dir`: a relative file or
// folder path becomes `dir`/path; devices, absolute paths, "" and values with no folder ("") stay
// as they are.
std::string resolve_path_value(const std::string& value, PathRole role, const std::string& dir);
// True when `value` of a parameter with `role` names a device (kDevice, or kInputOrDevice with a
// value under /dev/ or a number).
bool names_device(const std::string& value, PathRole role);

// A path parameter whose value does not name what its role says (checked by `--check`).
struct PathProblem {
  std::string component, key, path, reason;
  // "component 'C': parameter 'K': <reason>", the reason naming the path.
  std::string text() const;
};
// Checks every declared path parameter: kInputDir an existing folder, kInputFile an existing
// file, kOutput an existing parent folder, kDevice (and device values of kInputOrDevice) an
// existing device when `check_devices`, kInputOrDevice paths existing. Empty values are not
// checked (the declaration says whether a value is required).
std::vector<PathProblem> check_paths(
    const std::vector<std::pair<std::string, std::vector<ParamDeclaration>>>& components, bool check_devices);

// Folders searched for component libraries: $EXABOT_COMPONENT_PATH (':'-separated), then the
// lib/ folder beside the running program's bin/ folder, then the build tree it was built in.
std::vector<std::string> component_search_path();

// A component class found on the search path.
struct AvailableComponent {
  std::string library;     // "exabot_image_source_component" (the file lib<library>.so)
  std::string class_name;  // as registered
  bool testing = false;    // registered with EXABOT_REGISTER_TESTING_COMPONENT (tests, benchmarks, experiments)
};
struct ComponentListing {
  std::vector<AvailableComponent> classes;  // in search-path order, libraries sorted by name
  std::vector<std::string> load_errors;     // "<file>: cannot load (<dlerror>)"
};
// Loads every libexabot_*_component.so found on the search path (the first of a file name wins).
ComponentListing list_available_components();

// Constructs one component of `class_name` with default parameters (its library loaded from the
// search path as list_available_components finds it, unless the class is already registered)
// and returns its declarations. Creates a DDS participant as `--check` does; starts nothing.
// Throws LoadError when no library registers the class, or the component's construction error.
std::vector<ParamDeclaration> describe_class(const std::string& class_name);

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
  // True once a component called Context::report_failure (also from stop(): valid after shutdown()).
  bool failed() const;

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
  bool failed_ = false;  // runtime_->failed() kept when shutdown() releases the runtime
};

}  // namespace exabot
