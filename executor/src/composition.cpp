#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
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

CompositionSpec parse_composition(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw CompositionError(source, std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) throw CompositionError(source, "the top level must be a map with a 'components' list");
  check_keys(root, {"name", "domain", "threads", "transport", "use_sim_time", "discovery_server",
                    "announce_ros_graph", "components"},
             "top level", source);
  CompositionSpec spec;
  spec.source = source;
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
  return spec;
}

CompositionSpec load_composition_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CompositionError(path, "cannot open the composition file");
  std::stringstream ss;
  ss << in.rdbuf();
  CompositionSpec spec = parse_composition(ss.str(), path);
  spec.base_dir = fs::absolute(fs::path(path)).parent_path().string();
  return spec;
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

std::vector<std::string> list_available_components() {
  std::vector<std::string> lines;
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
      auto before = detail::registered_components();
      if (dlopen(f.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
        lines.push_back(f.filename().string() + ": cannot load (" + dlerror() + ")");
        continue;
      }
      std::string lib = f.filename().string();
      lib = lib.substr(3, lib.size() - 6);  // lib<name>.so -> <name>
      for (auto& c : detail::registered_components())
        if (std::find(before.begin(), before.end(), c) == before.end()) lines.push_back(lib + ": " + c);
    }
  }
  return lines;
}

}  // namespace exabot
