// exabot_map: inspect, check, plan on and edit a topological map directory (maps/, issue 13).
// Verbs: info, validate, plan, add-path, rename, dot. Results go to stdout, errors to stderr as
// one line; exit 0 ok, 1 failed (a map that does not load, an unknown place, no route), 2 bad usage.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/cli/cli.hpp"
#include "exabot/executor/atomic_file.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/maps/route_planner.hpp"

namespace cli = exabot::cli;
namespace maps = exabot::maps;
namespace fs = std::filesystem;

namespace {

const char* kind_name(const maps::Edge& e) {
  return std::holds_alternative<maps::LandmarkSegment>(e.kind) ? "landmark_segment" : "path_following";
}

// The mission's name of the primitive that drives an edge (its /mission/active_primitive).
const char* primitive_of(const maps::Edge& e) {
  return std::holds_alternative<maps::LandmarkSegment>(e.kind) ? "landmark_navigator" : "path_follower";
}

// A place as the text output shows it: its name, or "#<id>" for an unnamed node.
std::string label(const maps::TopologicalMap& map, maps::NodeId id) {
  const std::string& name = map.node(id).name;
  return name.empty() ? "#" + std::to_string(id) : name;
}

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// A map with a path-following edge is a hybrid map: its places are addressed by name, so every
// node needs a unique non-empty one. Landmark-only maps (teach and replay) leave nodes unnamed.
bool is_hybrid(const maps::TopologicalMap& map) {
  for (const maps::Edge& e : map.edges()) {
    if (std::holds_alternative<maps::PathFollowingEdge>(e.kind)) return true;
  }
  return false;
}

// The problems `validate` refuses: duplicate names always, empty names in hybrid maps.
std::vector<std::string> refused_name_problems(const maps::TopologicalMap& map) {
  maps::NameProblems problems = maps::name_problems(map);
  if (!is_hybrid(map)) problems.unnamed.clear();
  return problems.messages();
}

std::string known_places(const maps::TopologicalMap& map) {
  std::string list;
  for (const maps::Node& n : map.nodes()) {
    if (!n.name.empty()) list += (list.empty() ? "" : ", ") + n.name;
  }
  return list.empty() ? "none has a name" : list;
}

// The node named `name`; throws (exit 1) naming the place and listing the known ones when
// there is none, or naming the nodes when several share the name.
maps::NodeId resolve_place(const maps::TopologicalMap& map, const std::string& name) {
  std::vector<maps::NodeId> ids;
  for (const maps::Node& n : map.nodes()) {
    if (n.name == name) ids.push_back(n.id);
  }
  if (ids.empty()) throw std::runtime_error("unknown place '" + name + "' (known places: " + known_places(map) + ")");
  if (ids.size() > 1) {
    std::string list;
    for (maps::NodeId id : ids) list += (list.empty() ? "" : ", ") + std::to_string(id);
    throw std::runtime_error("place '" + name + "' is ambiguous: nodes " + list + " share the name (rename one)");
  }
  return ids.front();
}

void require_name(const std::string& what, const std::string& name) {
  if (name.empty()) throw cli::UsageError(what + ": a place name must not be empty");
  if (name.find_first_of("\n\r") != std::string::npos) throw cli::UsageError(what + ": a place name is one line");
}

// Prints to stdout, or writes `json` atomically to the file (stdout for "-").
void emit(const std::string& text, const cli::OrderedJson& json, const std::string& json_path) {
  if (json_path == "-") {
    std::cout << cli::to_text(json);
    return;
  }
  std::cout << text;
  if (!json_path.empty()) cli::write_json(json_path, json);
}

std::uintmax_t directory_bytes(const fs::path& dir) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) total += entry.file_size();
  }
  return total;
}

// ---- info ----------------------------------------------------------------------------------

