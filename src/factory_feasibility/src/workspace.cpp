#include "factory_feasibility/workspace.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace factory_feasibility
{
using factory_geometry::Cell;
using factory_geometry::formatCell;
using factory_geometry::Point2D;

namespace
{

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// OMPL's global seed can be set only once per process, before the first RNG exists; every
/// query additionally seeds its own sampler, planner and simplifier (see querySeed), so the
/// global seed only matters for OMPL internals we do not instantiate.
void initOmplOnce(std::uint32_t seed)
{
  static std::once_flag flag;
  std::call_once(flag, [seed]() {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  });
}

std::uint64_t splitMix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// A disc of one radius among the walls and boxes of a workspace: the exact geometry that
/// both our own checks and OMPL's validity checker / motion validator use.
struct DiscWorld
{
  double radius_m;
  double tolerance_m;
  double width_m;
  double height_m;
  const std::vector<Box>* boxes;

  bool pointFree(const Point2D& p) const
  {
    const double r = radius_m - tolerance_m;
    if (p.x < r || p.y < r || p.x > width_m - r || p.y > height_m - r)
    {
      return false;  // the boundary is a wall
    }
    for (const Box& box : *boxes)
    {
      if (pointBoxDistance(p, box) < r)
      {
        return false;
      }
    }
    return true;
  }

  bool segmentFree(const Point2D& a, const Point2D& b) const
  {
    // The free region inside the walls is a rectangle, hence convex: both endpoints inside
    // means the whole segment is inside.
    if (!pointFree(a) || !pointFree(b))
    {
      return false;
    }
    const double r = radius_m - tolerance_m;
    for (const Box& box : *boxes)
    {
      if (segmentBoxDistance(a, b, box) < r)
      {
        return false;
      }
    }
    return true;
  }
};

Point2D toPoint(const ob::State* state)
{
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return Point2D{ s->values[0], s->values[1] };
}

class DiscValidityChecker : public ob::StateValidityChecker
{
public:
  DiscValidityChecker(const ob::SpaceInformationPtr& si, const DiscWorld& world)
    : ob::StateValidityChecker(si), world_(world)
  {
  }

  bool isValid(const ob::State* state) const override { return world_.pointFree(toPoint(state)); }

private:
  DiscWorld world_;
};

/// Checks a straight motion with the exact swept-disc test instead of OMPL's default
/// discretised checking, so no thin obstacle or corner can be skipped.
class ExactMotionValidator : public ob::MotionValidator
{
public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const DiscWorld& world)
    : ob::MotionValidator(si), world_(world)
  {
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    const bool ok = world_.segmentFree(toPoint(s1), toPoint(s2));
    if (ok)
    {
      ++valid_;
    }
    else
    {
      ++invalid_;
    }
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override
  {
    if (checkMotion(s1, s2))
    {
      return true;
    }
    // Bisection for the largest free prefix; s1 is a tree state and hence valid.
    const Point2D a = toPoint(s1);
    const Point2D b = toPoint(s2);
    double lo = 0.0;
    double hi = 1.0;
    for (int i = 0; i < 40; ++i)
    {
      const double mid = 0.5 * (lo + hi);
      const Point2D m{ a.x + mid * (b.x - a.x), a.y + mid * (b.y - a.y) };
      if (world_.segmentFree(a, m))
      {
        lo = mid;
      }
      else
      {
        hi = mid;
      }
    }
    last_valid.second = lo;
    if (last_valid.first != nullptr)
    {
      si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    }
    return false;
  }

private:
  DiscWorld world_;
};

/// The three OMPL components that draw random numbers, each seeded per query.
class SeededSampler : public ob::RealVectorStateSampler
{
public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space)
  {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect
{
public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTConnect(si)
  {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier
{
public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si)
  {
    rng_.setLocalSeed(seed);
  }
};

double polylineLength(const std::vector<Point2D>& points)
{
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i)
  {
    length += distance(points[i - 1], points[i]);
  }
  return length;
}

/// Deterministic exact shortcutting: from each kept waypoint jump to the farthest later
/// waypoint that is reachable in a straight line.
std::vector<Point2D> shortcut(const DiscWorld& world, const std::vector<Point2D>& points)
{
  if (points.size() < 3)
  {
    return points;
  }
  std::vector<Point2D> out{ points.front() };
  std::size_t i = 0;
  while (i + 1 < points.size())
  {
    std::size_t next = i + 1;
    for (std::size_t j = points.size() - 1; j > i + 1; --j)
    {
      if (world.segmentFree(points[i], points[j]))
      {
        next = j;
        break;
      }
    }
    out.push_back(points[next]);
    i = next;
  }
  return out;
}

}  // namespace

Workspace::Workspace(const WorkspaceSettings& settings, const PlannerSettings& planner)
  : settings_(settings), planner_(planner)
{
  if (settings_.width <= 0 || settings_.height <= 0)
  {
    throw std::invalid_argument("workspace size: [" + std::to_string(settings_.width) + ", " +
                                std::to_string(settings_.height) + "] must be two positive integers");
  }
  if (!(settings_.cell_size_m > 0.0) || !std::isfinite(settings_.cell_size_m))
  {
    throw std::invalid_argument("workspace cell_size: " + std::to_string(settings_.cell_size_m) +
                                " must be a positive number of metres");
  }
  if (!(planner_.max_planning_time_s > 0.0) || planner_.max_iterations == 0)
  {
    throw std::invalid_argument("planner settings: max_planning_time and max_iterations must be > 0");
  }
  grid_.cell_size = settings_.cell_size_m;  // the workspace frame itself: origin 0
  grid_.width = settings_.width;
  grid_.height = settings_.height;
  for (const Cell& c : settings_.obstacles)
  {
    checkCell(c, "workspace obstacles");
  }
  std::sort(settings_.obstacles.begin(), settings_.obstacles.end());
  settings_.obstacles.erase(std::unique(settings_.obstacles.begin(), settings_.obstacles.end()),
                            settings_.obstacles.end());
  initOmplOnce(planner_.seed);
  rebuildBoxes();
}

Point2D Workspace::cellCentre(const Cell& cell) const
{
  return grid_.cellCentreLocal(cell);
}

bool Workspace::insideGrid(const Cell& cell) const
{
  return grid_.contains(cell);
}

void Workspace::checkCell(const Cell& cell, const char* what) const
{
  if (!insideGrid(cell))
  {
    throw std::invalid_argument(std::string(what) + ": cell " + formatCell(cell) + " is outside the " +
                                std::to_string(settings_.width) + "x" + std::to_string(settings_.height) +
                                " grid (x = 1.." + std::to_string(settings_.width) + ", y = 1.." +
                                std::to_string(settings_.height) + ")");
  }
}

// --- perceived obstacles ---------------------------------------------------------------

bool Workspace::addPerceivedObstacle(const Cell& cell)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  checkCell(cell, "perceived obstacle");
  if (isObstacleCell(cell))
  {
    return false;
  }
  perceived_cells_.push_back(cell);
  std::sort(perceived_cells_.begin(), perceived_cells_.end());
  rebuildBoxes();
  invalidate();
  return true;
}

void Workspace::addPerceivedBox(const Box& box)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!(box.min_x <= box.max_x) || !(box.min_y <= box.max_y))
  {
    throw std::invalid_argument("perceived box: min must not exceed max on either axis");
  }
  perceived_boxes_.push_back(box);
  rebuildBoxes();
  invalidate();
}

