// Unit tests of the feasibility core (OMPL planning, exact checks, cache); no roscore.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "factory_feasibility/workspace.h"

using factory_feasibility::Box;
using factory_feasibility::Move;
using factory_feasibility::PathResult;
using factory_feasibility::PlannerSettings;
using factory_feasibility::RobotFootprint;
using factory_feasibility::Workspace;
using factory_feasibility::WorkspaceSettings;
using factory_geometry::Cell;

namespace
{

WorkspaceSettings grid(int w, int h, double cell, std::vector<Cell> obstacles = {})
{
  WorkspaceSettings s;
  s.width = w;
  s.height = h;
  s.cell_size_m = cell;
  s.obstacles = std::move(obstacles);
  return s;
}

RobotFootprint disc(double radius, double speed = 0.5, double accel = 0.5)
{
  RobotFootprint r;
  r.radius_m = radius;
  r.max_speed = speed;
  r.max_accel = accel;
  return r;
}

PlannerSettings fastPlanner()
{
  PlannerSettings p;
  p.max_iterations = 5000;
  p.max_planning_time_s = 2.0;
  return p;
}

/// 6 x 4 grid of 1 m cells split by a thin wall at x = 3 m with one gap of `gap_m` whose
/// lower edge is at y = 2.8 m (away from the straight line between the row-1 cells).
std::unique_ptr<Workspace> wallWithGap(double gap_m, const PlannerSettings& planner = fastPlanner())
{
  auto ws = std::make_unique<Workspace>(grid(6, 4, 1.0), planner);
  ws->addPerceivedBox(Box{ 2.9, 0.0, 3.1, 2.8 });
  ws->addPerceivedBox(Box{ 2.9, 2.8 + gap_m, 3.1, 4.0 });
  return ws;
}

bool containsPair(const std::vector<std::pair<std::size_t, std::size_t>>& pairs, std::size_t i, std::size_t j)
{
  return std::find(pairs.begin(), pairs.end(), std::make_pair(i, j)) != pairs.end();
}

}  // namespace

// --- corner cutting (DESIGN section 4) ---------------------------------------------------

TEST(CornerCutting, DiagonalPastObstacleCornerIsInfeasible)
{
  Workspace ws(grid(3, 3, 1.0, { { 2, 1 } }));
  for (double radius : { 0.01, 0.15, 0.3 })
  {
    EXPECT_FALSE(ws.straightSegmentFree(disc(radius), { 1, 1 }, { 2, 2 })) << "radius " << radius;
    EXPECT_FALSE(ws.straightSegmentFree(disc(radius), { 2, 2 }, { 1, 1 })) << "radius " << radius;
    EXPECT_FALSE(ws.moveFeasible(disc(radius), { 1, 1 }, { 2, 2 })) << "radius " << radius;
    EXPECT_FALSE(ws.moveFeasible(disc(radius), { 3, 1 }, { 2, 2 })) << "radius " << radius;
  }
  // A diagonal one row higher does not touch the obstacle.
  EXPECT_TRUE(ws.straightSegmentFree(disc(0.3), { 1, 2 }, { 2, 3 }));
  EXPECT_TRUE(ws.moveFeasible(disc(0.3), { 1, 2 }, { 2, 3 }));
  // Orthogonal moves next to the obstacle are fine.
  EXPECT_TRUE(ws.moveFeasible(disc(0.3), { 1, 1 }, { 1, 2 }));
  // Reaching (2,2) at all is possible around the corner, via (1,2): path_exists != straight.
  const PathResult detour = ws.plan(disc(0.3), { 1, 1 }, { 2, 2 });
  EXPECT_TRUE(detour.feasible);
  EXPECT_FALSE(detour.straight);
  EXPECT_GT(detour.length_m, std::sqrt(2.0));
}

