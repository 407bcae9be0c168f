#pragma once
// The hybrid map of the mission (thesis Ch. 7): the draft taught place by place, its merge with
// the landmark_mapper's segments into one maps::TopologicalMap, and the chain a replay drives.
// Plain C++ over exabot_maps; no file I/O (the shell loads and saves).

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "exabot/maps/topological_map.hpp"
#include "exabot/mission/types.hpp"

namespace exabot::mission {

// A map the mission cannot use or build; what() names the place, edge or count and the reason.
class MissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The angle in (-pi, pi].
double wrap_angle(double rad);

// The primitive that drives an edge: landmark_navigator for a LandmarkSegment, path_follower for
// a PathFollowingEdge.
Primitive primitive_of(const maps::Edge& edge);

// One taught edge. Landmark edges get their content (alpha, s, L) from the mapper at SAVE_MAP.
struct DraftEdge {
  maps::EdgeId id = 0;
  maps::NodeId from = 0;
  maps::NodeId to = 0;
  bool landmark = false;
  // Path edge: its length (odometry, or ADD_PATH_EDGE's). Landmark edge: the odometric length
  // the mission measured (for the status only; the map takes the mapper's s).
  double length_m = 0.0;
  std::size_t landmark_index = 0;          // landmark edge: 0 for the first landmark stretch taught, ...
  PathModel appearance;                    // path edge: the first path model seen after its start
  std::optional<double> end_azimuth_rad;   // path edge: heading at its end, map frame (driven edges only)
};

// The map being taught: places (nodes) and edges in teaching order; the robot is at current().
// Names are unique and non-empty; new places are auto-named "place_<n>" (n = the node id, or
// the next free number).
class TeachDraft {
 public:
  explicit TeachDraft(std::string first_place);  // throws MissionError for an empty or multi-line name

  maps::NodeId current() const { return current_; }
  const std::vector<maps::Node>& nodes() const { return nodes_; }
  const std::vector<DraftEdge>& edges() const { return edges_; }
  const maps::Node& node(maps::NodeId id) const;  // throws MissionError if unknown
  std::optional<maps::NodeId> find(std::string_view name) const;
  std::size_t landmark_count() const;

  // An edge from current() to a new auto-named place, which becomes current(); returns its id.
  maps::EdgeId add_landmark_edge(double length_m);
  // A path edge from current() to `to` (an existing place, or nullopt: a new auto-named one),
  // which becomes current(). Throws MissionError for a length that is not finite and > 0, an
  // unknown `to`, or `to` == current() (an edge from a place to itself).
  maps::EdgeId add_path_edge(double length_m, PathModel appearance, std::optional<double> end_azimuth_rad,
                             std::optional<maps::NodeId> to = std::nullopt);

  // NAME_PLACE: names current(). A name another place holds closes a loop when current() is the
  // auto-named end of the last edge (no other edge touches it): that edge then ends at the named
  // place and the auto-named one is dropped; otherwise MissionError ("place 'x' exists").
  // Returns true when a loop was closed. Throws MissionError for an empty or multi-line name.
  bool name_current(const std::string& name);

 private:
  std::string free_auto_name(maps::NodeId id) const;
  maps::NodeId add_node(std::string name, bool named);
  std::vector<maps::Node> nodes_;
  std::vector<bool> named_;  // parallel to nodes_: named by START_TEACH / NAME_PLACE / ADD_PATH_EDGE
  std::vector<DraftEdge> edges_;
  maps::NodeId current_ = 0;
  maps::NodeId next_node_ = 0;
  std::size_t landmark_count_ = 0;
};

// The hybrid map of a draft: its places, its path edges (appearance, end_azimuth_rad), and for
// the landmark edge of landmark_index k the segment `first_segment + k` of the staging map's
// chain (the mapper's map: one segment per START_SEGMENT..END_SEGMENT, in order), its azimuth
// made relative to `heading0_rad` (the map frame: the heading at START_TEACH) and wrapped.
// Edge and node ids are the draft's. `staging` may be null when the draft has no landmark edge.
// Throws MissionError naming the counts when the staging chain does not hold exactly
// first_segment + landmark_count() segments, or when the result is not a valid map.
maps::TopologicalMap build_hybrid_map(const TeachDraft& draft, const maps::TopologicalMap* staging,
                                      std::size_t first_segment, double heading0_rad);

// The edges a replay drives: from `start`, the only outgoing edge of each place, until a place
// with none (an open chain) or back at `start` (a loop). Throws MissionError naming the place
// where the map branches, a place reached twice that is not `start`, or a start without edges.
struct Chain {
  std::vector<maps::EdgeId> edges;
  std::vector<maps::NodeId> nodes;  // edges.size() + 1; nodes.back() == start for a loop
  bool loop = false;
};
Chain replay_chain(const maps::TopologicalMap& map, maps::NodeId start);

// "name" of a node, or "node <id>" when it has no name.
std::string place_name(const maps::TopologicalMap& map, maps::NodeId id);

}  // namespace exabot::mission