bool Workspace::setPerceivedObstacles(const std::vector<Cell>& cells)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<Cell> next;
  for (const Cell& c : cells)
  {
    checkCell(c, "perceived obstacle");
    if (!std::binary_search(settings_.obstacles.begin(), settings_.obstacles.end(), c))
    {
      next.push_back(c);
    }
  }
  std::sort(next.begin(), next.end());
  next.erase(std::unique(next.begin(), next.end()), next.end());
  if (next == perceived_cells_)
  {
    return false;
  }
  perceived_cells_ = next;
  rebuildBoxes();
  invalidate();
  return true;
}

void Workspace::clearPerceivedObstacles()
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (perceived_cells_.empty() && perceived_boxes_.empty())
  {
    return;
  }
  perceived_cells_.clear();
  perceived_boxes_.clear();
  rebuildBoxes();
  invalidate();
}

std::vector<Cell> Workspace::obstacleCells() const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<Cell> all = settings_.obstacles;
  all.insert(all.end(), perceived_cells_.begin(), perceived_cells_.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

bool Workspace::isObstacleCell(const Cell& cell) const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return std::binary_search(settings_.obstacles.begin(), settings_.obstacles.end(), cell) ||
         std::binary_search(perceived_cells_.begin(), perceived_cells_.end(), cell);
}

