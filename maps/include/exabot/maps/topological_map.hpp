#pragma once
// Topological map of the hybrid system (thesis Ch. 5.3.2 and Ch. 7): a directed graph whose
// edges are either landmark segments (Ch. 5, open areas) or path-following stretches (Ch. 4,
// navigable paths with an odometric length). Plain data, no OpenCV, no middleware.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace exabot::maps {

// BRIEF-32 descriptors (thesis Ch. 6.5.1: 256 binary tests packed in 32 bytes).
inline constexpr std::size_t kDescriptorBytes = 32;
using Descriptor = std::array<std::uint8_t, kDescriptorBytes>;

// Image position in pixels (x to the right, y down; origin at the top-left pixel corner).
struct ImagePoint {
  float x_px = 0.0F;
  float y_px = 0.0F;
  friend bool operator==(const ImagePoint&, const ImagePoint&) = default;
};

// One landmark, the tuple (e, k, u, v, f, g) of thesis Table 5.1 / Algorithm 4.
struct Landmark {
  Descriptor descriptor{};            // e: descriptor of the first sighting
  std::uint32_t count = 1;            // k: number of images the landmark was seen in (>= 1)
  ImagePoint first_position{};        // u: position at the first sighting
  ImagePoint last_position{};         // v: position at the last sighting
  double first_distance_m = 0.0;      // f: distance from the segment start at the first sighting
  double last_distance_m = 0.0;       // g: distance at the last sighting (g >= f)
  friend bool operator==(const Landmark&, const Landmark&) = default;
};

// A straight segment learnt in turn-move teaching (thesis Ch. 5.3.2).
struct LandmarkSegment {
  // alpha: odometric heading at the segment start, relative to the heading at the start of
  // teaching (the map frame), radians, counter-clockwise positive, in (-pi, pi].
  double azimuth_rad = 0.0;
  double length_m = 0.0;              // s: odometric length, >= 0
  std::vector<Landmark> landmarks;    // L of the map's first descriptor channel
  // L of the further descriptor channels (our extension: e.g. BRIEF and GRIEF landmarks of the
  // same frames, voting in one histogram); extra_channels[c - 1] belongs to the map's
  // descriptor_types()[c]. Empty in a one-channel map (the thesis).
  std::vector<std::vector<Landmark>> extra_channels{};
  friend bool operator==(const LandmarkSegment&, const LandmarkSegment&) = default;
};

// One element of the path follower's appearance model (thesis 4.6.2; path_follower's
// HsvGaussian): a Gaussian in HSV with H in degrees [0, 360), S and V in levels 0..255.
struct PathGaussian {
  double weight = 0.0;                  // pixel count of the element's segments, > 0
  std::array<double, 3> mean_hsv{};     // H deg in [0, 360), S, V; finite
  std::array<double, 9> cov_hsv{};      // row-major HSV covariance (deg^2, level^2): symmetric, diagonal >= 0
  friend bool operator==(const PathGaussian&, const PathGaussian&) = default;
};

// At most this many elements per edge (the path follower keeps a few; a bound keeps a damaged
// or hand-made index from holding a huge model).
inline constexpr std::size_t kMaxPathGaussians = 16;

// A stretch traversed by the path follower (thesis Ch. 7): its odometric length; optional named
// numeric parameters (e.g. "max_speed_mps") tune the primitive. Hybrid navigation (issue 13) adds
// the path's appearance as the path follower saw it at the entrance while teaching (its seed on
// replay; empty = none) and the odometric heading at the edge's end while teaching.
struct PathFollowingEdge {
  double length_m = 0.0;                      // odometric length, > 0
  std::map<std::string, double> parameters;   // names: [A-Za-z0-9_]+, values finite
  std::vector<PathGaussian> appearance{};     // 0..kMaxPathGaussians elements
  // Map-frame heading (as LandmarkSegment::azimuth_rad) at the end of the edge while teaching,
  // radians in [-pi, pi]; nullopt = not recorded.
  std::optional<double> end_azimuth_rad{};
  friend bool operator==(const PathFollowingEdge&, const PathFollowingEdge&) = default;
};

