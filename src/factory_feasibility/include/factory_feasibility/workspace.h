// Motion feasibility on a team workspace (DESIGN section 4): exact swept-disc checks of
// straight holonomic moves, OMPL RRT-Connect path existence, trapezoidal time estimates and
// collision checks of concurrent straight moves, with a per-workspace result cache.
// ROS-free: settings come in as plain structs.
#ifndef FACTORY_FEASIBILITY_WORKSPACE_H
#define FACTORY_FEASIBILITY_WORKSPACE_H

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "factory_feasibility/geometry.h"
#include "factory_geometry/workspace_geometry.h"

namespace factory_feasibility
{

// Cells are factory_geometry::Cell, 1-based: x = 1..W west to east, y = 1..H south to north
// (DESIGN section 3); points are factory_geometry::Point2D in the workspace frame.

/// Static geometry of one team workspace. The grid spans [0, W*cell] x [0, H*cell] in the
/// workspace frame and its boundary is a wall.
struct WorkspaceSettings
{
  int width = 0;                                  // W: columns
  int height = 0;                                 // H: rows
  double cell_size_m = 0.5;                       // [m] edge length of one cell
  std::vector<factory_geometry::Cell> obstacles;  // static obstacle cells (each occupies its whole cell)
};

/// How the sampling-based planner is bounded and seeded.
struct PlannerSettings
{
  std::uint32_t seed = 20170529;        // base seed; every query derives its own seed from it
  double max_planning_time_s = 1.0;     // [s] wall-clock cap per RRT-Connect run (safety net)
  unsigned int max_iterations = 20000;  // RRT-Connect iterations per query (deterministic bound)
  bool simplify = true;                 // shorten RRT paths (OMPL simplifier + exact shortcutting)
  double tolerance_m = 1e-9;            // [m] clearance rounding: distance >= radius - tolerance is free
};

/// A holonomic disc robot.
struct RobotFootprint
{
  double radius_m = 0.15;   // [m]
  double max_speed = 0.25;  // [m/s]
  double max_accel = 0.5;   // [m/s^2]
};

/// One robot's straight move in a plan step; from == to is a robot that waits.
struct Move
{
  double radius_m = 0.15;  // [m]
  factory_geometry::Cell from;
  factory_geometry::Cell to;
};

/// Result of a path query between two cell centres.
struct PathResult
{
  bool feasible = false;
  bool straight = false;                             // the straight segment is free, no sampling was needed
  bool budget_exhausted = false;                     // RRT-Connect stopped at its iteration/time bound without a path
  double length_m = 0.0;                             // [m] length of the (shortened) path; +inf if infeasible
  std::vector<factory_geometry::Point2D> waypoints;  // from centre ... to centre, empty if infeasible
};

/// Counters of a workspace; every public query counts as one check.
struct FeasibilityStats
{
  std::uint64_t checks = 0;  // path, straight, time and move queries
  std::uint64_t cache_hits = 0;
  std::uint64_t cache_misses = 0;
  std::uint64_t planner_runs = 0;  // RRT-Connect invocations
  std::uint64_t planner_budget_exhausted = 0;
  std::uint64_t concurrent_checks = 0;  // pairs tested by concurrentMotionCollides
  std::uint64_t invalidations = 0;      // cache flushes caused by obstacle changes
};

class Workspace
{
public:
  /// Throws std::invalid_argument naming the bad field (non-positive size, obstacle outside).
  explicit Workspace(const WorkspaceSettings& settings, const PlannerSettings& planner = PlannerSettings());

  const WorkspaceSettings& settings() const { return settings_; }
  const PlannerSettings& plannerSettings() const { return planner_; }

  /// Centre of a cell in the workspace frame [m]: ((x - 0.5) * cell, (y - 0.5) * cell).
  factory_geometry::Point2D cellCentre(const factory_geometry::Cell& cell) const;
  bool insideGrid(const factory_geometry::Cell& cell) const;

