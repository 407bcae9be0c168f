// exabot_map run as a user runs it, on real map directories written by save_map in a temporary
// folder: each verb's output and exit status, a corrupted landmark file, unknown places, editing
// then planning, and the DOT graph.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "exabot/testkit/child_process.hpp"
#include "exabot/maps/landmark_file.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/maps/route_planner.hpp"

namespace exabot::maps {
namespace {
namespace fs = std::filesystem;

struct ToolRun {
  int status;
  std::string out, err;
};

ToolRun exabot_map(const std::vector<std::string>& args) {
  static int n = 0;
  const std::string base =
      (fs::temp_directory_path() / ("exabot_map_run_" + std::to_string(::getpid()) + "_" + std::to_string(n++))).string();
  std::vector<std::string> argv{EXABOT_MAP};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::ChildProcess child(argv, {.stdout_path = base + ".out", .stderr_path = base + ".err"});
  ToolRun r{child.wait(std::chrono::seconds(20)), child.out(), child.err()};
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t line_count(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

LandmarkSegment segment(double azimuth_rad, double length_m, std::size_t landmarks) {
  LandmarkSegment s;
  s.azimuth_rad = azimuth_rad;
  s.length_m = length_m;
  for (std::size_t i = 0; i < landmarks; ++i) {
    Landmark l;
    l.descriptor[i % kDescriptorBytes] = static_cast<std::uint8_t>(17 * i + 3);
    l.count = static_cast<std::uint32_t>(1 + i);
    l.first_position = {10.0F * static_cast<float>(i), 20.0F};
    l.last_position = {12.0F * static_cast<float>(i), 21.0F};
    l.first_distance_m = 0.1 * static_cast<double>(i);
    l.last_distance_m = 0.1 * static_cast<double>(i) + 0.05;
    s.landmarks.push_back(l);
  }
  return s;
}

// hall -> door (path 3 m) -> garden (landmarks 4 m): 7 m; hall -> yard (landmarks 2 m) -> garden
// (path 6 m): 8 m; garden -> hall (landmarks 1 m). Node 4 "shed" has no edges.
TopologicalMap hybrid_map() {
  TopologicalMap map;
  const NodeId hall = map.add_node("hall");
  const NodeId door = map.add_node("door");
  const NodeId yard = map.add_node("yard");
  const NodeId garden = map.add_node("garden");
  map.add_node("shed");
  PathGaussian g{900.0, {35.0, 90.0, 140.0}, {30.0, 1.0, 0.0, 1.0, 50.0, 2.0, 0.0, 2.0, 70.0}};
  map.add_edge(hall, door, PathFollowingEdge{3.0, {}, {g, g}, 0.75});
  map.add_edge(door, garden, segment(0.75, 4.0, 5));
  map.add_edge(hall, yard, segment(-1.0, 2.0, 3));
  map.add_edge(yard, garden, PathFollowingEdge{6.0, {{"max_speed_mps", 0.4}}});
  map.add_edge(garden, hall, segment(3.0, 1.0, 0));
  return map;
}

class ExabotMapTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("exabot_map_tool_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    map_ = dir_ / "map";
    save_map(hybrid_map(), map_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string map_dir() const { return map_.string(); }
  fs::path dir_, map_;
};

TEST_F(ExabotMapTool, GivenHelpOnTheToolOrAVerbThenItIsPrintedAndExitsZero) {
  const ToolRun top = exabot_map({"--help"});
  EXPECT_EQ(top.status, 0) << top.err;
  for (const char* verb : {"info", "validate", "plan", "add-path", "rename", "dot"}) {
    EXPECT_NE(top.out.find(verb), std::string::npos) << verb << " missing in\n" << top.out;
    const ToolRun help = exabot_map({verb, "--help"});
    EXPECT_EQ(help.status, 0) << verb << ": " << help.err;
    EXPECT_NE(help.out.find("DIR"), std::string::npos) << verb << ":\n" << help.out;
  }
  EXPECT_NE(exabot_map({"add-path", "--help"}).out.find("--length-m"), std::string::npos);
  const ToolRun none = exabot_map({});
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(line_count(none.err), 1U) << none.err;
  EXPECT_EQ(exabot_map({"teleport", map_dir()}).status, 2);
  EXPECT_EQ(exabot_map({"plan", map_dir(), "hall"}).status, 2) << "TO missing";
  EXPECT_EQ(exabot_map({"plan", map_dir(), "", "hall"}).status, 2) << "an empty place name";
}

TEST_F(ExabotMapTool, GivenAMapThenInfoListsNodesEdgesAndTotalsAsTextAndJson) {
  const ToolRun text = exabot_map({"info", map_dir()});
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* expected : {"format version 3", "nodes (5)", "edges (5)", "hall -> door  path_following  3 m",
                               "door -> garden  landmark_segment  4 m  landmarks star_brief32: 5",
                               "appearance: 2 elements, end azimuth 0.75 rad", "max_speed_mps 0.4"}) {
    EXPECT_NE(text.out.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << text.out;
  }
  const fs::path json_file = dir_ / "info.json";
  ASSERT_EQ(exabot_map({"info", map_dir(), "--json", json_file.string()}).status, 0);
  const auto js = nlohmann::json::parse(read_text(json_file));
  EXPECT_EQ(nlohmann::json::parse(exabot_map({"info", map_dir(), "--json", "-"}).out), js) << "-: the JSON on stdout";
  EXPECT_EQ(js["format_version"], 3);
  ASSERT_EQ(js["edges"].size(), 5U);
  std::uintmax_t directory_bytes = 0;
  std::uintmax_t landmark_file_bytes = 0;
  for (const auto& e : fs::directory_iterator(map_)) {
    directory_bytes += e.file_size();
    if (e.path().extension() == ".lmk") landmark_file_bytes += e.file_size();
  }
  std::uintmax_t edge_bytes = 0;
  for (const auto& e : js["edges"]) {
    edge_bytes += e["bytes"].get<std::uintmax_t>();
    for (const auto& f : e["files"]) EXPECT_EQ(fs::file_size(map_ / f.get<std::string>()), e["bytes"].get<std::uintmax_t>());
  }
  EXPECT_EQ(edge_bytes, landmark_file_bytes);
  const auto& door_garden = js["edges"][1];
  EXPECT_EQ(door_garden["kind"], "landmark_segment");
  EXPECT_EQ(door_garden["from_name"], "door");
  EXPECT_EQ(door_garden["landmarks"]["star_brief32"], 5);
  EXPECT_EQ(door_garden["bytes"], kLandmarkHeaderBytes + 5 * kLandmarkRecordBytes + kLandmarkTrailerBytes);
  EXPECT_EQ(js["edges"][0]["appearance_elements"], 2);
  EXPECT_EQ(js["edges"][0]["end_azimuth_rad"], 0.75);
  EXPECT_TRUE(js["edges"][3]["end_azimuth_rad"].is_null());
  const auto& totals = js["totals"];
  EXPECT_EQ(totals["directory_bytes"], directory_bytes);
  EXPECT_EQ(totals["index_bytes"], fs::file_size(map_ / kIndexFileName));
  EXPECT_EQ(totals["landmarks"], 8);
  EXPECT_EQ(totals["path_length_m"], 9.0);
  EXPECT_EQ(totals["landmark_length_m"], 7.0);
}

TEST_F(ExabotMapTool, GivenAValidMapThenValidateSaysSoElseOneLineNamesTheFileTheRecordAndTheReason) {
  const ToolRun ok = exabot_map({"validate", map_dir()});
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("valid"), std::string::npos) << ok.out;
  EXPECT_TRUE(ok.err.empty()) << ok.err;

  const std::vector<std::string> files = read_index_summary(map_).landmark_files.at(1);  // door -> garden
  const fs::path lmk = map_ / files.at(0);
  const std::string original = read_text(lmk);
  // A byte inside record 2's k, then a byte of the header.
  for (const auto& [offset, record] : std::vector<std::pair<std::size_t, long>>{
           {kLandmarkHeaderBytes + 2 * kLandmarkRecordBytes + 33, 2}, {9, -1}}) {
    std::string corrupted = original;
    corrupted[offset] = static_cast<char>(corrupted[offset] ^ 0x04);
    std::ofstream(lmk, std::ios::binary | std::ios::trunc) << corrupted;
    const ToolRun bad = exabot_map({"validate", map_dir()});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(line_count(bad.err), 1U) << bad.err;
    EXPECT_NE(bad.err.find(lmk.string()), std::string::npos) << bad.err;
    EXPECT_EQ(bad.err.find("record ") != std::string::npos, record >= 0) << bad.err;
    const std::string reason = record >= 0 ? ", record 2: record checksum mismatch" : ": header checksum mismatch";
    EXPECT_NE(bad.err.find(lmk.string() + reason), std::string::npos) << bad.err;
    EXPECT_TRUE(bad.out.empty()) << bad.out;
  }
  std::ofstream(lmk, std::ios::binary | std::ios::trunc) << original;
  EXPECT_EQ(exabot_map({"validate", map_dir()}).status, 0);
  EXPECT_EQ(exabot_map({"validate", (dir_ / "nowhere").string()}).status, 1);
}

TEST_F(ExabotMapTool, GivenDuplicateOrMissingNamesThenValidateRefusesHybridMapsButNotLandmarkOnlyOnes) {
  TopologicalMap map = hybrid_map();
  map.set_node_name(4, "door");
  map.add_node("");
  save_map(map, map_);
  const ToolRun bad = exabot_map({"validate", map_dir()});
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(line_count(bad.err), 1U) << bad.err;
  EXPECT_NE(bad.err.find((map_ / kIndexFileName).string()), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("name 'door' is used by nodes 1, 4"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("nodes without a name: 5"), std::string::npos) << bad.err;
  // A teach-and-replay map: a chain of segments from "start", the other nodes unnamed.
  TopologicalMap chain;
  chain.append_edge(segment(0.0, 1.0, 2));
  chain.append_edge(segment(0.5, 2.0, 2));
  fs::remove_all(map_);
  save_map(chain, map_);
  const ToolRun ok = exabot_map({"validate", map_dir()});
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST_F(ExabotMapTool, GivenTwoPlacesThenPlanPrintsTheShortestRouteOrNoRoute) {
  const ToolRun text = exabot_map({"plan", map_dir(), "hall", "garden"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("route from hall to garden: 7 m, 2 edges"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("places: hall door garden"), std::string::npos) << text.out;
  const auto js = nlohmann::json::parse(exabot_map({"plan", map_dir(), "hall", "garden", "--json", "-"}).out);
  EXPECT_EQ(js["length_m"], 7.0);
  EXPECT_EQ(js["places"], nlohmann::json::array({"hall", "door", "garden"}));
  EXPECT_EQ(js["primitives"], nlohmann::json::array({"path_follower", "landmark_navigator"}));
  ASSERT_EQ(js["edges"].size(), 2U);
  EXPECT_EQ(js["edges"][0]["id"], 0);
  EXPECT_EQ(js["edges"][1]["kind"], "landmark_segment");
  const ToolRun same = exabot_map({"plan", map_dir(), "door", "door"});
  EXPECT_EQ(same.status, 0);
  EXPECT_NE(same.out.find(": 0 m, 0 edges"), std::string::npos) << same.out;
  const ToolRun none = exabot_map({"plan", map_dir(), "hall", "shed"});
  EXPECT_EQ(none.status, 1);
  EXPECT_EQ(none.err, "exabot_map: no route from hall to shed\n");
}

TEST_F(ExabotMapTool, GivenAnUnknownPlaceThenExitOneNamingItAndTheKnownPlaces) {
  const std::string index_before = read_text(map_ / kIndexFileName);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", map_dir(), "hall", "pond"}, {"plan", map_dir(), "pond", "hall"},
        {"add-path", map_dir(), "pond", "hall", "--length-m", "2"}, {"rename", map_dir(), "pond", "lake"}}) {
    const ToolRun r = exabot_map(args);
    EXPECT_EQ(r.status, 1) << args[0];
    EXPECT_EQ(r.err, "exabot_map: unknown place 'pond' (known places: hall, door, yard, garden, shed)\n") << args[0];
  }
  EXPECT_EQ(read_text(map_ / kIndexFileName), index_before) << "nothing saved";
}

TEST_F(ExabotMapTool, GivenAnAddedPathEdgeThenPlanUsesItAndANewPlaceIsCreated) {
  const ToolRun added = exabot_map({"add-path", map_dir(), "hall", "garden", "--length-m", "5.5"});
  ASSERT_EQ(added.status, 0) << added.err;
  EXPECT_NE(added.out.find("added edge 5: hall -> garden"), std::string::npos) << added.out;
  const TopologicalMap loaded = load_map(map_);
  ASSERT_EQ(loaded.edges().size(), 6U);
  EXPECT_EQ(loaded.edge(5).kind, EdgeKind(PathFollowingEdge{5.5, {}}));
  const auto js = nlohmann::json::parse(exabot_map({"plan", map_dir(), "hall", "garden", "--json", "-"}).out);
  EXPECT_EQ(js["length_m"], 5.5);
  ASSERT_EQ(js["edges"].size(), 1U);
  EXPECT_EQ(js["edges"][0]["id"], 5);
  EXPECT_EQ(js["edges"][0]["primitive"], "path_follower");

  const ToolRun pond = exabot_map({"add-path", map_dir(), "garden", "pond", "--length-m", "2"});
  ASSERT_EQ(pond.status, 0) << pond.err;
  EXPECT_NE(pond.out.find("pond is a new place"), std::string::npos) << pond.out;
  const ToolRun to_pond = exabot_map({"plan", map_dir(), "hall", "pond"});
  EXPECT_NE(to_pond.out.find("7.5 m"), std::string::npos) << to_pond.out;
  EXPECT_EQ(exabot_map({"validate", map_dir()}).status, 0);

  // Bad lengths are usage errors; nothing is saved.
  const std::string index_before = read_text(map_ / kIndexFileName);
  for (const char* length : {"0", "-1", "nan", "far"}) {
    const ToolRun r = exabot_map({"add-path", map_dir(), "hall", "door", "--length-m", length});
    EXPECT_EQ(r.status, 2) << length;
    EXPECT_NE(r.err.find("--length-m"), std::string::npos) << r.err;
  }
  EXPECT_EQ(exabot_map({"add-path", map_dir(), "hall", "door"}).status, 2) << "--length-m is required";
  EXPECT_EQ(exabot_map({"add-path", map_dir(), "hall", "", "--length-m", "1"}).status, 2) << "empty name";
  EXPECT_EQ(read_text(map_ / kIndexFileName), index_before);
}

TEST_F(ExabotMapTool, GivenARenameThenTheNewNamePlansAndATakenNameIsRefused) {
  const ToolRun r = exabot_map({"rename", map_dir(), "garden", "rose garden"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(load_map(map_).node(3).name, "rose garden");
  EXPECT_EQ(exabot_map({"plan", map_dir(), "hall", "rose garden"}).status, 0);
  EXPECT_EQ(exabot_map({"plan", map_dir(), "hall", "garden"}).status, 1);
  const std::string index_before = read_text(map_ / kIndexFileName);
  const ToolRun taken = exabot_map({"rename", map_dir(), "yard", "hall"});
  EXPECT_EQ(taken.status, 1);
  EXPECT_EQ(taken.err, "exabot_map: place 'hall' exists already (node 0)\n");
  EXPECT_EQ(exabot_map({"rename", map_dir(), "yard", ""}).status, 2);
  EXPECT_EQ(read_text(map_ / kIndexFileName), index_before);
}

// A small reader of the DOT that `dot` writes: statements `ID [attrs];` and `ID -> ID [attrs];`
// inside `digraph NAME { ... }`, attribute values quoted (with \" and \\ escapes) or bare.
struct DotGraph {
  std::map<std::string, std::map<std::string, std::string>> nodes;
  std::vector<std::tuple<std::string, std::string, std::map<std::string, std::string>>> edges;
};

std::optional<DotGraph> parse_dot(const std::string& text, std::string& error) {
  const auto fail = [&](const std::string& why) {
    error = why;
    return std::optional<DotGraph>();
  };
  std::vector<std::string> tokens;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      i = text.find('\n', i);
    } else if (c == '"') {
      std::string s = "\"";
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) s += text[i++];
        s += text[i];
      }
      if (i >= text.size()) return fail("unterminated string");
      tokens.push_back(s + "\"");
      ++i;
    } else if (c == '-' && i + 1 < text.size() && text[i + 1] == '>') {
      tokens.push_back("->");
      i += 2;
    } else if (std::string("{}[];,=").find(c) != std::string::npos) {
      tokens.push_back(std::string(1, c));
      ++i;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.') {
      std::size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_' || text[j] == '.')) ++j;
      tokens.push_back(text.substr(i, j - i));
      i = j;
    } else {
      return fail(std::string("unexpected character '") + c + "'");
    }
    if (i == std::string::npos) break;
  }
  std::size_t t = 0;
  const auto next = [&]() -> std::string { return t < tokens.size() ? tokens[t++] : std::string(); };
  const auto peek = [&]() -> std::string { return t < tokens.size() ? tokens[t] : std::string(); };
  if (next() != "digraph") return fail("not a digraph");
  if (peek() != "{") next();  // the graph's name
  if (next() != "{") return fail("missing {");
  DotGraph g;
  const auto attributes = [&](std::map<std::string, std::string>& out) -> bool {
    if (peek() != "[") return true;
    next();
    while (peek() != "]") {
      const std::string key = next();
      if (next() != "=") return false;
      out[key] = next();
      if (peek() == ",") next();
      if (t >= tokens.size()) return false;
    }
    next();
    return true;
  };
  while (peek() != "}") {
    if (t >= tokens.size()) return fail("missing }");
    const std::string id = next();
    if (peek() == "=") {  // graph attribute, e.g. rankdir=LR
      next();
      next();
    } else if (peek() == "->") {
      next();
      const std::string to = next();
      std::map<std::string, std::string> attrs;
      if (!attributes(attrs)) return fail("bad edge attributes");
      g.edges.emplace_back(id, to, attrs);
    } else {
      std::map<std::string, std::string> attrs;
      if (!attributes(attrs)) return fail("bad node attributes");
      if (id != "node" && id != "edge" && id != "graph") g.nodes[id] = attrs;
    }
    if (next() != ";") return fail("missing ; after " + id);
  }
  next();
  if (t != tokens.size()) return fail("text after the graph");
  return g;
}

TEST(DotReader, GivenBrokenTextThenItIsRefused) {
  std::string error;
  EXPECT_TRUE(parse_dot("digraph g { a [label=\"x\"]; a -> a; }", error)) << error;
  EXPECT_FALSE(parse_dot("graph g { a; }", error));
  EXPECT_FALSE(parse_dot("digraph g { a -> b [label=\"x]; }", error));
  EXPECT_FALSE(parse_dot("digraph g { a -> b }", error));
  EXPECT_FALSE(parse_dot("digraph g { a; ", error));
}

TEST_F(ExabotMapTool, GivenAMapThenDotWritesADigraphWithOneArrowPerEdge) {
  TopologicalMap map = hybrid_map();
  map.set_node_name(4, "shed \"old\" \\ west");  // quotes and a backslash are escaped
  save_map(map, map_);
  const ToolRun r = exabot_map({"dot", map_dir()});
  ASSERT_EQ(r.status, 0) << r.err;
  std::string error;
  const auto g = parse_dot(r.out, error);
  ASSERT_TRUE(g) << error << "\n" << r.out;
  EXPECT_EQ(g->nodes.size(), 5U);
  ASSERT_EQ(g->edges.size(), 5U);
  EXPECT_EQ(g->nodes.at("n0").at("label"), "\"hall\"");
  EXPECT_EQ(g->nodes.at("n4").at("label"), "\"shed \\\"old\\\" \\\\ west\"");
  std::size_t solid = 0, dashed = 0;
  for (const auto& [from, to, attrs] : g->edges) {
    EXPECT_EQ(g->nodes.count(from), 1U) << from;
    EXPECT_EQ(g->nodes.count(to), 1U) << to;
    const std::string& style = attrs.at("style");
    const std::string& edge_label = attrs.at("label");
    if (style == "solid") {
      ++solid;
      EXPECT_NE(edge_label.find("landmark_segment\\n"), std::string::npos) << edge_label;
    } else {
      EXPECT_EQ(style, "dashed");
      ++dashed;
      EXPECT_NE(edge_label.find("path_following\\n"), std::string::npos) << edge_label;
    }
  }
  EXPECT_EQ(solid, 3U);
  EXPECT_EQ(dashed, 2U);
  EXPECT_NE(r.out.find("n0 -> n1 [label=\"path_following\\n3 m\", style=dashed];"), std::string::npos) << r.out;
  const fs::path file = dir_ / "map.dot";
  const ToolRun to_file = exabot_map({"dot", map_dir(), "-o", file.string()});
  EXPECT_EQ(to_file.status, 0) << to_file.err;
  EXPECT_TRUE(to_file.out.empty());
  EXPECT_EQ(read_text(file), r.out);
}

}  // namespace
}  // namespace exabot::maps