TEST(CornerCutting, SweptDiscNotJustEndpoints)
{
  // A small perceived box near the middle of the diagonal (1,1)->(2,2) (line y = x): its
  // corner (1.2, 0.9) is 0.212 m from the line, both cell centres are > 0.6 m away.
  Workspace ws(grid(4, 4, 1.0));
  ws.addPerceivedBox(Box{ 1.2, 0.6, 1.4, 0.9 });
  EXPECT_TRUE(ws.cellFree(0.22, { 1, 1 }));
  EXPECT_TRUE(ws.cellFree(0.22, { 2, 2 }));
  EXPECT_TRUE(ws.straightSegmentFree(disc(0.21), { 1, 1 }, { 2, 2 }));
  EXPECT_FALSE(ws.straightSegmentFree(disc(0.22), { 1, 1 }, { 2, 2 }));
}

TEST(CornerCutting, MovesAroundCentralObstacle)
{
  Workspace ws(grid(3, 3, 1.0, { { 2, 2 } }));
  const auto moves = ws.feasibleMoves(disc(0.2));
  // Only the 8 orthogonal edges of the ring, both directions: every diagonal cuts a corner
  // of (2,2) or enters it.
  EXPECT_EQ(moves.size(), 16U);
  for (const auto& m : moves)
  {
    EXPECT_FALSE(m.first == Cell({ 2, 2 }) || m.second == Cell({ 2, 2 }));
    EXPECT_TRUE(m.first.x == m.second.x || m.first.y == m.second.y);
  }
}

TEST(Walls, BoundaryIsAWall)
{
  Workspace ws(grid(3, 3, 1.0));
  EXPECT_TRUE(ws.cellFree(0.5, { 1, 1 }));    // touching the wall is allowed
  EXPECT_FALSE(ws.cellFree(0.51, { 1, 1 }));  // overlapping it is not
  EXPECT_TRUE(ws.cellFree(0.51, { 2, 2 }));
  EXPECT_FALSE(ws.pathExists(disc(0.51), { 1, 1 }, { 2, 2 }));
}

// --- narrow passages (path_exists through OMPL) -------------------------------------------

TEST(NarrowPassage, GapNarrowerThanFootprintIsInfeasible)
{
  const auto ws_owner = wallWithGap(0.5);
  Workspace& ws = *ws_owner;  // diameter 0.6 m > gap 0.5 m
  const PathResult r = ws.plan(disc(0.3), { 1, 1 }, { 6, 1 });
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(std::isinf(r.length_m));
  EXPECT_TRUE(r.budget_exhausted);
  EXPECT_EQ(ws.stats().planner_runs, 1U);
}

TEST(NarrowPassage, GapWiderThanFootprintIsFeasible)
{
  const auto ws_owner = wallWithGap(0.8);
  Workspace& ws = *ws_owner;  // diameter 0.6 m < gap 0.8 m
  const PathResult r = ws.plan(disc(0.3), { 1, 1 }, { 6, 1 });
  ASSERT_TRUE(r.feasible);
  EXPECT_FALSE(r.straight);
  EXPECT_GT(r.length_m, 5.0);  // longer than the blocked straight line
  ASSERT_GE(r.waypoints.size(), 3U);
  EXPECT_DOUBLE_EQ(r.waypoints.front().x, 0.5);
  EXPECT_DOUBLE_EQ(r.waypoints.back().x, 5.5);
  // The path goes through the gap: some waypoint lies above y = 2.8 + 0.3 - tolerance... at least
  // the segment crossing x = 3 does so between y = 2.8 + r and 3.6 - r.
  bool crosses_in_gap = false;
  for (std::size_t i = 1; i < r.waypoints.size(); ++i)
  {
    const auto& a = r.waypoints[i - 1];
    const auto& b = r.waypoints[i];
    if ((a.x - 3.0) * (b.x - 3.0) <= 0.0 && a.x != b.x)
    {
      const double y = a.y + (3.0 - a.x) / (b.x - a.x) * (b.y - a.y);
      crosses_in_gap = y >= 3.1 - 1e-6 && y <= 3.3 + 1e-6;
    }
  }
  EXPECT_TRUE(crosses_in_gap);
  // The same gap is too narrow for a bigger robot.
  EXPECT_FALSE(ws.pathExists(disc(0.45), { 1, 1 }, { 6, 1 }));
}

