#include "exabot/maps/topological_map.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

namespace exabot::maps {
namespace {

bool valid_parameter_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

bool single_line(const std::string& text) {
  return text.find_first_of("\n\r") == std::string::npos;
}

}  // namespace

void validate_edge_kind(const EdgeKind& kind, const std::string& where) {
  if (const auto* segment = std::get_if<LandmarkSegment>(&kind)) {
    if (!std::isfinite(segment->azimuth_rad) || std::abs(segment->azimuth_rad) > std::numbers::pi + 1e-9) {
      throw MapError(where + ": azimuth_rad must be finite and within [-pi, pi]");
    }
    if (!std::isfinite(segment->length_m) || segment->length_m < 0.0) {
      throw MapError(where + ": length_m must be finite and >= 0");
    }
    // Landmarks are seen inside the segment: 0 <= f <= g <= s (a small slack for rounding).
    const double slack_m = 1e-9 * std::max(1.0, segment->length_m);
    for (std::size_t c = 0; c <= segment->extra_channels.size(); ++c) {
      const auto& landmarks = c == 0 ? segment->landmarks : segment->extra_channels[c - 1];
      for (std::size_t i = 0; i < landmarks.size(); ++i) {
        const Landmark& l = landmarks[i];
        // Built only for a message: this runs for every landmark of every map loaded or edited.
        const auto at = [&] {
          return where + (c == 0 ? std::string() : ", channel " + std::to_string(c)) + ", landmark " + std::to_string(i);
        };
        if (l.count < 1) throw MapError(at() + ": count k must be >= 1");
        if (!std::isfinite(l.first_distance_m) || !std::isfinite(l.last_distance_m) ||
            l.first_distance_m < -slack_m || l.last_distance_m < l.first_distance_m ||
            l.last_distance_m > segment->length_m + slack_m) {
          throw MapError(at() + ": distances must satisfy 0 <= f <= g <= s");
        }
        for (float v : {l.first_position.x_px, l.first_position.y_px, l.last_position.x_px,
                        l.last_position.y_px}) {
          if (!std::isfinite(v)) throw MapError(at() + ": image positions must be finite");
        }
      }
    }
  } else {
    const auto& path = std::get<PathFollowingEdge>(kind);
    if (!std::isfinite(path.length_m) || path.length_m <= 0.0) {
      throw MapError(where + ": path-following length_m must be finite and > 0");
    }
    for (const auto& [name, value] : path.parameters) {
      if (!valid_parameter_name(name)) {
        throw MapError(where + ": parameter name '" + name + "' must match [A-Za-z0-9_]+");
      }
      if (!std::isfinite(value)) throw MapError(where + ": parameter '" + name + "' must be finite");
    }
    if (path.appearance.size() > kMaxPathGaussians) {
      throw MapError(where + ": appearance has " + std::to_string(path.appearance.size()) + " elements, at most " +
                     std::to_string(kMaxPathGaussians));
    }
    for (std::size_t i = 0; i < path.appearance.size(); ++i) {
      const PathGaussian& g = path.appearance[i];
      const auto at = [&] { return where + ", appearance element " + std::to_string(i); };
      if (!std::isfinite(g.weight) || g.weight <= 0.0) throw MapError(at() + ": weight must be finite and > 0");
      for (double v : g.mean_hsv) {
        if (!std::isfinite(v)) throw MapError(at() + ": mean_hsv must be finite");
      }
      if (g.mean_hsv[0] < 0.0 || g.mean_hsv[0] >= 360.0) throw MapError(at() + ": hue mean must be in [0, 360) deg");
      for (double v : g.cov_hsv) {
        if (!std::isfinite(v)) throw MapError(at() + ": cov_hsv must be finite");
      }
      for (int r = 0; r < 3; ++r) {
        if (g.cov_hsv[static_cast<std::size_t>(4 * r)] < 0.0) throw MapError(at() + ": cov_hsv diagonal must be >= 0");
        for (int c = r + 1; c < 3; ++c) {
          // The tolerance of path_follower's seed check: a model that went through float32
          // keeps its symmetry only to float precision.
          const double a = g.cov_hsv[static_cast<std::size_t>(3 * r + c)];
          const double b = g.cov_hsv[static_cast<std::size_t>(3 * c + r)];
          if (std::abs(a - b) > 1e-5 * std::max(1.0, std::abs(a) + std::abs(b))) {
            throw MapError(at() + ": cov_hsv must be symmetric");
          }
        }
      }
    }
    if (path.end_azimuth_rad &&
        (!std::isfinite(*path.end_azimuth_rad) || std::abs(*path.end_azimuth_rad) > std::numbers::pi + 1e-9)) {
      throw MapError(where + ": end_azimuth_rad must be finite and within [-pi, pi]");
    }
  }
}

NameProblems name_problems(const TopologicalMap& map) {
  NameProblems problems;
  std::map<std::string, std::vector<NodeId>> by_name;
  for (const Node& n : map.nodes()) {
    if (n.name.empty()) {
      problems.unnamed.push_back(n.id);
    } else {
      by_name[n.name].push_back(n.id);
    }
  }
  for (auto& [name, ids] : by_name) {
    if (ids.size() > 1) problems.duplicates.emplace(name, std::move(ids));
  }
  return problems;
}

std::vector<std::string> NameProblems::messages() const {
  const auto list = [](const std::vector<NodeId>& ids) {
    std::string text;
    for (NodeId id : ids) text += (text.empty() ? "" : ", ") + std::to_string(id);
    return text;
  };
  std::vector<std::string> out;
  if (!unnamed.empty()) out.push_back("nodes without a name: " + list(unnamed));
  for (const auto& [name, ids] : duplicates) out.push_back("name '" + name + "' is used by nodes " + list(ids));
  return out;
}

TopologicalMap::TopologicalMap(std::string descriptor_type) {
  set_descriptor_type(std::move(descriptor_type));
}

void TopologicalMap::set_descriptor_type(std::string type) {
  std::vector<std::string> types;
  types.push_back(std::move(type));
  set_descriptor_types(std::move(types));
}

void TopologicalMap::set_descriptor_types(std::vector<std::string> types) {
  if (types.empty() || types.size() > 4) throw MapError("descriptor_types: a map has 1 to 4 descriptor channels");
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (types[i].empty() || !valid_parameter_name(types[i])) {
      throw MapError("descriptor_type '" + types[i] + "' must match [A-Za-z0-9_]+");
    }
    if (std::find(types.begin(), types.begin() + static_cast<std::ptrdiff_t>(i), types[i]) !=
        types.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw MapError("descriptor_types: '" + types[i] + "' appears twice");
    }
  }
  descriptor_types_ = std::move(types);
  for (const Edge& e : edges_) check_channels(e.kind, e.id);
}

