#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>

#include "exabot/executor/executor.hpp"
#include "runtime.hpp"

namespace exabot {

namespace fs = std::filesystem;

namespace {

void check_keys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where,
                const std::string& source) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    std::string key = it->first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw CompositionError(source + ": " + where, "unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

template <class T>
T get_scalar(const YAML::Node& node, const std::string& key, const std::string& where, const std::string& source,
             const char* type_name) {
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    std::string text = node[key].IsScalar() ? node[key].Scalar() : "<not a scalar>";
    throw CompositionError(source + ": " + where + "." + key, std::string("expected ") + type_name + ", got '" + text + "'");
  }
}

std::string string_key(const YAML::Node& n, const std::string& key, const std::string& where, const std::string& src) {
  if (!n[key].IsScalar()) throw CompositionError(src + ": " + where + "." + key, "expected a string");
  return n[key].Scalar();
}

}  // namespace

namespace detail {
std::string param_origin_text(const YAML::Node& value) { return value.IsScalar() ? value.Scalar() : YAML::Dump(value); }
}  // namespace detail

CompositionSpec parse_composition(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw CompositionError(source, std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) throw CompositionError(source, "the top level must be a map with a 'components' list");
  check_keys(root, {"name", "domain", "threads", "transport", "use_sim_time", "discovery_server",
                    "announce_ros_graph", "profiles", "components"},
             "top level", source);
  CompositionSpec spec;
  spec.source = source;
  spec.base_dir = base_dir;
  auto& o = spec.options;
  if (root["name"]) o.name = string_key(root, "name", "top level", source);
  if (root["domain"]) o.domain_id = get_scalar<int>(root, "domain", "top level", source, "int");
  if (o.domain_id < 0 || o.domain_id > 232) throw CompositionError(source + ": domain", "must be in [0, 232]");
  if (root["threads"]) o.threads = get_scalar<int>(root, "threads", "top level", source, "int");
  if (o.threads < 1 || o.threads > 64) throw CompositionError(source + ": threads", "must be in [1, 64]");
  if (root["transport"]) o.transport = string_key(root, "transport", "top level", source);
  static const std::set<std::string> transports{"camera", "default", "udp", "shm"};
  if (transports.count(o.transport) == 0)
    throw CompositionError(source + ": transport", "unknown profile '" + o.transport + "' (camera, default, udp, shm)");
  if (root["use_sim_time"]) o.use_sim_time = get_scalar<bool>(root, "use_sim_time", "top level", source, "bool");
  if (root["announce_ros_graph"])
    o.announce_ros_graph = get_scalar<bool>(root, "announce_ros_graph", "top level", source, "bool");
  if (root["discovery_server"]) o.discovery_server = string_key(root, "discovery_server", "top level", source);
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0') {
    try {
      o.domain_id = std::stoi(env);
    } catch (const std::exception&) {
      throw CompositionError("ROS_DOMAIN_ID", std::string("expected an int, got '") + env + "'");
    }
  }

  const YAML::Node comps = root["components"];
  if (!comps || !comps.IsSequence()) throw CompositionError(source + ": components", "expected a list of components");
  std::set<std::string> names;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const YAML::Node c = comps[i];
    std::string where = "components[" + std::to_string(i) + "]";
    if (!c.IsMap()) throw CompositionError(source + ": " + where, "expected a map");
    ComponentSpec cs;
    if (!c["name"]) throw CompositionError(source + ": " + where, "missing key 'name'");
    cs.name = string_key(c, "name", where, source);
    where = "component '" + cs.name + "'";
    check_keys(c, {"name", "namespace", "plugin", "parameters", "remappings", "qos"}, where, source);
    if (cs.name.empty() || cs.name.find_first_of("/~. ") != std::string::npos)
      throw CompositionError(source + ": " + where, "name must be non-empty without '/', '~', '.' or spaces");
    if (!names.insert(cs.name).second) throw CompositionError(source + ": " + where, "duplicate component name");
    if (c["namespace"]) cs.ns = string_key(c, "namespace", where, source);
    if (cs.ns.empty() || cs.ns[0] != '/') cs.ns = "/" + cs.ns;
    const YAML::Node p = c["plugin"];
    if (!p || !p.IsMap()) throw CompositionError(source + ": " + where + ".plugin", "expected {library: ..., class: ...}");
    check_keys(p, {"library", "class"}, where + ".plugin", source);
    if (!p["library"] || !p["class"]) throw CompositionError(source + ": " + where + ".plugin", "needs 'library' and 'class'");
    cs.library = string_key(p, "library", where + ".plugin", source);
    cs.class_name = string_key(p, "class", where + ".plugin", source);
    if (c["parameters"]) {
      if (!c["parameters"].IsMap()) throw CompositionError(source + ": " + where + ".parameters", "expected a map");
      cs.parameters = YAML::Clone(c["parameters"]);
      for (auto it = cs.parameters.begin(); it != cs.parameters.end(); ++it) {
        cs.origins[it->first.as<std::string>()] = ParamOrigin{source, base_dir, detail::param_origin_text(it->second), false};
      }
    } else {
      cs.parameters = YAML::Node(YAML::NodeType::Map);
    }
    if (c["remappings"]) {
      if (!c["remappings"].IsMap()) throw CompositionError(source + ": " + where + ".remappings", "expected a map from: to");
      for (auto it = c["remappings"].begin(); it != c["remappings"].end(); ++it) {
        std::string from = it->first.as<std::string>();
        if (!it->second.IsScalar()) throw CompositionError(source + ": " + where + ".remappings." + from, "expected a topic name");
        std::string to = it->second.Scalar();
        detail::validate_topic_name(from, source + ": " + where + ".remappings");
        detail::validate_topic_name(to, source + ": " + where + ".remappings." + from);
        cs.remappings[from] = to;
      }
    }
    if (c["qos"]) {
      if (!c["qos"].IsMap()) throw CompositionError(source + ": " + where + ".qos", "expected a map topic: {...}");
      for (auto it = c["qos"].begin(); it != c["qos"].end(); ++it) {
        std::string topic = it->first.as<std::string>();
        detail::validate_topic_name(topic, source + ": " + where + ".qos");
        if (!it->second.IsMap()) throw CompositionError(source + ": " + where + ".qos." + topic, "expected a map");
        check_keys(it->second, {"preset", "reliability", "durability", "depth"}, where + ".qos." + topic, source);
        cs.qos[topic] = YAML::Clone(it->second);
      }
    }
    spec.components.push_back(std::move(cs));
  }

  if (const YAML::Node profiles = root["profiles"]) {
    if (!profiles.IsSequence()) throw CompositionError(source + ": profiles", "expected a list of profile names or paths");
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      const std::string where = source + ": profiles[" + std::to_string(i) + "]";
      if (!profiles[i].IsScalar() || profiles[i].Scalar().empty()) {
        throw CompositionError(where, "expected a profile name or path");
      }
      const std::string name = profiles[i].Scalar();
      try {
        apply_profile(spec, profile_file(name, base_dir, base_dir));
      } catch (const CompositionError& e) {
        throw CompositionError(where + " '" + name + "'", e.what());
      }
    }
  }
  return spec;
}

