#include "exabot/maps/route_planner.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <variant>

namespace exabot::maps {
namespace {

// A tentative route to one node: compared by length, then by the edge ids (lexicographically).
struct Label {
  double length_m = std::numeric_limits<double>::infinity();
  std::vector<EdgeId> edges;
  std::vector<NodeId> nodes;
};

bool better(double length_m, const std::vector<EdgeId>& edges, const Label& than) {
  if (length_m != than.length_m) return length_m < than.length_m;
  return std::lexicographical_compare(edges.begin(), edges.end(), than.edges.begin(), than.edges.end());
}

}  // namespace

double edge_length_m(const EdgeKind& kind) {
  return std::visit([](const auto& k) { return k.length_m; }, kind);
}

double edge_length_m(const Edge& edge) { return edge_length_m(edge.kind); }

std::optional<NodeId> find_node(const TopologicalMap& map, std::string_view name) {
  for (const Node& n : map.nodes()) {
    if (n.name == name) return n.id;
  }
  return std::nullopt;
}

std::optional<Route> plan_route(const TopologicalMap& map, NodeId from, NodeId to, const std::set<EdgeId>& blocked) {
  (void)map.node(from);  // MapError naming an unknown id
  (void)map.node(to);
  // Maps hold tens of places: a linear scan for the next node to settle is simpler than a heap
  // keyed by whole routes, and the labels keep the full routes for the tie rule.
  std::map<NodeId, Label> labels;
  std::set<NodeId> settled;
  labels[from] = Label{0.0, {}, {from}};
  while (true) {
    const Label* best = nullptr;
    NodeId current = 0;
    for (const auto& [id, label] : labels) {
      if (settled.count(id) != 0) continue;
      if (best == nullptr || better(label.length_m, label.edges, *best)) {
        best = &label;
        current = id;
      }
    }
    if (best == nullptr) return std::nullopt;  // every reachable node settled, `to` not among them
    settled.insert(current);
    if (current == to) return Route{best->edges, best->nodes, best->length_m};
    const Label& here = *best;  // std::map: inserting the labels of new nodes keeps this reference valid
    for (const Edge& e : map.edges()) {
      if (e.from != current || blocked.count(e.id) != 0 || settled.count(e.to) != 0) continue;
      const double length_m = here.length_m + edge_length_m(e);
      std::vector<EdgeId> edges = here.edges;
      edges.push_back(e.id);
      Label& target = labels[e.to];
      if (better(length_m, edges, target)) {
        target.length_m = length_m;
        target.edges = std::move(edges);
        target.nodes = here.nodes;
        target.nodes.push_back(e.to);
      }
    }
  }
}

}  // namespace exabot::maps
