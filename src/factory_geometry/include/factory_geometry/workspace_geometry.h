// Team workspace geometry (DESIGN section 3), the one home of the conversions
// between grid cells, the workspace frame `<team>/workspace` and `map`, and of the
// planar types (cells, points, poses, twists) that drivers, execution, feasibility
// and perception share.
//
// Cells are 1-based: x = 1..W west to east, y = 1..H south to north. Cell (x, y)
// covers [(x-1)*c, x*c) x [(y-1)*c, y*c) of the workspace frame, c = cell size.
// The workspace frame sits in map at `origin` (x, y, yaw), REP 103 units.
#ifndef FACTORY_GEOMETRY_WORKSPACE_GEOMETRY_H
#define FACTORY_GEOMETRY_WORKSPACE_GEOMETRY_H

#include <string>

namespace factory_geometry
{
struct Cell
{
  int x = 0;
  int y = 0;
};

bool operator==(const Cell& a, const Cell& b);
bool operator!=(const Cell& a, const Cell& b);
bool operator<(const Cell& a, const Cell& b);
// "(3,2)", as in plans and validator messages.
std::string formatCell(const Cell& c);

struct Point2D
{
  double x = 0.0;  // [m]
  double y = 0.0;  // [m]
};

struct Pose2D
{
  double x = 0.0;    // [m]
  double y = 0.0;    // [m]
  double yaw = 0.0;  // [rad]
};

// A planar velocity in the body frame of a robot (REP 103: x forward, y left).
struct Twist2D
{
  double vx = 0.0;  // [m/s]
  double vy = 0.0;  // [m/s]
  double wz = 0.0;  // [rad/s]
};

// Wraps to (-pi, pi].
double normalizeAngle(double a);
// a ∘ b and a⁻¹ in SE(2).
Pose2D compose(const Pose2D& a, const Pose2D& b);
Pose2D inverse(const Pose2D& a);

// One team's grid and where its workspace frame sits in map.
struct WorkspaceGeometry
{
  double cell_size = 0.5;   // [m]
  double origin_x = 0.0;    // [m] workspace frame in map
  double origin_y = 0.0;    // [m]
  double origin_yaw = 0.0;  // [rad]
  int width = 0;            // W columns; 0 = unknown (no bounds check)
  int height = 0;           // H rows; 0 = unknown

  Pose2D origin() const;
  // Whether the cell lies on the grid (always true while the size is unknown).
  bool contains(const Cell& c) const;

  // --- workspace frame ---
  // Centre of a cell: ((x - 0.5) * c, (y - 0.5) * c).
  Point2D cellCentreLocal(const Cell& c) const;
  // The cell containing a workspace-frame point; may be off the grid.
  Cell cellAtLocal(double x, double y) const;

  // --- map ---
  Point2D toMap(const Point2D& local) const;
  Point2D toLocal(const Point2D& map) const;
  // Centre of a cell in map, with the workspace's yaw.
  Pose2D cellCentre(const Cell& c) const;
  // The cell containing a map point; may be off the grid.
  Cell cellAt(double map_x, double map_y) const;
};

}  // namespace factory_geometry

#endif  // FACTORY_GEOMETRY_WORKSPACE_GEOMETRY_H