CompositionSpec load_composition_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CompositionError(path, "cannot open the composition file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_composition(ss.str(), path, fs::absolute(fs::path(path)).lexically_normal().parent_path().string());
}

std::string profile_file(const std::string& name_or_path, const std::string& composition_dir,
                         const std::string& path_dir) {
  const auto ends_with = [&](const std::string& tail) {
    return name_or_path.size() >= tail.size() && name_or_path.compare(name_or_path.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (name_or_path.find('/') == std::string::npos && !ends_with(".yaml") && !ends_with(".yml")) {
    return (fs::path(composition_dir) / "profiles" / (name_or_path + ".yaml")).lexically_normal().string();
  }
  fs::path p(name_or_path);
  if (p.is_relative()) p = fs::path(path_dir) / p;
  return p.lexically_normal().string();
}

void apply_profile(CompositionSpec& spec, const std::string& file) {
  std::ifstream in(file);
  if (!in) throw CompositionError(file, "cannot open the profile file");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::ParserException& e) {
    throw CompositionError(file, std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsNull() && !root.IsMap()) {
    throw CompositionError(file, "expected a map from component name to its parameters");
  }
  const std::string dir = fs::absolute(fs::path(file)).lexically_normal().parent_path().string();
  std::vector<std::string> missing;
  std::size_t matched = 0;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string comp = it->first.as<std::string>();
    const YAML::Node params = it->second;
    if (!params.IsMap() && !params.IsNull()) {
      throw CompositionError(file + ": " + comp, "expected a map of parameters");
    }
    auto c = std::find_if(spec.components.begin(), spec.components.end(), [&](const auto& x) { return x.name == comp; });
    if (c == spec.components.end()) {
      missing.push_back(comp);
      continue;
    }
    ++matched;
    for (auto p = params.begin(); p != params.end(); ++p) {
      const std::string key = p->first.as<std::string>();
      const YAML::Node& given = c->parameters;  // const: operator[] must not add the key
      const auto origin = c->origins.find(key);
      // The composition's own values and --set win; a later profile wins over an earlier one.
      if (given[key] && (origin == c->origins.end() || !origin->second.profile)) continue;
      c->parameters[key] = YAML::Clone(p->second);
      c->origins[key] = ParamOrigin{file, dir, detail::param_origin_text(p->second), true};
    }
  }
  if (!missing.empty()) {
    std::string names;
    for (auto& x : spec.components) names += (names.empty() ? "" : ", ") + x.name;
    if (matched == 0) {
      throw CompositionError(file + ": " + missing.front(),
                             "no component of that name in " + spec.source + " (it has: " + names + ")");
    }
    for (const auto& m : missing) {
      spec.notes.push_back("profile " + file + ": no component '" + m + "' in " + spec.source +
                              "; its parameters are not used");
    }
  }
  spec.profiles.push_back(file);
}

void apply_set_override(CompositionSpec& spec, const std::string& assignment) {
  auto eq = assignment.find('=');
  auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw CompositionError("--set " + assignment, "expected COMPONENT.PARAM=VALUE");
  std::string comp = assignment.substr(0, dot);
  std::string key = assignment.substr(dot + 1, eq - dot - 1);
  std::string value = assignment.substr(eq + 1);
  if (key.empty()) throw CompositionError("--set " + assignment, "empty parameter name");
  for (auto& c : spec.components) {
    if (c.name != comp) continue;
    YAML::Node v;
    try {
      v = YAML::Load(value);
    } catch (const YAML::Exception&) {
      v = YAML::Node(value);
    }
    if (!v || v.IsNull()) v = YAML::Node(value);
    c.parameters[key] = v;
    std::error_code ec;
    c.origins[key] = ParamOrigin{"--set", fs::current_path(ec).string(), detail::param_origin_text(v), false};
    return;
  }
  std::string names;
  for (auto& c : spec.components) names += (names.empty() ? "" : ", ") + c.name;
  throw CompositionError("--set " + assignment, "no component named '" + comp + "' (composition has: " + names + ")");
}

std::vector<std::string> component_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("EXABOT_COMPONENT_PATH"); env != nullptr) {
    std::stringstream ss(env);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) dirs.push_back(d);
  }
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back((exe.parent_path().parent_path() / "lib").string());
    dirs.push_back((exe.parent_path() / "lib").string());
  }
