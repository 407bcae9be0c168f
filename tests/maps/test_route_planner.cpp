#include <gtest/gtest.h>

#include <numbers>

#include "exabot/maps/route_planner.hpp"

namespace exabot::maps {
namespace {

PathFollowingEdge path(double length_m) { return PathFollowingEdge{length_m, {}}; }

LandmarkSegment segment(double length_m) {
  LandmarkSegment s;
  s.length_m = length_m;
  return s;
}

// The diamond: hall -> door -> garden (3 + 4 = 7 m, path edges) and hall -> yard -> garden
// (2 + 6 = 8 m, landmark segments), plus a shortcut garden -> hall the other way round.
struct Diamond {
  TopologicalMap map;
  NodeId hall, door, yard, garden;
  EdgeId hall_door, door_garden, hall_yard, yard_garden, garden_hall;
  Diamond() {
    hall = map.add_node("hall");
    door = map.add_node("door");
    yard = map.add_node("yard");
    garden = map.add_node("garden");
    hall_door = map.add_edge(hall, door, path(3.0));
    door_garden = map.add_edge(door, garden, path(4.0));
    hall_yard = map.add_edge(hall, yard, segment(2.0));
    yard_garden = map.add_edge(yard, garden, segment(6.0));
    garden_hall = map.add_edge(garden, hall, path(0.5));
  }
};

TEST(RoutePlanner, GivenTwoRoutesThenTheShorterIsTaken) {
  const Diamond d;
  const auto route = plan_route(d.map, d.hall, d.garden);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->edges, (std::vector<EdgeId>{d.hall_door, d.door_garden}));
  EXPECT_EQ(route->nodes, (std::vector<NodeId>{d.hall, d.door, d.garden}));
  EXPECT_DOUBLE_EQ(route->length_m, 7.0);
}

TEST(RoutePlanner, GivenTheShortRouteBlockedThenTheLongerIsTaken) {
  const Diamond d;
  for (EdgeId blocked : {d.hall_door, d.door_garden}) {
    const auto route = plan_route(d.map, d.hall, d.garden, {blocked});
    ASSERT_TRUE(route) << "blocked " << blocked;
    EXPECT_EQ(route->edges, (std::vector<EdgeId>{d.hall_yard, d.yard_garden})) << "blocked " << blocked;
    EXPECT_EQ(route->nodes, (std::vector<NodeId>{d.hall, d.yard, d.garden}));
    EXPECT_DOUBLE_EQ(route->length_m, 8.0);
  }
  EXPECT_EQ(plan_route(d.map, d.hall, d.garden, {d.hall_door, d.yard_garden}), std::nullopt) << "both routes cut";
  EXPECT_TRUE(plan_route(d.map, d.hall, d.garden, {999})) << "ids the map does not hold are ignored";
}

TEST(RoutePlanner, GivenNoEdgeIntoTheGoalThenNoRoute) {
  Diamond d;
  const NodeId island = d.map.add_node("island");
  EXPECT_EQ(plan_route(d.map, d.hall, island), std::nullopt);
  EXPECT_EQ(plan_route(d.map, island, d.hall), std::nullopt);
}

TEST(RoutePlanner, GivenFromEqualsToThenAnEmptyRouteOfLengthZero) {
  const Diamond d;
  const auto route = plan_route(d.map, d.door, d.door);
  ASSERT_TRUE(route);
  EXPECT_TRUE(route->edges.empty());
  EXPECT_EQ(route->nodes, std::vector<NodeId>{d.door});
  EXPECT_EQ(route->length_m, 0.0);
}

TEST(RoutePlanner, GivenDirectedEdgesThenTheyAreNeverDrivenBackwards) {
  const Diamond d;
  // door -> hall only exists as door -> garden -> hall (4 + 0.5), never hall_door reversed.
  const auto back = plan_route(d.map, d.door, d.hall);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->edges, (std::vector<EdgeId>{d.door_garden, d.garden_hall}));
  EXPECT_DOUBLE_EQ(back->length_m, 4.5);
  EXPECT_EQ(plan_route(d.map, d.door, d.hall, {d.garden_hall}), std::nullopt) << "no way back against the edges";
  // A one-edge map: reachable one way only.
  TopologicalMap line;
  const NodeId a = line.add_node("a");
  const NodeId b = line.add_node("b");
  line.add_edge(a, b, path(1.0));
  EXPECT_TRUE(plan_route(line, a, b));
  EXPECT_EQ(plan_route(line, b, a), std::nullopt);
}

