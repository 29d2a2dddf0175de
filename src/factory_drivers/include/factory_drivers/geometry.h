// Planar poses, twists and the team workspace geometry (DESIGN section 3).
#ifndef FACTORY_DRIVERS_GEOMETRY_H
#define FACTORY_DRIVERS_GEOMETRY_H

#include <string>

namespace factory_drivers
{
struct Pose2D
{
  double x = 0.0;    // [m]
  double y = 0.0;    // [m]
  double yaw = 0.0;  // [rad]
};

struct Twist2D
{
  double vx = 0.0;  // [m/s] body frame, forward
  double vy = 0.0;  // [m/s] body frame, left
  double wz = 0.0;  // [rad/s]
};

struct StampedPose
{
  Pose2D pose;
  double stamp = 0.0;  // [s]
};

// Geometry of `<team>/workspace` in map.
struct WorkspaceGeometry
{
  double cell_size = 0.5;   // [m]
  double origin_x = 0.0;    // [m]
  double origin_y = 0.0;    // [m]
  double origin_yaw = 0.0;  // [rad]
  int width = 0;            // columns; 0 = unknown (no bounds check)
  int height = 0;           // rows; 0 = unknown
};

// Wraps to (-pi, pi].
double normalizeAngle(double a);

// Centre of cell (x, y) in map: origin + R(yaw) * ((x - 0.5) * s, (y - 0.5) * s).
Pose2D cellCentre(const WorkspaceGeometry& ws, int x, int y);

// Cell containing a map point (1-based); may be outside the grid.
void cellOf(const WorkspaceGeometry& ws, double map_x, double map_y, int& x, int& y);

// a ∘ b and a⁻¹ for SE(2).
Pose2D compose(const Pose2D& a, const Pose2D& b);
Pose2D inverse(const Pose2D& a);

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_GEOMETRY_H