TEST(NarrowPassage, PerceivedCellsCloseTheLastGap)
{
  Workspace ws(grid(5, 3, 1.0, { { 3, 1 } }), fastPlanner());
  const RobotFootprint robot = disc(0.3);
  const PathResult open = ws.plan(robot, { 1, 1 }, { 5, 1 });
  ASSERT_TRUE(open.feasible);
  EXPECT_TRUE(ws.addPerceivedObstacle({ 3, 2 }));
  EXPECT_FALSE(ws.addPerceivedObstacle({ 3, 2 }));  // already there
  const PathResult around = ws.plan(robot, { 1, 1 }, { 5, 1 });
  ASSERT_TRUE(around.feasible);
  EXPECT_GT(around.length_m, open.length_m);
  EXPECT_TRUE(ws.addPerceivedObstacle({ 3, 3 }));
  EXPECT_FALSE(ws.pathExists(robot, { 1, 1 }, { 5, 1 }));
  // Replacing the perceived set reopens the row.
  EXPECT_TRUE(ws.setPerceivedObstacles({ { 3, 3 } }));
  EXPECT_TRUE(ws.pathExists(robot, { 1, 1 }, { 5, 1 }));
  EXPECT_EQ(ws.obstacleCells().size(), 2U);
}

// --- concurrent straight moves (GREPL) -----------------------------------------------------

TEST(ConcurrentMotion, CrossingDiagonalsOfOneBlockCollide)
{
  Workspace ws(grid(3, 3, 0.5));
  const std::vector<Move> moves{ { 0.15, { 1, 1 }, { 2, 2 } }, { 0.15, { 2, 1 }, { 1, 2 } } };
  const auto pairs = ws.concurrentMotionCollides(moves);
  ASSERT_EQ(pairs.size(), 1U);
  EXPECT_TRUE(containsPair(pairs, 0, 1));
}

TEST(ConcurrentMotion, ParallelAndFollowingMovesDoNotCollide)
{
  Workspace ws(grid(3, 3, 0.5));
  EXPECT_TRUE(ws.concurrentMotionCollides({ { 0.15, { 1, 1 }, { 2, 1 } }, { 0.15, { 1, 2 }, { 2, 2 } } }).empty());
  EXPECT_TRUE(ws.concurrentMotionCollides({ { 0.15, { 1, 1 }, { 2, 1 } }, { 0.15, { 2, 1 }, { 3, 1 } } }).empty());
  // Parallel diagonals of neighbouring blocks keep 0.5 m apart.
  EXPECT_TRUE(ws.concurrentMotionCollides({ { 0.15, { 1, 1 }, { 2, 2 } }, { 0.15, { 2, 1 }, { 3, 2 } } }).empty());
}

TEST(ConcurrentMotion, FootprintAndSwapsMatter)
{
  Workspace ws(grid(3, 3, 0.5));
  // Parallel at 0.5 m: free for r = 0.2, overlapping for r = 0.3.
  EXPECT_TRUE(ws.concurrentMotionCollides({ { 0.2, { 1, 1 }, { 2, 1 } }, { 0.2, { 1, 2 }, { 2, 2 } } }).empty());
  EXPECT_EQ(ws.concurrentMotionCollides({ { 0.3, { 1, 1 }, { 2, 1 } }, { 0.3, { 1, 2 }, { 2, 2 } } }).size(), 1U);
  // Swap across an edge and a robot driving through a waiting one.
  const auto pairs = ws.concurrentMotionCollides({ { 0.15, { 1, 1 }, { 2, 1 } },
                                                   { 0.15, { 2, 1 }, { 1, 1 } },
                                                   { 0.15, { 1, 3 }, { 3, 3 } },
                                                   { 0.15, { 2, 3 }, { 2, 3 } } });
  EXPECT_EQ(pairs.size(), 2U);
  EXPECT_TRUE(containsPair(pairs, 0, 1));
  EXPECT_TRUE(containsPair(pairs, 2, 3));
  EXPECT_EQ(ws.stats().concurrent_checks, 1U + 1U + 6U);
}

// --- determinism ------------------------------------------------------------------------------

