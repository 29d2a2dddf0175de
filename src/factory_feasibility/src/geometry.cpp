#include "factory_feasibility/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace factory_feasibility
{
using factory_geometry::Point2D;

double distance(const Point2D& a, const Point2D& b)
{
  return std::hypot(a.x - b.x, a.y - b.y);
}

double pointBoxDistance(const Point2D& p, const Box& box)
{
  const double dx = std::max({ box.min_x - p.x, 0.0, p.x - box.max_x });
  const double dy = std::max({ box.min_y - p.y, 0.0, p.y - box.max_y });
  return std::hypot(dx, dy);
}

double pointSegmentDistance(const Point2D& p, const Point2D& a, const Point2D& b)
{
  const double vx = b.x - a.x;
  const double vy = b.y - a.y;
  const double len2 = vx * vx + vy * vy;
  double t = 0.0;
  if (len2 > 0.0)
  {
    t = std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / len2, 0.0, 1.0);
  }
  return std::hypot(a.x + t * vx - p.x, a.y + t * vy - p.y);
}

bool segmentIntersectsBox(const Point2D& a, const Point2D& b, const Box& box)
{
  // Clip the parameter interval [0, 1] against the four half-planes of the box.
  double t0 = 0.0;
  double t1 = 1.0;
  const double d[2] = { b.x - a.x, b.y - a.y };
  const double lo[2] = { box.min_x - a.x, box.min_y - a.y };
  const double hi[2] = { box.max_x - a.x, box.max_y - a.y };
  for (int axis = 0; axis < 2; ++axis)
  {
    if (d[axis] == 0.0)
    {
      if (lo[axis] > 0.0 || hi[axis] < 0.0)
      {
        return false;  // parallel to this slab and outside it
      }
      continue;
    }
    double enter = lo[axis] / d[axis];
    double leave = hi[axis] / d[axis];
    if (enter > leave)
    {
      std::swap(enter, leave);
    }
    t0 = std::max(t0, enter);
    t1 = std::min(t1, leave);
    if (t0 > t1)
    {
      return false;
    }
  }
  return true;
}

double segmentBoxDistance(const Point2D& a, const Point2D& b, const Box& box)
{
  if (segmentIntersectsBox(a, b, box))
  {
    return 0.0;
  }
  // Two disjoint convex sets in the plane: the minimum distance is reached at a vertex of one
  // of them, i.e. at a segment endpoint (against the box) or at a box corner (against the segment).
  double best = std::min(pointBoxDistance(a, box), pointBoxDistance(b, box));
  const Point2D corners[4] = {
    { box.min_x, box.min_y }, { box.max_x, box.min_y }, { box.max_x, box.max_y }, { box.min_x, box.max_y }
  };
  for (const Point2D& c : corners)
  {
    best = std::min(best, pointSegmentDistance(c, a, b));
  }
  return best;
}

double minDistanceLinearMotion(const Point2D& p0, const Point2D& p1, const Point2D& q0, const Point2D& q1,
                               double* t_min)
{
  // Relative position d(t) = d0 + t v; |d(t)|^2 is a convex quadratic in t.
  const double d0x = p0.x - q0.x;
  const double d0y = p0.y - q0.y;
  const double vx = (p1.x - p0.x) - (q1.x - q0.x);
  const double vy = (p1.y - p0.y) - (q1.y - q0.y);
  const double v2 = vx * vx + vy * vy;
  double t = 0.0;
  if (v2 > 0.0)
  {
    t = std::clamp(-(d0x * vx + d0y * vy) / v2, 0.0, 1.0);
  }
  if (t_min != nullptr)
  {
    *t_min = t;
  }
  return std::hypot(d0x + t * vx, d0y + t * vy);
}

double trapezoidTime(double length_m, double max_speed, double max_accel)
{
  if (!(max_speed > 0.0) || !(max_accel > 0.0))
  {
    throw std::invalid_argument("trapezoidTime: max_speed and max_accel must be > 0");
  }
  if (!(length_m > 0.0))
  {
    return 0.0;
  }
  // Distance needed to accelerate to max_speed and brake back to rest.
  const double ramp_m = max_speed * max_speed / max_accel;
  if (length_m >= ramp_m)
  {
    return length_m / max_speed + max_speed / max_accel;
  }
  return 2.0 * std::sqrt(length_m / max_accel);
}

}  // namespace factory_feasibility