void TopologicalMap::check_channels(const EdgeKind& kind, EdgeId id) const {
  const auto* segment = std::get_if<LandmarkSegment>(&kind);
  if (segment != nullptr && segment->extra_channels.size() + 1 != descriptor_types_.size()) {
    throw MapError("edge " + std::to_string(id) + ": " + std::to_string(segment->extra_channels.size() + 1) +
                   " landmark channels, the map has " + std::to_string(descriptor_types_.size()) + " descriptor types");
  }
}

NodeId TopologicalMap::add_node(std::string name) {
  insert_node(Node{next_node_id_, std::move(name)});
  return nodes_.back().id;
}

void TopologicalMap::set_node_name(NodeId id, std::string name) {
  if (!single_line(name)) throw MapError("node " + std::to_string(id) + ": name must be one line");
  for (Node& n : nodes_) {
    if (n.id == id) {
      n.name = std::move(name);
      return;
    }
  }
  throw MapError("unknown node id " + std::to_string(id));
}

EdgeId TopologicalMap::add_edge(NodeId from, NodeId to, EdgeKind kind) {
  insert_edge(Edge{next_edge_id_, from, to, std::move(kind)});
  return edges_.back().id;
}

EdgeId TopologicalMap::append_edge(EdgeKind kind) {
  validate_edge_kind(kind, "appended edge");  // before any node is added
  check_channels(kind, next_edge_id_);
  if (nodes_.empty()) add_node("start");
  const NodeId from = nodes_.back().id;
  const NodeId to = add_node();
  return add_edge(from, to, std::move(kind));
}