#ifdef EXABOT_BUILD_LIB_DIR
  dirs.push_back(EXABOT_BUILD_LIB_DIR);
#endif
  return dirs;
}

namespace {

// Calls `on_library(file, library)` for every libexabot_*_component.so on the search path (the
// first of a file name wins), in search-path order and by name within a folder.
void for_each_component_library(const std::function<void(const fs::path&, const std::string&)>& on_library) {
  std::set<std::string> seen_files;
  for (const auto& dir : component_search_path()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (auto& e : fs::directory_iterator(dir, ec)) {
      std::string n = e.path().filename().string();
      if (n.rfind("libexabot_", 0) == 0 && n.size() > 13 && n.find("_component.so") != std::string::npos) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (auto& f : files) {
      if (!seen_files.insert(f.filename().string()).second) continue;
      std::string lib = f.filename().string();
      lib = lib.substr(3, lib.size() - 6);  // lib<name>.so -> <name>
      on_library(f, lib);
    }
  }
}

// "LandmarkNavigator" of "exabot::landmark_navigator::LandmarkNavigator" -> "landmark_navigator".
std::string component_name_of(const std::string& class_name) {
  const auto colon = class_name.rfind(':');
  const std::string base = colon == std::string::npos ? class_name : class_name.substr(colon + 1);
  std::string out;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(base[i]);
    if (std::isupper(ch) && i > 0) out += '_';
    out += static_cast<char>(std::tolower(ch));
  }
  return out.empty() ? "component" : out;
}

}  // namespace