std::vector<Box> Workspace::obstacleBoxes() const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return boxes_;
}

void Workspace::rebuildBoxes()
{
  const double s = settings_.cell_size_m;
  boxes_.clear();
  for (const std::vector<Cell>* cells : { &settings_.obstacles, &perceived_cells_ })
  {
    for (const Cell& c : *cells)
    {
      boxes_.push_back(Box{ (c.x - 1) * s, (c.y - 1) * s, c.x * s, c.y * s });
    }
  }
  boxes_.insert(boxes_.end(), perceived_boxes_.begin(), perceived_boxes_.end());
}

void Workspace::invalidate()
{
  if (!path_cache_.empty() || !straight_cache_.empty())
  {
    ++stats_.invalidations;
  }
  path_cache_.clear();
  straight_cache_.clear();
}

// --- geometry helpers --------------------------------------------------------------------

bool Workspace::pointFree(double radius_m, const Point2D& p) const
{
  const DiscWorld world{ radius_m, planner_.tolerance_m, settings_.width * settings_.cell_size_m,
                         settings_.height * settings_.cell_size_m, &boxes_ };
  return world.pointFree(p);
}

bool Workspace::segmentFree(double radius_m, const Point2D& a, const Point2D& b) const
{
  const DiscWorld world{ radius_m, planner_.tolerance_m, settings_.width * settings_.cell_size_m,
                         settings_.height * settings_.cell_size_m, &boxes_ };
  return world.segmentFree(a, b);
}

Workspace::Key Workspace::makeKey(double radius_m, const Cell& a, const Cell& b) const
{
  const long long radius_um = std::llround(radius_m * 1e6);
  const Cell& lo = (b < a) ? b : a;
  const Cell& hi = (b < a) ? a : b;
  return Key{ radius_um, lo.x, lo.y, hi.x, hi.y };
}

std::uint32_t Workspace::querySeed(double radius_m, const Cell& from, const Cell& to) const
{
  const Key key = makeKey(radius_m, from, to);
  std::uint64_t h = splitMix64(planner_.seed);
  h = splitMix64(h ^ static_cast<std::uint64_t>(std::get<0>(key)));
  for (int v : { std::get<1>(key), std::get<2>(key), std::get<3>(key), std::get<4>(key) })
  {
    h = splitMix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(v)));
  }
  const auto seed = static_cast<std::uint32_t>(h >> 32);
  return seed == 0 ? 1 : seed;
}

namespace
{
void checkRadius(double radius_m)
{
  if (!(radius_m > 0.0) || !std::isfinite(radius_m))
  {
    throw std::invalid_argument("robot radius: " + std::to_string(radius_m) + " must be a positive number of metres");
  }
}
}  // namespace

// --- queries -------------------------------------------------------------------------------

bool Workspace::cellFree(double radius_m, const Cell& cell) const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  checkRadius(radius_m);
  checkCell(cell, "cell");
  return pointFree(radius_m, cellCentre(cell));
}