void TopologicalMap::insert_node(Node node) {
  if (!single_line(node.name)) throw MapError("node " + std::to_string(node.id) + ": name must be one line");
  for (const Node& n : nodes_) {
    if (n.id == node.id) throw MapError("node id " + std::to_string(node.id) + " is used twice");
  }
  next_node_id_ = std::max(next_node_id_, node.id + 1);
  nodes_.push_back(std::move(node));
}

void TopologicalMap::insert_edge(Edge edge) {
  const std::string where = "edge " + std::to_string(edge.id);
  for (const Edge& e : edges_) {
    if (e.id == edge.id) throw MapError(where + ": id is used twice");
  }
  (void)node(edge.from);
  (void)node(edge.to);
  validate_edge_kind(edge.kind, where);
  check_channels(edge.kind, edge.id);
  next_edge_id_ = std::max(next_edge_id_, edge.id + 1);
  edges_.push_back(std::move(edge));
}

const Node& TopologicalMap::node(NodeId id) const {
  for (const Node& n : nodes_) {
    if (n.id == id) return n;
  }
  throw MapError("unknown node id " + std::to_string(id));
}

const Edge& TopologicalMap::edge(EdgeId id) const {
  for (const Edge& e : edges_) {
    if (e.id == id) return e;
  }
  throw MapError("unknown edge id " + std::to_string(id));
}

Edge& TopologicalMap::edge(EdgeId id) {
  return const_cast<Edge&>(std::as_const(*this).edge(id));
}

std::vector<EdgeId> TopologicalMap::out_edges(NodeId id) const {
  (void)node(id);
  std::vector<EdgeId> out;
  for (const Edge& e : edges_) {
    if (e.from == id) out.push_back(e.id);
  }
  return out;
}

std::vector<EdgeId> TopologicalMap::chain() const {
  std::vector<EdgeId> order;
  if (nodes_.empty()) return order;
  std::set<NodeId> visited;
  NodeId current = nodes_.front().id;
  while (true) {
    visited.insert(current);
    const std::vector<EdgeId> out = out_edges(current);
    if (out.empty()) return order;
    if (out.size() > 1) throw MapError("node " + std::to_string(current) + " branches: not a chain");
    order.push_back(out.front());
    current = edge(out.front()).to;
    if (visited.count(current) != 0) throw MapError("the chain loops back to node " + std::to_string(current));
  }
}

void TopologicalMap::validate() const {
  std::set<NodeId> node_ids;
  for (const Node& n : nodes_) {
    if (!node_ids.insert(n.id).second) throw MapError("node id " + std::to_string(n.id) + " is used twice");
    if (!single_line(n.name)) throw MapError("node " + std::to_string(n.id) + ": name must be one line");
  }
  std::set<EdgeId> edge_ids;
  for (const Edge& e : edges_) {
    const std::string where = "edge " + std::to_string(e.id);
    if (!edge_ids.insert(e.id).second) throw MapError(where + ": id is used twice");
    if (node_ids.count(e.from) == 0 || node_ids.count(e.to) == 0) {
      throw MapError(where + ": endpoint node does not exist");
    }
    validate_edge_kind(e.kind, where);
    check_channels(e.kind, e.id);
  }
}

}  // namespace exabot::maps
