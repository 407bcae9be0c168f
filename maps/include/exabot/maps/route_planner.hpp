#pragma once
// Route planning on the topological map (issue 13, hybrid navigation): the shortest sequence of
// directed edges from one place to another, by odometric length. Plain C++, no middleware.

#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "exabot/maps/topological_map.hpp"

namespace exabot::maps {

struct Route {
  std::vector<EdgeId> edges;  // in driving order
  // The places passed, nodes.front() = from, nodes.back() = to; nodes.size() == edges.size() + 1
  // (from == to: nodes = {from}, no edges).
  std::vector<NodeId> nodes;
  double length_m = 0;  // sum of edge_length_m over `edges`, added in driving order
  friend bool operator==(const Route&, const Route&) = default;
};

// Dijkstra on edge length over the directed edges (never driven backwards), skipping the edges
// in `blocked` (ids the map does not hold are ignored). Ties: among routes of equal length (exact
// floating-point equality of the sums) the one whose edge ids compare lower, first edge first
// (lexicographically), so a plan never depends on container order. Routes never pass a node twice.
// std::nullopt when `to` cannot be reached; from == to gives an empty route of length 0.
// Throws MapError when `from` or `to` is not a node of the map.
std::optional<Route> plan_route(const TopologicalMap& map, NodeId from, NodeId to,
                                const std::set<EdgeId>& blocked = {});

// The odometric length of an edge of either kind (LandmarkSegment s, PathFollowingEdge length), m.
double edge_length_m(const Edge& edge);
double edge_length_m(const EdgeKind& kind);

// The first node (in nodes() order) named `name`; std::nullopt when none is.
std::optional<NodeId> find_node(const TopologicalMap& map, std::string_view name);

}  // namespace exabot::maps
