#include "factory_drivers/motion_controller.h"

#include <algorithm>
#include <cmath>

namespace factory_drivers
{
using factory_geometry::normalizeAngle;
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;

Twist2D MotionController::compute(const Pose2D& pose, const Pose2D& target, double yaw_goal, double dt)
{
  const double ex = target.x - pose.x, ey = target.y - pose.y;
  const double d = std::hypot(ex, ey);
  double speed = std::min({ s_.max_speed, s_.kp_xy * d, std::sqrt(2.0 * s_.max_accel * d) });
  double vx = 0.0, vy = 0.0;
  if (d > 1e-6)
  {
    vx = speed * ex / d;
    vy = speed * ey / d;
  }
  // Acceleration limit on the map-frame velocity command.
  const double dvx = vx - last_vx_, dvy = vy - last_vy_;
  const double dv = std::hypot(dvx, dvy), dv_max = s_.max_accel * dt;
  if (dv > dv_max && dv > 0.0)
  {
    vx = last_vx_ + dvx * dv_max / dv;
    vy = last_vy_ + dvy * dv_max / dv;
  }
  last_vx_ = vx;
  last_vy_ = vy;
  double wz = s_.kp_yaw * normalizeAngle(yaw_goal - pose.yaw);
  wz = std::max(-s_.max_yaw_rate, std::min(s_.max_yaw_rate, wz));
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  Twist2D body;
  body.vx = c * vx + s * vy;
  body.vy = -s * vx + c * vy;
  body.wz = wz;
  return body;
}

bool MotionController::reached(const Pose2D& pose, const Pose2D& target, double yaw_goal) const
{
  return std::hypot(target.x - pose.x, target.y - pose.y) <= s_.xy_tolerance &&
         std::fabs(normalizeAngle(yaw_goal - pose.yaw)) <= s_.yaw_tolerance;
}

}  // namespace factory_drivers