ComponentListing list_available_components() {
  ComponentListing out;
  for_each_component_library([&](const fs::path& f, const std::string& lib) {
    auto before = detail::registered_components();
    if (dlopen(f.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      out.load_errors.push_back(f.filename().string() + ": cannot load (" + dlerror() + ")");
      return;
    }
    for (auto& c : detail::registered_components()) {
      if (std::find(before.begin(), before.end(), c) == before.end()) {
        out.classes.push_back(AvailableComponent{lib, c, detail::is_testing_component(c)});
      }
    }
  });
  return out;
}

std::vector<ParamDeclaration> describe_class(const std::string& class_name) {
  if (detail::find_component(class_name) == nullptr) {
    std::string errors;
    for_each_component_library([&](const fs::path& f, const std::string&) {
      if (detail::find_component(class_name) != nullptr) return;
      if (dlopen(f.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) errors += std::string("; ") + dlerror();
    });
    if (detail::find_component(class_name) == nullptr) {
      std::string searched;
      for (const auto& d : component_search_path()) searched += (searched.empty() ? "" : ", ") + d;
      throw LoadError("class '" + class_name + "'", "no component library on the search path registers it (searched: " +
                                                        searched + errors + "; set EXABOT_COMPONENT_PATH)");
    }
  }
  // A composition of this one component, loaded as --check loads one: constructed, not started.
  CompositionSpec spec = parse_composition("transport: default\nannounce_ros_graph: false\ncomponents: []\n",
                                           "--describe-class " + class_name);
  ComponentSpec c;
  c.name = component_name_of(class_name);
  c.library = "builtin";
  c.class_name = class_name;
  c.parameters = YAML::Node(YAML::NodeType::Map);
  spec.components.push_back(std::move(c));
  Executor executor(std::move(spec));
  executor.load();
  auto params = executor.parameters();
  return params.empty() ? std::vector<ParamDeclaration>{} : params.front().second;
}

std::string resolve_path_value(const std::string& value, PathRole role, const std::string& dir) {
  if (value.empty() || dir.empty() || role == PathRole::kNone || names_device(value, role)) return value;
  const fs::path p(value);
  if (p.is_absolute()) return value;
  return (fs::path(dir) / p).lexically_normal().string();
}

bool names_device(const std::string& value, PathRole role) {
  if (role == PathRole::kDevice) return true;
  if (role != PathRole::kInputOrDevice) return false;
  if (value.rfind("/dev/", 0) == 0) return true;
  return !value.empty() && std::all_of(value.begin(), value.end(), [](unsigned char ch) { return std::isdigit(ch); });
}

std::string PathProblem::text() const { return "component '" + component + "': parameter '" + key + "': " + reason; }

namespace {

// "" when `path` is what `role` asks for, else the reason (naming the path).
std::string path_problem(const std::string& path, PathRole role, bool check_devices) {
  std::error_code ec;
  const fs::path p(path);
  const bool exists = fs::exists(p, ec);
  const bool dir = exists && fs::is_directory(p, ec);
  const std::string q = "'" + path + "'";
  if (names_device(path, role)) {
    const bool index = path.rfind("/dev/", 0) != 0 && role == PathRole::kInputOrDevice;
    if (!check_devices || index) return "";
    return exists ? "" : "device " + q + " does not exist";
  }
  switch (role) {
    case PathRole::kInputDir:
      if (!exists) return "folder " + q + " does not exist";
      return dir ? "" : q + " is not a folder";
    case PathRole::kInputFile:
      if (!exists) return "file " + q + " does not exist";
      return dir ? q + " is a folder, not a file" : "";
    case PathRole::kInputOrDevice:
      return exists ? "" : q + " does not exist";
    case PathRole::kOutput: {
      const fs::path parent = fs::absolute(p, ec).parent_path();
      if (parent.empty()) return "";
      if (!fs::exists(parent, ec)) return "folder '" + parent.string() + "' of " + q + " does not exist";
      return fs::is_directory(parent, ec) ? "" : "'" + parent.string() + "' (the folder of " + q + ") is not a folder";
    }
    default:
      return "";
  }
}

}  // namespace

std::vector<PathProblem> check_paths(
    const std::vector<std::pair<std::string, std::vector<ParamDeclaration>>>& components, bool check_devices) {
  std::vector<PathProblem> out;
  for (const auto& [component, decls] : components) {
    for (const auto& d : decls) {
      if (d.info.path == PathRole::kNone) continue;
      std::vector<std::string> paths;
      if (auto* s = std::get_if<std::string>(&d.value)) paths.push_back(*s);
      if (auto* list = std::get_if<std::vector<std::string>>(&d.value)) paths = *list;
      for (const auto& path : paths) {
        if (path.empty()) continue;
        std::string why = path_problem(path, d.info.path, check_devices);
        if (!why.empty()) out.push_back(PathProblem{component, d.name, path, std::move(why)});
      }
    }
  }
  return out;
}

}  // namespace exabot