using NodeId = std::uint32_t;
using EdgeId = std::uint32_t;

// An open area or a junction. Names are free text (one line).
struct Node {
  NodeId id = 0;
  std::string name;
  friend bool operator==(const Node&, const Node&) = default;
};

using EdgeKind = std::variant<LandmarkSegment, PathFollowingEdge>;

struct Edge {
  EdgeId id = 0;
  NodeId from = 0;
  NodeId to = 0;
  EdgeKind kind;
  friend bool operator==(const Edge&, const Edge&) = default;
};

// Thrown by TopologicalMap operations and validate() for a graph that breaks an invariant.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TopologicalMap {
 public:
  // Name of the descriptor the landmarks carry, stored in the index (e.g. "star_brief32").
  explicit TopologicalMap(std::string descriptor_type = "star_brief32");

  const std::string& descriptor_type() const { return descriptor_types_.front(); }
  void set_descriptor_type(std::string type);  // a one-channel map
  // Every descriptor channel, the first = descriptor_type(); each landmark segment holds
  // types.size() - 1 extra_channels. 1..4 names of [A-Za-z0-9_]+, no repeats.
  const std::vector<std::string>& descriptor_types() const { return descriptor_types_; }
  void set_descriptor_types(std::vector<std::string> types);

  NodeId add_node(std::string name = {});
  // Renames a place; throws MapError for an unknown id or a name of several lines. Uniqueness of
  // names is the caller's rule (name_problems()).
  void set_node_name(NodeId id, std::string name);
  // Adds a directed edge; throws MapError if a node is unknown or the edge content is invalid.
  EdgeId add_edge(NodeId from, NodeId to, EdgeKind kind);
  // Teach-and-replay convenience (thesis Ch. 5: a map is a chain of segments): adds a node
  // (and a start node if the map is empty) and an edge from the last added node to it.
  EdgeId append_edge(EdgeKind kind);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const Node& node(NodeId id) const;     // throws MapError if unknown
  const Edge& edge(EdgeId id) const;     // throws MapError if unknown
  Edge& edge(EdgeId id);
  std::vector<EdgeId> out_edges(NodeId id) const;
  // Edges in the order of the chain starting at the first node (following the only outgoing
  // edge of each node); throws MapError where the graph branches or loops before its end.
  std::vector<EdgeId> chain() const;

  // Used by the loader: inserts a node/edge with a given id (ids must be unique).
  void insert_node(Node node);
  void insert_edge(Edge edge);

  // Checks every invariant (unique ids, edge endpoints exist, finite lengths, landmark
  // k >= 1 and f <= g <= s, one landmark list per descriptor channel...); throws MapError
  // naming the edge/landmark and the reason.
  void validate() const;

  friend bool operator==(const TopologicalMap&, const TopologicalMap&) = default;

 private:
  void check_channels(const EdgeKind& kind, EdgeId id) const;  // extra_channels match descriptor_types_
  std::vector<std::string> descriptor_types_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  NodeId next_node_id_ = 0;
  EdgeId next_edge_id_ = 0;
};

// Checks one edge's content; throws MapError with `where` as prefix.
void validate_edge_kind(const EdgeKind& kind, const std::string& where);

// Names that a hybrid map (issue 13: places are addressed by name) must not have. validate() does
// not ask this: older (landmark-only) maps have unnamed nodes.
struct NameProblems {
  std::vector<NodeId> unnamed;                            // nodes with an empty name, in nodes() order
  std::map<std::string, std::vector<NodeId>> duplicates;  // a name held by several nodes -> those nodes
  bool any() const { return !unnamed.empty() || !duplicates.empty(); }
  // One line each: "nodes without a name: 1, 3", "name 'hall' is used by nodes 0, 4".
  std::vector<std::string> messages() const;
};
NameProblems name_problems(const TopologicalMap& map);

}  // namespace exabot::maps
