// Exact 2-D geometry for the feasibility checks: points, axis-aligned boxes, distances of
// segments to boxes and of two linearly moving points. ROS-free and OMPL-free.
#ifndef FACTORY_FEASIBILITY_GEOMETRY_H
#define FACTORY_FEASIBILITY_GEOMETRY_H

#include "factory_geometry/workspace_geometry.h"

namespace factory_feasibility
{
// Points are factory_geometry::Point2D in the workspace frame [m].

/// An axis-aligned box in the workspace frame [m]; min <= max on both axes.
struct Box
{
  double min_x = 0.0;
  double min_y = 0.0;
  double max_x = 0.0;
  double max_y = 0.0;
};

double distance(const factory_geometry::Point2D& a, const factory_geometry::Point2D& b);

/// Euclidean distance from p to the closed box (0 inside).
double pointBoxDistance(const factory_geometry::Point2D& p, const Box& box);

/// Distance from p to the closed segment [a, b].
double pointSegmentDistance(const factory_geometry::Point2D& p, const factory_geometry::Point2D& a,
                            const factory_geometry::Point2D& b);

/// True if the closed segment [a, b] touches the closed box (Liang-Barsky clipping).
bool segmentIntersectsBox(const factory_geometry::Point2D& a, const factory_geometry::Point2D& b, const Box& box);

/// Minimum Euclidean distance between the closed segment [a, b] and the closed box.
/// A disc of radius r swept along [a, b] is free of the box iff this is >= r.
double segmentBoxDistance(const factory_geometry::Point2D& a, const factory_geometry::Point2D& b, const Box& box);

/// Minimum over t in [0, 1] of |p(t) - q(t)| for p(t) = p0 + t (p1 - p0) and
/// q(t) = q0 + t (q1 - q0): both points move linearly over the same interval (closed form).
/// If t_min is not null it receives the first time where the minimum is reached.
double minDistanceLinearMotion(const factory_geometry::Point2D& p0, const factory_geometry::Point2D& p1,
                               const factory_geometry::Point2D& q0, const factory_geometry::Point2D& q1,
                               double* t_min = nullptr);

/// Rest-to-rest time [s] to travel length_m [m] with a trapezoidal velocity profile limited
/// by max_speed [m/s] and max_accel [m/s^2] (a triangle when the speed limit is not reached).
double trapezoidTime(double length_m, double max_speed, double max_accel);

}  // namespace factory_feasibility

#endif  // FACTORY_FEASIBILITY_GEOMETRY_H