TEST(RoutePlanner, GivenEqualLengthsThenTheLowerEdgeIdsWinFirstEdgeFirst) {
  // Two 2 m routes a -> b -> d (edges 3, 0) and a -> c -> d (edges 1, 2): the first edge decides
  // (1 < 3), even though the other route's last edge has the lowest id of all.
  TopologicalMap map;
  const NodeId a = map.add_node("a");
  const NodeId b = map.add_node("b");
  const NodeId c = map.add_node("c");
  const NodeId d = map.add_node("d");
  map.insert_edge(Edge{3, a, b, path(1.0)});
  map.insert_edge(Edge{0, b, d, path(1.0)});
  map.insert_edge(Edge{1, a, c, path(1.0)});
  map.insert_edge(Edge{2, c, d, path(1.0)});
  const auto route = plan_route(map, a, d);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->edges, (std::vector<EdgeId>{1, 2}));
  EXPECT_EQ(route->nodes, (std::vector<NodeId>{a, c, d}));
  // Parallel edges of equal length between the same places: the lower id.
  map.insert_edge(Edge{7, c, d, path(1.0)});
  map.insert_edge(Edge{5, a, c, path(1.0)});
  EXPECT_EQ(plan_route(map, a, d)->edges, (std::vector<EdgeId>{1, 2}));
  // Same map, edges inserted in the opposite order: the same plan.
  TopologicalMap reversed;
  for (const Node& n : map.nodes()) reversed.insert_node(n);
  for (auto it = map.edges().rbegin(); it != map.edges().rend(); ++it) reversed.insert_edge(*it);
  EXPECT_EQ(plan_route(reversed, a, d), route);
  // A strictly shorter route still wins over lower ids.
  map.insert_edge(Edge{9, a, d, path(1.5)});
  EXPECT_EQ(plan_route(map, a, d)->edges, std::vector<EdgeId>{9});
}

TEST(RoutePlanner, GivenZeroLengthSegmentsAndLoopsThenTheRouteStaysSimple) {
  // a -> b (0 m), b -> a (0 m), b -> c (1 m), a self-loop at a (0 m).
  TopologicalMap map;
  const NodeId a = map.add_node("a");
  const NodeId b = map.add_node("b");
  const NodeId c = map.add_node("c");
  map.add_edge(a, a, segment(0.0));
  const EdgeId ab = map.add_edge(a, b, segment(0.0));
  map.add_edge(b, a, segment(0.0));
  const EdgeId bc = map.add_edge(b, c, path(1.0));
  const auto route = plan_route(map, a, c);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->edges, (std::vector<EdgeId>{ab, bc}));
  EXPECT_EQ(route->nodes, (std::vector<NodeId>{a, b, c}));
  EXPECT_DOUBLE_EQ(route->length_m, 1.0);
}

TEST(RoutePlanner, GivenAnUnknownNodeThenMapError) {
  const Diamond d;
  EXPECT_THROW((void)plan_route(d.map, 42, d.hall), MapError);
  EXPECT_THROW((void)plan_route(d.map, d.hall, 42), MapError);
}

TEST(RoutePlanner, EdgeLengthOfBothKindsAndFindNodeByName) {
  const Diamond d;
  EXPECT_EQ(edge_length_m(d.map.edge(d.hall_door)), 3.0);
  EXPECT_EQ(edge_length_m(d.map.edge(d.yard_garden)), 6.0);
  EXPECT_EQ(find_node(d.map, "yard"), d.yard);
  EXPECT_EQ(find_node(d.map, "nowhere"), std::nullopt);
  EXPECT_EQ(find_node(d.map, ""), std::nullopt);
  TopologicalMap twice;
  const NodeId first = twice.add_node("x");
  twice.add_node("x");
  EXPECT_EQ(find_node(twice, "x"), first) << "the first node with that name";
}

}  // namespace
}  // namespace exabot::maps
