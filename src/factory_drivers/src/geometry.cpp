#include "factory_drivers/geometry.h"

#include <cmath>

namespace factory_drivers
{
double normalizeAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

Pose2D cellCentre(const WorkspaceGeometry& ws, int x, int y)
{
  const double lx = (x - 0.5) * ws.cell_size;
  const double ly = (y - 0.5) * ws.cell_size;
  const double c = std::cos(ws.origin_yaw), s = std::sin(ws.origin_yaw);
  Pose2D p;
  p.x = ws.origin_x + c * lx - s * ly;
  p.y = ws.origin_y + s * lx + c * ly;
  p.yaw = ws.origin_yaw;
  return p;
}

void cellOf(const WorkspaceGeometry& ws, double map_x, double map_y, int& x, int& y)
{
  const double dx = map_x - ws.origin_x, dy = map_y - ws.origin_y;
  const double c = std::cos(ws.origin_yaw), s = std::sin(ws.origin_yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  x = static_cast<int>(std::floor(lx / ws.cell_size)) + 1;
  y = static_cast<int>(std::floor(ly / ws.cell_size)) + 1;
}

Pose2D compose(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  Pose2D r;
  r.x = a.x + c * b.x - s * b.y;
  r.y = a.y + s * b.x + c * b.y;
  r.yaw = normalizeAngle(a.yaw + b.yaw);
  return r;
}

Pose2D inverse(const Pose2D& a)
{
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  Pose2D r;
  r.x = -(c * a.x + s * a.y);
  r.y = -(-s * a.x + c * a.y);
  r.yaw = normalizeAngle(-a.yaw);
  return r;
}

}  // namespace factory_drivers
