#include "factory_geometry/workspace_geometry.h"

#include <cmath>

namespace factory_geometry
{
bool operator==(const Cell& a, const Cell& b)
{
  return a.x == b.x && a.y == b.y;
}

bool operator!=(const Cell& a, const Cell& b)
{
  return !(a == b);
}

bool operator<(const Cell& a, const Cell& b)
{
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

std::string formatCell(const Cell& c)
{
  return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + ")";
}

double normalizeAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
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

Pose2D WorkspaceGeometry::origin() const
{
  Pose2D p;
  p.x = origin_x;
  p.y = origin_y;
  p.yaw = origin_yaw;
  return p;
}

bool WorkspaceGeometry::contains(const Cell& c) const
{
  if (width <= 0 || height <= 0)
    return true;
  return c.x >= 1 && c.x <= width && c.y >= 1 && c.y <= height;
}

Point2D WorkspaceGeometry::cellCentreLocal(const Cell& c) const
{
  Point2D p;
  p.x = (c.x - 0.5) * cell_size;
  p.y = (c.y - 0.5) * cell_size;
  return p;
}

Cell WorkspaceGeometry::cellAtLocal(double x, double y) const
{
  Cell c;
  c.x = static_cast<int>(std::floor(x / cell_size)) + 1;
  c.y = static_cast<int>(std::floor(y / cell_size)) + 1;
  return c;
}

Point2D WorkspaceGeometry::toMap(const Point2D& local) const
{
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  Point2D p;
  p.x = origin_x + c * local.x - s * local.y;
  p.y = origin_y + s * local.x + c * local.y;
  return p;
}

Point2D WorkspaceGeometry::toLocal(const Point2D& map) const
{
  const double dx = map.x - origin_x, dy = map.y - origin_y;
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  Point2D p;
  p.x = c * dx + s * dy;
  p.y = -s * dx + c * dy;
  return p;
}

Pose2D WorkspaceGeometry::cellCentre(const Cell& c) const
{
  const Point2D m = toMap(cellCentreLocal(c));
  Pose2D p;
  p.x = m.x;
  p.y = m.y;
  p.yaw = origin_yaw;
  return p;
}

Cell WorkspaceGeometry::cellAt(double map_x, double map_y) const
{
  Point2D m;
  m.x = map_x;
  m.y = map_y;
  const Point2D l = toLocal(m);
  return cellAtLocal(l.x, l.y);
}

}  // namespace factory_geometry