TEST(Determinism, SameAnswersAndLengthsInFreshWorkspaces)
{
  const auto a_owner = wallWithGap(0.8);
  Workspace& a = *a_owner;
  const PathResult first = a.plan(disc(0.3), { 1, 1 }, { 6, 1 });
  ASSERT_TRUE(first.feasible);

  // Fresh workspace, other queries first: the per-query seed does not depend on history.
  const auto b_owner = wallWithGap(0.8);
  Workspace& b = *b_owner;
  EXPECT_TRUE(b.pathExists(disc(0.3), { 1, 1 }, { 1, 4 }));
  EXPECT_FALSE(b.pathExists(disc(0.45), { 1, 1 }, { 6, 1 }));
  const PathResult second = b.plan(disc(0.3), { 1, 1 }, { 6, 1 });
  ASSERT_TRUE(second.feasible);
  EXPECT_EQ(first.length_m, second.length_m);  // bit-identical, not just close
  ASSERT_EQ(first.waypoints.size(), second.waypoints.size());
  for (std::size_t i = 0; i < first.waypoints.size(); ++i)
  {
    EXPECT_EQ(first.waypoints[i].x, second.waypoints[i].x);
    EXPECT_EQ(first.waypoints[i].y, second.waypoints[i].y);
  }

  // Recomputing after a cache flush gives the same path again.
  a.clearCache();
  EXPECT_EQ(a.plan(disc(0.3), { 1, 1 }, { 6, 1 }).length_m, first.length_m);
  EXPECT_EQ(a.stats().planner_runs, 2U);

  // The reverse direction shares the run: same length, reversed waypoints.
  const PathResult back = a.plan(disc(0.3), { 6, 1 }, { 1, 1 });
  EXPECT_EQ(back.length_m, first.length_m);
  EXPECT_EQ(back.waypoints.front().x, first.waypoints.back().x);
  EXPECT_EQ(a.stats().planner_runs, 2U);
  EXPECT_EQ(a.querySeed(0.3, { 1, 1 }, { 6, 1 }), b.querySeed(0.3, { 6, 1 }, { 1, 1 }));
}

TEST(Determinism, RepeatedTimeEstimatesAreIdentical)
{
  const auto a_owner = wallWithGap(0.8);
  Workspace& a = *a_owner;
  const auto b_owner = wallWithGap(0.8);
  Workspace& b = *b_owner;
  const double ta = a.timeEstimate(disc(0.3), { 1, 1 }, { 6, 1 });
  EXPECT_EQ(ta, a.timeEstimate(disc(0.3), { 1, 1 }, { 6, 1 }));
  EXPECT_EQ(ta, b.timeEstimate(disc(0.3), { 1, 1 }, { 6, 1 }));
}

// --- time estimates ---------------------------------------------------------------------------

