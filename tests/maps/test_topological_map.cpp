#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "exabot/maps/topological_map.hpp"

namespace exabot::maps {
namespace {

LandmarkSegment segment_with(double length_m, std::vector<Landmark> landmarks) {
  LandmarkSegment s;
  s.azimuth_rad = 0.5;
  s.length_m = length_m;
  s.landmarks = std::move(landmarks);
  return s;
}

TEST(TopologicalMap, GivenEmptyMapWhenAppendingEdgesThenItBuildsAChainOfBothKinds) {
  TopologicalMap map;
  const EdgeId a = map.append_edge(segment_with(2.0, {}));
  const EdgeId b = map.append_edge(PathFollowingEdge{12.5, {{"max_speed_mps", 0.3}}});
  const EdgeId c = map.append_edge(segment_with(1.0, {}));
  EXPECT_EQ(map.nodes().size(), 4U);
  EXPECT_EQ(map.chain(), (std::vector<EdgeId>{a, b, c}));
  EXPECT_TRUE(std::holds_alternative<PathFollowingEdge>(map.edge(b).kind));
  EXPECT_EQ(map.out_edges(map.edge(a).to), std::vector<EdgeId>{b});
  EXPECT_NO_THROW(map.validate());
}

TEST(TopologicalMap, GivenBranchingGraphWhenAskingForChainThenThrows) {
  TopologicalMap map;
  const NodeId n0 = map.add_node("hall");
  const NodeId n1 = map.add_node("door");
  const NodeId n2 = map.add_node("garden");
  map.add_edge(n0, n1, PathFollowingEdge{3.0, {}});
  map.add_edge(n0, n2, PathFollowingEdge{4.0, {}});
  EXPECT_EQ(map.out_edges(n0).size(), 2U);
  EXPECT_THROW((void)map.chain(), MapError);
}

TEST(TopologicalMap, GivenInvalidContentWhenAddingEdgesThenThrowsNamingTheReason) {
  TopologicalMap map;
  const NodeId n0 = map.add_node();
  const NodeId n1 = map.add_node();
  EXPECT_THROW(map.add_edge(n0, 99, PathFollowingEdge{1.0, {}}), MapError);
  EXPECT_THROW(map.add_edge(n0, n1, PathFollowingEdge{0.0, {}}), MapError);
  EXPECT_THROW(map.add_edge(n0, n1, PathFollowingEdge{1.0, {{"bad name", 1.0}}}), MapError);
  EXPECT_THROW(map.add_edge(n0, n1, PathFollowingEdge{1.0, {{"gain", NAN}}}), MapError);
  LandmarkSegment bad_azimuth = segment_with(1.0, {});
  bad_azimuth.azimuth_rad = 4.0;
  EXPECT_THROW(map.add_edge(n0, n1, bad_azimuth), MapError);
  Landmark beyond_end;
  beyond_end.first_distance_m = 0.5;
  beyond_end.last_distance_m = 1.5;  // g > s
  try {
    map.add_edge(n0, n1, segment_with(1.0, {Landmark{}, beyond_end}));
    FAIL() << "expected MapError";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("landmark 1"), std::string::npos) << e.what();
  }
  Landmark never_seen;
  never_seen.count = 0;
  EXPECT_THROW(map.add_edge(n0, n1, segment_with(1.0, {never_seen})), MapError);
  EXPECT_THROW(map.set_descriptor_type("has space"), MapError);
  EXPECT_TRUE(map.edges().empty());
}

}  // namespace
}  // namespace exabot::maps
