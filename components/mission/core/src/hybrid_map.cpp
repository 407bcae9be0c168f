#include "exabot/mission/hybrid_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "exabot/maps/route_planner.hpp"

namespace exabot::mission {

namespace {
void check_place_name(const std::string& name) {
  if (name.empty()) throw MissionError("a place name must not be empty");
  if (name.find_first_of("\r\n") != std::string::npos) throw MissionError("place name '" + name + "' must be one line");
}
}  // namespace

double wrap_angle(double rad) {
  if (!std::isfinite(rad)) return rad;
  double a = std::remainder(rad, 2.0 * std::numbers::pi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

Primitive primitive_of(const maps::Edge& edge) {
  return std::holds_alternative<maps::LandmarkSegment>(edge.kind) ? Primitive::kLandmarkNavigator
                                                                  : Primitive::kPathFollower;
}

// ---------------------------------------------------------------- TeachDraft

TeachDraft::TeachDraft(std::string first_place) {
  check_place_name(first_place);
  current_ = add_node(std::move(first_place), true);
}

maps::NodeId TeachDraft::add_node(std::string name, bool named) {
  const maps::NodeId id = next_node_++;
  nodes_.push_back(maps::Node{id, std::move(name)});
  named_.push_back(named);
  return id;
}

std::string TeachDraft::free_auto_name(maps::NodeId id) const {
  for (std::size_t n = id;; ++n) {
    std::string name = "place_" + std::to_string(n);
    if (!find(name)) return name;
  }
}

const maps::Node& TeachDraft::node(maps::NodeId id) const {
  for (const maps::Node& n : nodes_) {
    if (n.id == id) return n;
  }
  throw MissionError("unknown place id " + std::to_string(id));
}

std::optional<maps::NodeId> TeachDraft::find(std::string_view name) const {
  for (const maps::Node& n : nodes_) {
    if (n.name == name) return n.id;
  }
  return std::nullopt;
}

std::size_t TeachDraft::landmark_count() const { return landmark_count_; }

maps::EdgeId TeachDraft::add_landmark_edge(double length_m) {
  DraftEdge e;
  e.id = static_cast<maps::EdgeId>(edges_.size());
  e.from = current_;
  e.to = add_node(free_auto_name(next_node_), false);
  e.landmark = true;
  e.length_m = std::isfinite(length_m) ? std::max(0.0, length_m) : 0.0;
  e.landmark_index = landmark_count_++;
  edges_.push_back(e);
  current_ = e.to;
  return e.id;
}

maps::EdgeId TeachDraft::add_path_edge(double length_m, PathModel appearance, std::optional<double> end_azimuth_rad,
                                       std::optional<maps::NodeId> to) {
  if (!std::isfinite(length_m) || length_m <= 0.0) {
    throw MissionError("a path edge needs a finite length > 0 m, got " + std::to_string(length_m));
  }
  if (to) {
    (void)node(*to);
    if (*to == current_) throw MissionError("a path edge from '" + node(current_).name + "' to itself");
  }
  DraftEdge e;
  e.id = static_cast<maps::EdgeId>(edges_.size());
  e.from = current_;
  e.to = to ? *to : add_node(free_auto_name(next_node_), false);
  e.landmark = false;
  e.length_m = length_m;
  e.appearance = std::move(appearance);
  e.end_azimuth_rad = end_azimuth_rad;
  edges_.push_back(std::move(e));
  current_ = edges_.back().to;
  return edges_.back().id;
}

bool TeachDraft::name_current(const std::string& name) {
  check_place_name(name);
  const auto holder = find(name);
  if (!holder || *holder == current_) {
    const auto it = std::find_if(nodes_.begin(), nodes_.end(), [&](const maps::Node& n) { return n.id == current_; });
    it->name = name;
    named_[static_cast<std::size_t>(it - nodes_.begin())] = true;
    return false;
  }
  // Loop closure: the current place is the fresh, auto-named end of the last edge.
  const auto cur = std::find_if(nodes_.begin(), nodes_.end(), [&](const maps::Node& n) { return n.id == current_; });
  const std::size_t cur_index = static_cast<std::size_t>(cur - nodes_.begin());
  std::size_t touching = 0;
  for (const DraftEdge& e : edges_) touching += (e.from == current_ ? 1 : 0) + (e.to == current_ ? 1 : 0);
  const bool fresh = !named_[cur_index] && !edges_.empty() && edges_.back().to == current_ && touching == 1 &&
                     edges_.back().from != *holder;
  if (!fresh) {
    throw MissionError("place '" + name + "' exists (node " + std::to_string(*holder) + "); the robot is at '" +
                       cur->name + "'");
  }
  edges_.back().to = *holder;
  nodes_.erase(cur);
  named_.erase(named_.begin() + static_cast<std::ptrdiff_t>(cur_index));
  if (current_ + 1 == next_node_) --next_node_;  // the id is free again
  current_ = *holder;
  return true;
}

// ---------------------------------------------------------------- merge

maps::TopologicalMap build_hybrid_map(const TeachDraft& draft, const maps::TopologicalMap* staging,
                                      std::size_t first_segment, double heading0_rad) {
  std::vector<maps::EdgeId> chain;
  if (staging != nullptr) {
    try {
      chain = staging->chain();
    } catch (const maps::MapError& e) {
      throw MissionError(std::string("the landmark_mapper's map is not a chain of segments: ") + e.what());
    }
  }
  const std::size_t needed = first_segment + draft.landmark_count();
  if (draft.landmark_count() > 0 && staging == nullptr) {
    throw MissionError(std::to_string(draft.landmark_count()) + " landmark stretches were taught but no landmark map "
                       "was given");
  }
  if (staging != nullptr && chain.size() != needed) {
    throw MissionError("the landmark_mapper saved " + std::to_string(chain.size()) + " segments, the mission expected " +
                       std::to_string(needed) + " (" + std::to_string(first_segment) + " before START_TEACH + " +
                       std::to_string(draft.landmark_count()) + " landmark stretches taught)");
  }
  maps::TopologicalMap map = staging != nullptr ? maps::TopologicalMap(staging->descriptor_types().front())
                                                : maps::TopologicalMap();
  try {
    if (staging != nullptr) map.set_descriptor_types(staging->descriptor_types());
    for (const maps::Node& n : draft.nodes()) map.insert_node(n);
    for (const DraftEdge& e : draft.edges()) {
      maps::EdgeKind kind;
      if (e.landmark) {
        const auto* segment = std::get_if<maps::LandmarkSegment>(&staging->edge(chain[first_segment + e.landmark_index]).kind);
        if (segment == nullptr) {
          throw MissionError("landmark_mapper's edge " + std::to_string(chain[first_segment + e.landmark_index]) +
                             " is not a landmark segment");
        }
        maps::LandmarkSegment s = *segment;
        s.azimuth_rad = wrap_angle(s.azimuth_rad - heading0_rad);
        kind = std::move(s);
      } else {
        maps::PathFollowingEdge p;
        p.length_m = e.length_m;
        p.appearance = e.appearance;
        p.end_azimuth_rad = e.end_azimuth_rad;
        kind = std::move(p);
      }
      map.insert_edge(maps::Edge{e.id, e.from, e.to, std::move(kind)});
    }
    map.validate();
  } catch (const maps::MapError& e) {
    throw MissionError(std::string("the hybrid map is invalid: ") + e.what());
  }
  return map;
}

// ---------------------------------------------------------------- chain

std::string place_name(const maps::TopologicalMap& map, maps::NodeId id) {
  const std::string& name = map.node(id).name;
  return name.empty() ? "node " + std::to_string(id) : name;
}

Chain replay_chain(const maps::TopologicalMap& map, maps::NodeId start) {
  Chain c;
  c.nodes.push_back(start);
  std::set<maps::NodeId> visited{start};
  maps::NodeId at = start;
  while (true) {
    const std::vector<maps::EdgeId> out = map.out_edges(at);
    if (out.empty()) break;
    if (out.size() > 1) {
      std::string ids;
      for (maps::EdgeId id : out) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
      throw MissionError("the map branches at '" + place_name(map, at) + "' (edges " + ids +
                         "): no single route to replay; send a goal instead");
    }
    const maps::Edge& e = map.edge(out.front());
    c.edges.push_back(e.id);
    c.nodes.push_back(e.to);
    at = e.to;
    if (at == start) {
      c.loop = true;
      break;
    }
    if (!visited.insert(at).second) {
      throw MissionError("the chain from '" + place_name(map, start) + "' comes back to '" + place_name(map, at) +
                         "', not to its start: no route to replay");
    }
  }
  if (c.edges.empty()) throw MissionError("no edge leaves '" + place_name(map, start) + "': nothing to replay");
  return c;
}

}  // namespace exabot::mission