TEST(TimeEstimate, FollowsTrapezoidOnStraightMoves)
{
  Workspace ws(grid(5, 3, 1.0));
  const RobotFootprint robot = disc(0.3, 0.5, 0.5);  // ramp distance v^2/a = 0.5 m
  // Cruise regime: L / v + v / a = 2 L + 1.
  EXPECT_NEAR(ws.timeEstimate(robot, { 1, 1 }, { 2, 1 }), 3.0, 1e-9);
  EXPECT_NEAR(ws.timeEstimate(robot, { 1, 1 }, { 3, 1 }), 5.0, 1e-9);
  EXPECT_NEAR(ws.timeEstimate(robot, { 1, 1 }, { 5, 1 }), 9.0, 1e-9);
  EXPECT_NEAR(ws.timeEstimate(robot, { 1, 1 }, { 2, 2 }), 2.0 * std::sqrt(2.0) + 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(ws.timeEstimate(robot, { 2, 2 }, { 2, 2 }), 0.0);
  // Triangle regime on small cells: 2 sqrt(L / a).
  Workspace small(grid(5, 3, 0.2));
  EXPECT_NEAR(small.timeEstimate(disc(0.05, 0.5, 0.5), { 1, 1 }, { 2, 1 }), 2.0 * std::sqrt(0.4), 1e-9);
  // Faster robot, shorter time.
  EXPECT_LT(ws.timeEstimate(disc(0.3, 1.0, 1.0), { 1, 1 }, { 5, 1 }), 9.0);
}

TEST(TimeEstimate, GrowsWithDistanceAndDetours)
{
  Workspace ws(grid(5, 3, 1.0, { { 3, 1 } }), fastPlanner());
  const RobotFootprint robot = disc(0.3, 0.5, 0.5);
  const double near = ws.timeEstimate(robot, { 1, 1 }, { 2, 1 });
  const double far = ws.timeEstimate(robot, { 1, 1 }, { 4, 2 });
  EXPECT_LT(near, far);
  // A detour costs the trapezoid time of its own length, more than the straight-line time.
  const PathResult detour = ws.plan(robot, { 1, 1 }, { 5, 1 });
  ASSERT_TRUE(detour.feasible);
  EXPECT_NEAR(ws.timeEstimate(robot, { 1, 1 }, { 5, 1 }), 2.0 * detour.length_m + 1.0, 1e-9);
  EXPECT_GT(ws.timeEstimate(robot, { 1, 1 }, { 5, 1 }), 9.0);
  // No path: infinite.
  ws.addPerceivedObstacle({ 3, 2 });
  ws.addPerceivedObstacle({ 3, 3 });
  EXPECT_TRUE(std::isinf(ws.timeEstimate(robot, { 1, 1 }, { 5, 1 })));
}

// --- cache and errors ---------------------------------------------------------------------------

TEST(Cache, HitsMissesAndInvalidation)
{
  Workspace ws(grid(5, 3, 1.0));
  const RobotFootprint robot = disc(0.3);
  EXPECT_TRUE(ws.pathExists(robot, { 1, 1 }, { 5, 3 }));
  EXPECT_TRUE(ws.pathExists(robot, { 1, 1 }, { 5, 3 }));
  EXPECT_TRUE(ws.pathExists(robot, { 5, 3 }, { 1, 1 }));      // symmetric key
  EXPECT_TRUE(ws.pathExists(disc(0.2), { 1, 1 }, { 5, 3 }));  // other radius: other key
  auto s = ws.stats();
  EXPECT_EQ(s.checks, 4U);
  EXPECT_EQ(s.cache_misses, 2U);
  EXPECT_EQ(s.cache_hits, 2U);
  EXPECT_EQ(s.planner_runs, 0U);  // straight lines, no sampling needed
  ws.addPerceivedObstacle({ 3, 2 });
  EXPECT_EQ(ws.stats().invalidations, 1U);
  EXPECT_TRUE(ws.pathExists(robot, { 1, 1 }, { 5, 3 }));
  EXPECT_EQ(ws.stats().cache_misses, 3U);
  ws.resetStats();
  EXPECT_EQ(ws.stats().checks, 0U);
}

TEST(Errors, BadInputIsRejectedWithAReason)
{
  EXPECT_THROW(Workspace(grid(0, 3, 1.0)), std::invalid_argument);
  EXPECT_THROW(Workspace(grid(3, 3, -1.0)), std::invalid_argument);
  try
  {
    Workspace ws(grid(5, 3, 1.0, { { 6, 1 } }));
    FAIL() << "obstacle outside the grid accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("(6,1)"), std::string::npos) << e.what();
  }
  Workspace ws(grid(5, 3, 1.0));
  EXPECT_THROW(ws.pathExists(disc(0.3), { 0, 1 }, { 2, 1 }), std::invalid_argument);
  EXPECT_THROW(ws.straightSegmentFree(disc(0.3), { 1, 1 }, { 2, 4 }), std::invalid_argument);
  EXPECT_THROW(ws.pathExists(disc(0.0), { 1, 1 }, { 2, 1 }), std::invalid_argument);
  EXPECT_THROW(ws.timeEstimate(disc(0.3, 0.0, 1.0), { 1, 1 }, { 2, 1 }), std::invalid_argument);
  EXPECT_THROW(ws.concurrentMotionCollides({ { 0.1, { 1, 1 }, { 9, 9 } } }), std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