  // --- Perceived obstacles (PRE). Any change flushes the cache. ---
  /// Adds an occupied cell; returns false if it was already an obstacle.
  bool addPerceivedObstacle(const factory_geometry::Cell& cell);
  /// Adds an arbitrary box [m] (e.g. a detected object that does not fill its cell).
  void addPerceivedBox(const Box& box);
  /// Replaces all perceived cells (boxes are kept); returns true if the set changed.
  bool setPerceivedObstacles(const std::vector<factory_geometry::Cell>& cells);
  /// Removes every perceived cell and box.
  void clearPerceivedObstacles();
  /// Static and perceived obstacle cells, sorted, without duplicates.
  std::vector<factory_geometry::Cell> obstacleCells() const;
  bool isObstacleCell(const factory_geometry::Cell& cell) const;
  std::vector<Box> obstacleBoxes() const;

  // --- Queries; cells outside the grid throw std::invalid_argument. ---
  /// True if the disc at the cell centre is inside the walls and clear of every obstacle.
  bool cellFree(double radius_m, const factory_geometry::Cell& cell) const;
  /// Exact check of the straight move between cell centres: the swept disc stays inside the
  /// walls and its segment keeps distance >= radius from every obstacle box.
  bool straightSegmentFree(const RobotFootprint& robot, const factory_geometry::Cell& from,
                           const factory_geometry::Cell& to);
  /// The DESIGN section 4 move rule: `to` is one of the 8 neighbours of `from` (or `from`
  /// itself), neither is an obstacle cell, and the straight move is free for the footprint
  /// (so a diagonal that cuts the corner of an obstacle is infeasible).
  bool moveFeasible(const RobotFootprint& robot, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  /// Some collision-free path exists (straight segment first, else OMPL RRT-Connect in R2).
  bool pathExists(const RobotFootprint& robot, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  /// The path behind pathExists, oriented from `from` to `to`.
  PathResult plan(const RobotFootprint& robot, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  /// Seconds to drive the shortened path rest to rest with the robot's trapezoidal profile;
  /// +inf if no path exists.
  double timeEstimate(const RobotFootprint& robot, const factory_geometry::Cell& from,
                      const factory_geometry::Cell& to);
  /// Pairs (i, j), i < j, of moves whose discs overlap at some time of the common interval
  /// [0, 1] when every robot moves linearly from its `from` to its `to` centre.
  std::vector<std::pair<std::size_t, std::size_t>> concurrentMotionCollides(const std::vector<Move>& moves);

  /// Every feasible move (moveFeasible) of the 8-neighbourhood, for PRE pre-computation.
  std::vector<std::pair<factory_geometry::Cell, factory_geometry::Cell>> feasibleMoves(const RobotFootprint& robot);

  FeasibilityStats stats() const;
  void resetStats();
  void clearCache();

  /// Seed used for the RRT-Connect run of one query (documented for reproducibility).
  std::uint32_t querySeed(double radius_m, const factory_geometry::Cell& from, const factory_geometry::Cell& to) const;

private:
  // Cache key: radius in micrometres and the unordered pair of cells (canonical order).
  using Key = std::tuple<long long, int, int, int, int>;

  void checkCell(const factory_geometry::Cell& cell, const char* what) const;
  /// Validates one single-robot query (throws std::invalid_argument) and counts it.
  void beginQuery(double radius_m, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  Key makeKey(double radius_m, const factory_geometry::Cell& a, const factory_geometry::Cell& b) const;
  bool pointFree(double radius_m, const factory_geometry::Point2D& p) const;
  bool segmentFree(double radius_m, const factory_geometry::Point2D& a, const factory_geometry::Point2D& b) const;
  PathResult computePath(double radius_m, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  PathResult cachedPath(double radius_m, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  bool cachedStraight(double radius_m, const factory_geometry::Cell& from, const factory_geometry::Cell& to);
  void rebuildBoxes();
  void invalidate();

  WorkspaceSettings settings_;
  factory_geometry::WorkspaceGeometry grid_;  // the grid in its own frame: cell centres, bounds
  PlannerSettings planner_;
  std::vector<factory_geometry::Cell> perceived_cells_;
  std::vector<Box> perceived_boxes_;
  std::vector<Box> boxes_;                // static cells + perceived cells + perceived boxes
  std::map<Key, PathResult> path_cache_;  // stored in canonical direction
  std::map<Key, bool> straight_cache_;
  FeasibilityStats stats_;
  mutable std::recursive_mutex mutex_;
};

}  // namespace factory_feasibility

#endif  // FACTORY_FEASIBILITY_WORKSPACE_H