bool Workspace::cachedStraight(double radius_m, const Cell& from, const Cell& to)
{
  const Key key = makeKey(radius_m, from, to);
  const auto it = straight_cache_.find(key);
  if (it != straight_cache_.end())
  {
    ++stats_.cache_hits;
    return it->second;
  }
  ++stats_.cache_misses;
  const bool free = segmentFree(radius_m, cellCentre(from), cellCentre(to));
  straight_cache_.emplace(key, free);
  return free;
}

void Workspace::beginQuery(double radius_m, const Cell& from, const Cell& to)
{
  checkRadius(radius_m);
  checkCell(from, "from");
  checkCell(to, "to");
  ++stats_.checks;
}

bool Workspace::straightSegmentFree(const RobotFootprint& robot, const Cell& from, const Cell& to)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  beginQuery(robot.radius_m, from, to);
  return cachedStraight(robot.radius_m, from, to);
}

bool Workspace::moveFeasible(const RobotFootprint& robot, const Cell& from, const Cell& to)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  beginQuery(robot.radius_m, from, to);
  if (std::abs(from.x - to.x) > 1 || std::abs(from.y - to.y) > 1)
  {
    return false;
  }
  if (isObstacleCell(from) || isObstacleCell(to))
  {
    return false;
  }
  return cachedStraight(robot.radius_m, from, to);
}

std::vector<std::pair<Cell, Cell>> Workspace::feasibleMoves(const RobotFootprint& robot)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<std::pair<Cell, Cell>> moves;
  for (int x = 1; x <= settings_.width; ++x)
  {
    for (int y = 1; y <= settings_.height; ++y)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        for (int dy = -1; dy <= 1; ++dy)
        {
          const Cell from{ x, y };
          const Cell to{ x + dx, y + dy };
          if ((dx != 0 || dy != 0) && insideGrid(to) && moveFeasible(robot, from, to))
          {
            moves.emplace_back(from, to);
          }
        }
      }
    }
  }
  return moves;
}

PathResult Workspace::computePath(double radius_m, const Cell& from, const Cell& to)
{
  PathResult result;
  result.length_m = kInfinity;
  const DiscWorld world{ radius_m, planner_.tolerance_m, settings_.width * settings_.cell_size_m,
                         settings_.height * settings_.cell_size_m, &boxes_ };
  const Point2D a = cellCentre(from);
  const Point2D b = cellCentre(to);
  if (!world.pointFree(a) || !world.pointFree(b))
  {
    return result;
  }
  if (world.segmentFree(a, b))
  {
    result.feasible = true;
    result.straight = true;
    result.length_m = distance(a, b);
    result.waypoints = { a, b };
    return result;
  }

  // Holonomic disc: configuration space R2 (orientation does not change the footprint).
  const std::uint32_t seed = querySeed(radius_m, from, to);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, 0.0);
  bounds.setHigh(0, world.width_m);
  bounds.setLow(1, 0.0);
  bounds.setHigh(1, world.height_m);
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) -> ob::StateSamplerPtr { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<DiscValidityChecker>(si, world));
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, world));
  si->setup();

  ob::ScopedState<> start(space);
  ob::ScopedState<> goal(space);
  start[0] = a.x;
  start[1] = a.y;
  goal[0] = b.x;
  goal[1] = b.y;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<SeededRRTConnect>(si, seed);
  planner->setProblemDefinition(pdef);
  planner->setup();

  // The iteration bound makes the outcome reproducible; the clock is only a safety net.
  unsigned int iterations = 0;
  const unsigned int max_iterations = planner_.max_iterations;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(planner_.max_planning_time_s));
  const ob::PlannerTerminationCondition ptc([&iterations, max_iterations, deadline]() {
    return ++iterations > max_iterations || std::chrono::steady_clock::now() > deadline;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  ++stats_.planner_runs;
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution())
  {
    result.budget_exhausted = true;
    ++stats_.planner_budget_exhausted;
    return result;
  }

  auto& path = static_cast<og::PathGeometric&>(*pdef->getSolutionPath());
  if (planner_.simplify)
  {
    SeededSimplifier simplifier(si, seed);
    simplifier.simplifyMax(path);
  }
  std::vector<Point2D> points;
  points.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
  {
    points.push_back(toPoint(path.getState(i)));
  }
  // Pin the exact cell centres at both ends (the simplifier never moves them, but be explicit).
  points.front() = a;
  points.back() = b;
  if (planner_.simplify)
  {
    points = shortcut(world, points);
  }
  result.feasible = true;
  result.waypoints = points;
  result.length_m = polylineLength(points);
  return result;
}

