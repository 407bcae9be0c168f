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

PathGaussian valid_gaussian() {
  PathGaussian g;
  g.weight = 120.0;
  g.mean_hsv = {30.0, 100.0, 150.0};
  g.cov_hsv = {25.0, 2.0, -1.0, 2.0, 64.0, 3.0, -1.0, 3.0, 81.0};
  return g;
}

TEST(PathFollowingEdgeAppearance, GivenValidModelsAndAzimuthsThenTheyAreAccepted) {
  TopologicalMap map;
  PathGaussian edge_of_range = valid_gaussian();
  edge_of_range.mean_hsv[0] = 0.0;
  edge_of_range.cov_hsv = {};  // a zero covariance (one-colour segment) is allowed
  PathGaussian nearly_symmetric = valid_gaussian();
  nearly_symmetric.cov_hsv[1] = static_cast<double>(static_cast<float>(2.0000001));  // float32 round trip
  nearly_symmetric.cov_hsv[3] = 2.0000001;
  EXPECT_NO_THROW(map.append_edge(PathFollowingEdge{1.0, {}, {valid_gaussian(), edge_of_range, nearly_symmetric}, 0.0}));
  EXPECT_NO_THROW(map.append_edge(PathFollowingEdge{1.0, {}, std::vector<PathGaussian>(kMaxPathGaussians, valid_gaussian()),
                                                    std::numbers::pi}));
  EXPECT_NO_THROW(map.append_edge(PathFollowingEdge{1.0, {}, {}, -std::numbers::pi}));
  EXPECT_NO_THROW(map.validate());
}

TEST(PathFollowingEdgeAppearance, GivenABrokenElementThenMapErrorNamesTheEdgeAndElement) {
  using Edit = void (*)(PathGaussian&);
  const std::vector<std::pair<const char*, Edit>> edits = {
      {"weight zero", [](PathGaussian& g) { g.weight = 0.0; }},
      {"weight negative", [](PathGaussian& g) { g.weight = -3.0; }},
      {"weight nan", [](PathGaussian& g) { g.weight = NAN; }},
      {"weight inf", [](PathGaussian& g) { g.weight = INFINITY; }},
      {"hue 360", [](PathGaussian& g) { g.mean_hsv[0] = 360.0; }},
      {"hue negative", [](PathGaussian& g) { g.mean_hsv[0] = -0.5; }},
      {"saturation nan", [](PathGaussian& g) { g.mean_hsv[1] = NAN; }},
      {"value inf", [](PathGaussian& g) { g.mean_hsv[2] = INFINITY; }},
      {"cov nan", [](PathGaussian& g) { g.cov_hsv[5] = NAN; }},
      {"cov asymmetric", [](PathGaussian& g) { g.cov_hsv[2] = 5.0; }},
      {"cov diagonal negative", [](PathGaussian& g) { g.cov_hsv[8] = -1.0; }},
  };
  for (const auto& [what, edit] : edits) {
    TopologicalMap map;
    const NodeId a = map.add_node("a");
    const NodeId b = map.add_node("b");
    PathGaussian broken = valid_gaussian();
    edit(broken);
    try {
      map.add_edge(a, b, PathFollowingEdge{1.0, {}, {valid_gaussian(), broken}, std::nullopt});
      ADD_FAILURE() << what << ": accepted";
    } catch (const MapError& e) {
      EXPECT_NE(std::string(e.what()).find("edge 0, appearance element 1"), std::string::npos) << what << ": " << e.what();
    }
    EXPECT_TRUE(map.edges().empty()) << what;
  }
}

TEST(PathFollowingEdgeAppearance, GivenTooManyElementsOrABadEndAzimuthThenMapError) {
  TopologicalMap map;
  EXPECT_THROW(map.append_edge(PathFollowingEdge{1.0, {}, std::vector<PathGaussian>(kMaxPathGaussians + 1, valid_gaussian()),
                                                 std::nullopt}),
               MapError);
  for (double azimuth : {4.0, -3.2, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    EXPECT_THROW(map.append_edge(PathFollowingEdge{1.0, {}, {}, azimuth}), MapError) << azimuth;
  }
  EXPECT_TRUE(map.nodes().empty());
}

TEST(NameProblems, GivenUniqueNamesThenNoneElseEachEmptyAndDuplicateNameIsReported) {
  TopologicalMap map;
  map.add_node("hall");
  map.add_node("door");
  EXPECT_FALSE(name_problems(map).any());
  EXPECT_TRUE(name_problems(map).messages().empty());
  map.add_node("hall");  // id 2
  map.add_node("");      // id 3
  map.add_node("door");  // id 4
  map.add_node("hall");  // id 5
  map.add_node("");      // id 6
  const NameProblems problems = name_problems(map);
  EXPECT_TRUE(problems.any());
  EXPECT_EQ(problems.unnamed, (std::vector<NodeId>{3, 6}));
  EXPECT_EQ(problems.duplicates.size(), 2U);
  EXPECT_EQ(problems.messages(), (std::vector<std::string>{"nodes without a name: 3, 6", "name 'door' is used by nodes 1, 4",
                                                           "name 'hall' is used by nodes 0, 2, 5"}));
  EXPECT_NO_THROW(map.validate()) << "validate() stays lenient about names";
}

TEST(TopologicalMap, GivenANodeWhenRenamedThenOnlyItsNameChanges) {
  TopologicalMap map;
  const NodeId a = map.add_node("a");
  const NodeId b = map.add_node("b");
  map.add_edge(a, b, PathFollowingEdge{2.0, {}});
  map.set_node_name(b, "garden");
  EXPECT_EQ(map.node(b).name, "garden");
  EXPECT_EQ(map.node(a).name, "a");
  EXPECT_EQ(map.edges().front().to, b);
  EXPECT_THROW(map.set_node_name(7, "x"), MapError);
  EXPECT_THROW(map.set_node_name(a, "two\nlines"), MapError);
  EXPECT_EQ(map.node(a).name, "a");
}

}  // namespace
}  // namespace exabot::maps