int cmd_info(const std::string& dir, const std::string& json_path) {
  const maps::TopologicalMap map = maps::load_map(dir);
  const maps::MapIndexSummary summary = maps::read_index_summary(dir);
  const auto& types = map.descriptor_types();
  std::ostringstream text;
  cli::OrderedJson js;
  js["dir"] = dir;
  js["format_version"] = summary.format_version;
  js["generation"] = summary.generation;
  js["descriptor_types"] = types;
  text << "map " << dir << ": format version " << summary.format_version << ", generation " << summary.generation
       << ", descriptor channels:";
  for (const std::string& t : types) text << " " << t;
  text << "\nnodes (" << map.nodes().size() << "):\n";
  js["nodes"] = cli::OrderedJson::array();
  for (const maps::Node& n : map.nodes()) {
    text << "  " << n.id << "  " << (n.name.empty() ? "(unnamed)" : n.name) << "\n";
    js["nodes"].push_back({{"id", n.id}, {"name", n.name}});
  }
  text << "edges (" << map.edges().size() << "):\n";
  js["edges"] = cli::OrderedJson::array();
  std::vector<std::size_t> landmarks_per_channel(types.size(), 0);
  double path_length_m = 0.0;
  double landmark_length_m = 0.0;
  for (const maps::Edge& e : map.edges()) {
    cli::OrderedJson je;
    je["id"] = e.id;
    je["from"] = e.from;
    je["to"] = e.to;
    je["from_name"] = map.node(e.from).name;
    je["to_name"] = map.node(e.to).name;
    je["kind"] = kind_name(e);
    je["length_m"] = maps::edge_length_m(e);
    text << "  " << e.id << "  " << label(map, e.from) << " -> " << label(map, e.to) << "  " << kind_name(e) << "  "
         << number(maps::edge_length_m(e)) << " m";
    std::uintmax_t bytes = 0;
    cli::OrderedJson files = cli::OrderedJson::array();
    if (const auto found = summary.landmark_files.find(e.id); found != summary.landmark_files.end()) {
      for (const std::string& f : found->second) {
        bytes += fs::file_size(fs::path(dir) / f);
        files.push_back(f);
      }
    }
    if (const auto* segment = std::get_if<maps::LandmarkSegment>(&e.kind)) {
      landmark_length_m += segment->length_m;
      je["azimuth_rad"] = segment->azimuth_rad;
      cli::OrderedJson per_channel = cli::OrderedJson::object();
      text << "  landmarks";
      for (std::size_t c = 0; c < types.size(); ++c) {
        const std::size_t n = c == 0 ? segment->landmarks.size() : segment->extra_channels[c - 1].size();
        landmarks_per_channel[c] += n;
        per_channel[types[c]] = n;
        text << (c == 0 ? " " : ", ") << types[c] << ": " << n;
      }
      je["landmarks"] = per_channel;
    } else {
      const auto& path = std::get<maps::PathFollowingEdge>(e.kind);
      path_length_m += path.length_m;
      je["parameters"] = path.parameters;
      je["appearance_elements"] = path.appearance.size();
      je["end_azimuth_rad"] = path.end_azimuth_rad ? cli::OrderedJson(*path.end_azimuth_rad) : cli::OrderedJson();
      text << "  appearance: " << path.appearance.size() << " elements";
      if (path.end_azimuth_rad) text << ", end azimuth " << number(*path.end_azimuth_rad) << " rad";
      for (const auto& [key, value] : path.parameters) text << ", " << key << " " << number(value);
    }
    je["files"] = files;
    je["bytes"] = bytes;
    text << "  " << bytes << " bytes\n";
    js["edges"].push_back(je);
  }
  std::size_t landmarks = 0;
  cli::OrderedJson per_channel = cli::OrderedJson::object();
  for (std::size_t c = 0; c < types.size(); ++c) {
    landmarks += landmarks_per_channel[c];
    per_channel[types[c]] = landmarks_per_channel[c];
  }
  const std::uintmax_t all_bytes = directory_bytes(dir);
  const std::uintmax_t index_bytes = fs::file_size(fs::path(dir) / maps::kIndexFileName);
  text << "totals: " << all_bytes << " bytes in the directory (index " << index_bytes << "), " << landmarks
       << " landmarks, path edges " << number(path_length_m) << " m, landmark segments " << number(landmark_length_m)
       << " m\n";
  js["totals"] = {{"directory_bytes", all_bytes},      {"index_bytes", index_bytes},
                  {"nodes", map.nodes().size()},       {"edges", map.edges().size()},
                  {"landmarks", landmarks},            {"landmarks_per_channel", per_channel},
                  {"path_length_m", path_length_m},    {"landmark_length_m", landmark_length_m}};
  emit(text.str(), js, json_path);
  return cli::kExitOk;
}

// ---- validate ------------------------------------------------------------------------------

