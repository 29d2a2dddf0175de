// pybind11 bindings of the feasibility core: factory_feasibility._core (re-exported by the
// Python package factory_feasibility). Cells are (x, y) tuples, 1-based; lengths in metres.
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "factory_feasibility/geometry.h"
#include "factory_feasibility/workspace.h"

namespace py = pybind11;
namespace ff = factory_feasibility;

namespace
{

using PyCell = std::pair<int, int>;

factory_geometry::Cell toCell(const PyCell& c)
{
  return factory_geometry::Cell{ c.first, c.second };
}

PyCell fromCell(const factory_geometry::Cell& c)
{
  return PyCell{ c.x, c.y };
}

std::vector<factory_geometry::Cell> toCells(const std::vector<PyCell>& cells)
{
  std::vector<factory_geometry::Cell> out;
  out.reserve(cells.size());
  for (const PyCell& c : cells)
  {
    out.push_back(toCell(c));
  }
  return out;
}

ff::RobotFootprint disc(double radius, double max_speed = 1.0, double max_accel = 1.0)
{
  ff::RobotFootprint robot;
  robot.radius_m = radius;
  robot.max_speed = max_speed;
  robot.max_accel = max_accel;
  return robot;
}

std::unique_ptr<ff::Workspace> makeWorkspace(int width, int height, double cell_size,
                                             const std::vector<PyCell>& obstacles, std::uint32_t seed,
                                             double max_planning_time, unsigned int max_iterations, bool simplify)
{
  ff::WorkspaceSettings settings;
  settings.width = width;
  settings.height = height;
  settings.cell_size_m = cell_size;
  settings.obstacles = toCells(obstacles);
  ff::PlannerSettings planner;
  planner.seed = seed;
  planner.max_planning_time_s = max_planning_time;
  planner.max_iterations = max_iterations;
  planner.simplify = simplify;
  return std::make_unique<ff::Workspace>(settings, planner);
}

}  // namespace