PathResult Workspace::cachedPath(double radius_m, const Cell& from, const Cell& to)
{
  // Stored in canonical direction (lower cell first) so that both directions share one
  // planner run, one seed and one length.
  const bool reversed = to < from;
  const Cell& lo = reversed ? to : from;
  const Cell& hi = reversed ? from : to;
  const Key key = makeKey(radius_m, lo, hi);
  auto it = path_cache_.find(key);
  if (it != path_cache_.end())
  {
    ++stats_.cache_hits;
  }
  else
  {
    ++stats_.cache_misses;
    it = path_cache_.emplace(key, computePath(radius_m, lo, hi)).first;
  }
  PathResult result = it->second;
  if (reversed)
  {
    std::reverse(result.waypoints.begin(), result.waypoints.end());
  }
  return result;
}

bool Workspace::pathExists(const RobotFootprint& robot, const Cell& from, const Cell& to)
{
  return plan(robot, from, to).feasible;
}

PathResult Workspace::plan(const RobotFootprint& robot, const Cell& from, const Cell& to)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  beginQuery(robot.radius_m, from, to);
  return cachedPath(robot.radius_m, from, to);
}

double Workspace::timeEstimate(const RobotFootprint& robot, const Cell& from, const Cell& to)
{
  if (!(robot.max_speed > 0.0) || !(robot.max_accel > 0.0))
  {
    throw std::invalid_argument("time estimate: max_speed and max_accel must be > 0");
  }
  const PathResult path = plan(robot, from, to);
  if (!path.feasible)
  {
    return kInfinity;
  }
  return trapezoidTime(path.length_m, robot.max_speed, robot.max_accel);
}

std::vector<std::pair<std::size_t, std::size_t>> Workspace::concurrentMotionCollides(const std::vector<Move>& moves)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<Point2D> starts;
  std::vector<Point2D> ends;
  for (std::size_t i = 0; i < moves.size(); ++i)
  {
    checkRadius(moves[i].radius_m);
    const std::string where = "moves[" + std::to_string(i) + "]";
    checkCell(moves[i].from, (where + ".from").c_str());
    checkCell(moves[i].to, (where + ".to").c_str());
    starts.push_back(cellCentre(moves[i].from));
    ends.push_back(cellCentre(moves[i].to));
  }
  ++stats_.checks;
  std::vector<std::pair<std::size_t, std::size_t>> collisions;
  for (std::size_t i = 0; i < moves.size(); ++i)
  {
    for (std::size_t j = i + 1; j < moves.size(); ++j)
    {
      ++stats_.concurrent_checks;
      const double d = minDistanceLinearMotion(starts[i], ends[i], starts[j], ends[j]);
      if (d < moves[i].radius_m + moves[j].radius_m - planner_.tolerance_m)
      {
        collisions.emplace_back(i, j);
      }
    }
  }
  return collisions;
}

FeasibilityStats Workspace::stats() const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return stats_;
}

void Workspace::resetStats()
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  stats_ = FeasibilityStats();
}

void Workspace::clearCache()
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  path_cache_.clear();
  straight_cache_.clear();
}

}  // namespace factory_feasibility