int cmd_validate(const std::string& dir) {
  const maps::TopologicalMap map = maps::load_map(dir);  // MapStorageError: "<file>[, record N]: reason"
  const std::vector<std::string> problems = refused_name_problems(map);
  if (!problems.empty()) {
    std::string reason;
    for (const std::string& p : problems) reason += (reason.empty() ? "" : "; ") + p;
    throw maps::MapFormatError(fs::path(dir) / maps::kIndexFileName, -1, "place names: " + reason);
  }
  std::cout << dir << ": valid (format version " << maps::read_index_summary(dir).format_version << ", "
            << map.nodes().size() << " nodes, " << map.edges().size() << " edges"
            << (is_hybrid(map) ? ", hybrid" : ", landmark segments only") << ")\n";
  return cli::kExitOk;
}

// ---- plan ----------------------------------------------------------------------------------

int cmd_plan(const std::string& dir, const std::string& from_name, const std::string& to_name,
             const std::string& json_path) {
  require_name("FROM", from_name);
  require_name("TO", to_name);
  const maps::TopologicalMap map = maps::load_map(dir);
  const maps::NodeId from = resolve_place(map, from_name);
  const maps::NodeId to = resolve_place(map, to_name);
  const auto route = maps::plan_route(map, from, to);
  if (!route) throw std::runtime_error("no route from " + from_name + " to " + to_name);
  std::ostringstream text;
  text << "route from " << from_name << " to " << to_name << ": " << number(route->length_m) << " m, "
       << route->edges.size() << " edges\n";
  cli::OrderedJson js;
  js["from"] = from_name;
  js["to"] = to_name;
  js["length_m"] = route->length_m;
  js["edges"] = cli::OrderedJson::array();
  js["places"] = cli::OrderedJson::array();
  js["primitives"] = cli::OrderedJson::array();
  for (std::size_t i = 0; i < route->edges.size(); ++i) {
    const maps::Edge& e = map.edge(route->edges[i]);
    text << "  " << i + 1 << ". edge " << e.id << "  " << label(map, e.from) << " -> " << label(map, e.to) << "  "
         << kind_name(e) << "  " << number(maps::edge_length_m(e)) << " m  (" << primitive_of(e) << ")\n";
    js["edges"].push_back({{"id", e.id},
                           {"from", map.node(e.from).name},
                           {"to", map.node(e.to).name},
                           {"kind", kind_name(e)},
                           {"length_m", maps::edge_length_m(e)},
                           {"primitive", primitive_of(e)}});
    js["primitives"].push_back(primitive_of(e));
  }
  text << "places:";
  for (maps::NodeId id : route->nodes) {
    text << " " << label(map, id);
    js["places"].push_back(map.node(id).name);
  }
  text << "\n";
  emit(text.str(), js, json_path);
  return cli::kExitOk;
}

// ---- add-path, rename ----------------------------------------------------------------------

int cmd_add_path(const std::string& dir, const std::string& from_name, const std::string& to_name, double length_m) {
  require_name("FROM", from_name);
  require_name("TO", to_name);
  if (!(length_m > 0.0)) throw cli::UsageError("--length-m: " + number(length_m) + " is not > 0");
  maps::TopologicalMap map = maps::load_map(dir);
  const maps::NodeId from = resolve_place(map, from_name);
  const bool new_place = !maps::find_node(map, to_name).has_value();
  const maps::NodeId to = new_place ? map.add_node(to_name) : resolve_place(map, to_name);
  const maps::EdgeId id = map.add_edge(from, to, maps::PathFollowingEdge{length_m, {}});
  maps::save_map(map, dir);
  std::cout << "added edge " << id << ": " << from_name << " -> " << to_name << " (path_following, " << number(length_m)
            << " m)" << (new_place ? "; " + to_name + " is a new place (node " + std::to_string(to) + ")" : "") << "\n";
  return cli::kExitOk;
}

int cmd_rename(const std::string& dir, const std::string& old_name, const std::string& new_name) {
  require_name("OLD", old_name);
  require_name("NEW", new_name);
  maps::TopologicalMap map = maps::load_map(dir);
  const maps::NodeId id = resolve_place(map, old_name);
  if (const auto taken = maps::find_node(map, new_name)) {
    throw std::runtime_error("place '" + new_name + "' exists already (node " + std::to_string(*taken) + ")");
  }
  map.set_node_name(id, new_name);
  maps::save_map(map, dir);
  std::cout << "renamed place '" << old_name << "' (node " << id << ") to '" << new_name << "'\n";
  return cli::kExitOk;
}