PYBIND11_MODULE(_core, m)
{
  m.doc() = "Motion feasibility of a team workspace (exact swept-disc geometry + OMPL RRT-Connect).";

  const ff::PlannerSettings defaults;
  m.attr("DEFAULT_SEED") = defaults.seed;

  m.def("trapezoid_time", &ff::trapezoidTime, py::arg("length"), py::arg("max_speed"), py::arg("max_accel"),
        "Rest-to-rest time [s] for a path of `length` [m] under speed [m/s] and acceleration [m/s^2] limits.");

  py::class_<ff::PathResult>(m, "PathResult", "A path between two cell centres.")
      .def_readonly("feasible", &ff::PathResult::feasible)
      .def_readonly("straight", &ff::PathResult::straight, "True if the straight segment is free (no sampling).")
      .def_readonly("budget_exhausted", &ff::PathResult::budget_exhausted,
                    "True if RRT-Connect hit its iteration/time bound without finding a path.")
      .def_readonly("length", &ff::PathResult::length_m, "[m] shortened path length; inf if infeasible.")
      .def_property_readonly(
          "waypoints",
          [](const ff::PathResult& r) {
            std::vector<std::pair<double, double>> out;
            for (const factory_geometry::Point2D& p : r.waypoints)
            {
              out.emplace_back(p.x, p.y);
            }
            return out;
          },
          "[(x, y), ...] in metres, workspace frame, from start to goal centre.")
      .def("__bool__", [](const ff::PathResult& r) { return r.feasible; })
      .def("__repr__", [](const ff::PathResult& r) {
        return "PathResult(feasible=" + std::string(r.feasible ? "True" : "False") +
               ", length=" + std::to_string(r.length_m) + ", waypoints=" + std::to_string(r.waypoints.size()) + ")";
      });

  py::class_<ff::Workspace>(m, "Workspace",
                            "One team workspace: W x H grid of cell_size [m], static obstacle cells,\n"
                            "perceived obstacles added at run time. Cells are (x, y), x = 1..W west to\n"
                            "east, y = 1..H south to north; cell centres at ((x-0.5)*cell, (y-0.5)*cell).\n"
                            "Cells outside the grid and non-positive radii raise ValueError.")
      .def(py::init(&makeWorkspace), py::arg("width"), py::arg("height"), py::arg("cell_size"),
           py::arg("obstacles") = std::vector<PyCell>(), py::arg("seed") = defaults.seed,
           py::arg("max_planning_time") = defaults.max_planning_time_s,
           py::arg("max_iterations") = defaults.max_iterations, py::arg("simplify") = defaults.simplify)
      .def_property_readonly("width", [](const ff::Workspace& w) { return w.settings().width; })
      .def_property_readonly("height", [](const ff::Workspace& w) { return w.settings().height; })
      .def_property_readonly("cell_size", [](const ff::Workspace& w) { return w.settings().cell_size_m; })
      .def_property_readonly("seed", [](const ff::Workspace& w) { return w.plannerSettings().seed; })
      .def_property_readonly(
          "obstacles",
          [](const ff::Workspace& w) {
            std::vector<PyCell> out;
            for (const factory_geometry::Cell& c : w.obstacleCells())
            {
              out.push_back(fromCell(c));
            }
            return out;
          },
          "Sorted static + perceived obstacle cells (the PRE facts).")
      .def(
          "cell_centre",
          [](const ff::Workspace& w, const PyCell& c) {
            const factory_geometry::Point2D p = w.cellCentre(toCell(c));
            return std::make_pair(p.x, p.y);
          },
          py::arg("cell"))
      .def(
          "is_obstacle", [](const ff::Workspace& w, const PyCell& c) { return w.isObstacleCell(toCell(c)); },
          py::arg("cell"))
      .def(
          "cell_free", [](const ff::Workspace& w, double r, const PyCell& c) { return w.cellFree(r, toCell(c)); },
          py::arg("radius"), py::arg("cell"), "The disc at the cell centre touches no wall or obstacle.")
      .def(
          "add_perceived_obstacle", [](ff::Workspace& w, const PyCell& c) { return w.addPerceivedObstacle(toCell(c)); },
          py::arg("cell"), "Add an occupied cell; False if it already was an obstacle. Flushes the cache.")
      .def(
          "add_perceived_box",
          [](ff::Workspace& w, double min_x, double min_y, double max_x, double max_y) {
            w.addPerceivedBox(ff::Box{ min_x, min_y, max_x, max_y });
          },
          py::arg("min_x"), py::arg("min_y"), py::arg("max_x"), py::arg("max_y"),
          "Add an axis-aligned obstacle box [m] in the workspace frame. Flushes the cache.")
      .def(
          "set_perceived_obstacles",
          [](ff::Workspace& w, const std::vector<PyCell>& cells) { return w.setPerceivedObstacles(toCells(cells)); },
          py::arg("cells"), "Replace the perceived cells (boxes stay); True if the set changed.")
      .def("clear_perceived_obstacles", &ff::Workspace::clearPerceivedObstacles)
      .def(
          "path_exists",
          [](ff::Workspace& w, double r, const PyCell& a, const PyCell& b) {
            return w.pathExists(disc(r), toCell(a), toCell(b));
          },
          py::arg("radius"), py::arg("from_cell"), py::arg("to_cell"), py::call_guard<py::gil_scoped_release>(),
          "Some collision-free path between the cell centres exists (straight, else RRT-Connect).")
      .def(
          "path",
          [](ff::Workspace& w, double r, const PyCell& a, const PyCell& b) {
            return w.plan(disc(r), toCell(a), toCell(b));
          },
          py::arg("radius"), py::arg("from_cell"), py::arg("to_cell"), py::call_guard<py::gil_scoped_release>(),
          "The PathResult behind path_exists.")
      .def(
          "straight_free",
          [](ff::Workspace& w, double r, const PyCell& a, const PyCell& b) {
            return w.straightSegmentFree(disc(r), toCell(a), toCell(b));
          },
          py::arg("radius"), py::arg("from_cell"), py::arg("to_cell"),
          "The straight move between the cell centres is collision free for the disc (exact).")
      .def(
          "move_feasible",
          [](ff::Workspace& w, double r, const PyCell& a, const PyCell& b) {
            return w.moveFeasible(disc(r), toCell(a), toCell(b));
          },
          py::arg("radius"), py::arg("from_cell"), py::arg("to_cell"),
          "DESIGN section 4 move rule: 8-neighbour, no obstacle cell, straight move free.")
      .def(
          "feasible_moves",
          [](ff::Workspace& w, double r) {
            std::vector<std::pair<PyCell, PyCell>> out;
            for (const auto& mv : w.feasibleMoves(disc(r)))
            {
              out.emplace_back(fromCell(mv.first), fromCell(mv.second));
            }
            return out;
          },
          py::arg("radius"), "All feasible 8-neighbour moves [((x1, y1), (x2, y2)), ...] (PRE).")
      .def(
          "time_estimate",
          [](ff::Workspace& w, double r, double v, double a, const PyCell& from, const PyCell& to) {
            return w.timeEstimate(disc(r, v, a), toCell(from), toCell(to));
          },
          py::arg("radius"), py::arg("max_speed"), py::arg("max_accel"), py::arg("from_cell"), py::arg("to_cell"),
          py::call_guard<py::gil_scoped_release>(),
          "Seconds along the shortened path, trapezoidal profile, rest to rest; inf if no path.")
      .def(
          "concurrent_collision",
          [](ff::Workspace& w, const std::vector<std::tuple<double, PyCell, PyCell>>& moves) {
            std::vector<ff::Move> in;
            for (const auto& mv : moves)
            {
              in.push_back(ff::Move{ std::get<0>(mv), toCell(std::get<1>(mv)), toCell(std::get<2>(mv)) });
            }
            return w.concurrentMotionCollides(in);
          },
          py::arg("moves"),
          "moves = [(radius, from_cell, to_cell), ...] moving straight over the same step;\n"
          "returns the index pairs (i, j), i < j, whose discs overlap at some time.")
      .def_property_readonly("stats",
                             [](const ff::Workspace& w) {
                               const ff::FeasibilityStats s = w.stats();
                               py::dict d;
                               d["checks"] = s.checks;
                               d["cache_hits"] = s.cache_hits;
                               d["cache_misses"] = s.cache_misses;
                               d["planner_runs"] = s.planner_runs;
                               d["planner_budget_exhausted"] = s.planner_budget_exhausted;
                               d["concurrent_checks"] = s.concurrent_checks;
                               d["invalidations"] = s.invalidations;
                               return d;
                             })
      .def("reset_stats", &ff::Workspace::resetStats)
      .def("clear_cache", &ff::Workspace::clearCache)
      .def(
          "query_seed",
          [](const ff::Workspace& w, double r, const PyCell& a, const PyCell& b) {
            return w.querySeed(r, toCell(a), toCell(b));
          },
          py::arg("radius"), py::arg("from_cell"), py::arg("to_cell"));
}