// ---- dot -----------------------------------------------------------------------------------

// Text inside a DOT quoted string: '"' and '\' escaped (a name is one line).
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

int cmd_dot(const std::string& dir, const std::string& out_path) {
  const maps::TopologicalMap map = maps::load_map(dir);
  std::ostringstream dot;
  dot << "// exabot_map: landmark segments solid, path-following edges dashed\n";
  dot << "digraph exabot_map {\n  rankdir=LR;\n  node [shape=ellipse];\n";
  for (const maps::Node& n : map.nodes()) {
    dot << "  n" << n.id << " [label=\"" << escaped(label(map, n.id)) << "\"];\n";
  }
  for (const maps::Edge& e : map.edges()) {
    const bool segment = std::holds_alternative<maps::LandmarkSegment>(e.kind);
    // "\n" inside a DOT string is Graphviz's centred line break.
    dot << "  n" << e.from << " -> n" << e.to << " [label=\"" << kind_name(e) << "\\n"
        << number(maps::edge_length_m(e)) << " m\", style=" << (segment ? "solid" : "dashed") << "];\n";
  }
  dot << "}\n";
  if (out_path.empty()) {
    std::cout << dot.str();
  } else {
    exabot::write_file_atomically(out_path, dot.str());
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_map", "inspect, check, plan on and edit a topological map directory (map.yaml + .lmk files)");
  auto& root = app.root();
  root.require_subcommand(0, 1);
  std::string dir, from, to, json, out;
  double length_m = 0.0;

  auto* info = root.add_subcommand("info", "nodes, edges (kind, length, landmarks per channel, bytes on disk), totals");
  info->add_option("DIR", dir, "map directory")->required();
  cli::add_json_flag(*info, json, "write the summary as JSON to FILE (atomically; - = stdout instead of the text)");

  auto* validate = root.add_subcommand(
      "validate",
      "every check of the loader (checksums, sizes, fields, records, graph) and the place names (unique; non-empty in "
      "maps with path edges); exit 1 with one line naming the file, the record and the reason");
  validate->add_option("DIR", dir, "map directory")->required();

  auto* plan = root.add_subcommand("plan", "the shortest route between two places (by name): edges, places, primitives");
  plan->add_option("DIR", dir, "map directory")->required();
  plan->add_option("FROM", from, "start place")->required();
  plan->add_option("TO", to, "goal place")->required();
  cli::add_json_flag(*plan, json, "write the route as JSON to FILE (atomically; - = stdout instead of the text)");

  auto* add_path = root.add_subcommand(
      "add-path", "adds a path-following edge FROM -> TO (TO is created when no place has that name); saves atomically");
  add_path->add_option("DIR", dir, "map directory")->required();
  add_path->add_option("FROM", from, "an existing place")->required();
  add_path->add_option("TO", to, "an existing or a new place")->required();
  cli::add_number(*add_path, "--length-m", length_m, "M", "odometric length of the path, m (> 0)")->required();

  auto* rename = root.add_subcommand("rename", "renames a place (NEW must not name another place); saves atomically");
  rename->add_option("DIR", dir, "map directory")->required();
  rename->add_option("OLD", from, "the place's name")->required();
  rename->add_option("NEW", to, "its new name")->required();

  auto* dot = root.add_subcommand(
      "dot", "the graph as Graphviz DOT: places by name, edges labelled with kind and length (landmark segments "
             "solid, path edges dashed)");
  dot->add_option("DIR", dir, "map directory")->required();
  dot->add_option("-o,--out", out, "write to FILE (atomically) instead of stdout")->type_name("FILE");

  app.footer("`exabot_map VERB --help` lists a verb's arguments. Unnamed places show as #<node id>.\n"
             "Exit status: 0 ok, 1 failed (the map does not load or is invalid, unknown place, no route), 2 bad usage.");
  return app.run(argc, argv, [&]() -> int {
    if (info->parsed()) return cmd_info(dir, json);
    if (validate->parsed()) return cmd_validate(dir);
    if (plan->parsed()) return cmd_plan(dir, from, to, json);
    if (add_path->parsed()) return cmd_add_path(dir, from, to, length_m);
    if (rename->parsed()) return cmd_rename(dir, from, to);
    if (dot->parsed()) return cmd_dot(dir, out);
    throw cli::UsageError("name a verb: info, validate, plan, add-path, rename or dot");
  });
}
