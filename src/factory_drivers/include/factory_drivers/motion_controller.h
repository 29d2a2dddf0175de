// Holonomic go-to-point controller with speed, acceleration and yaw-rate limits; returns a
// body-frame twist.
#ifndef FACTORY_DRIVERS_MOTION_CONTROLLER_H
#define FACTORY_DRIVERS_MOTION_CONTROLLER_H

#include "factory_drivers/driver_settings.h"
#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
class MotionController
{
public:
  explicit MotionController(const MotionSettings& s) : s_(s) {}
  void reset() { last_vx_ = last_vy_ = 0.0; }
  factory_geometry::Twist2D compute(const factory_geometry::Pose2D& pose, const factory_geometry::Pose2D& target,
                                    double yaw_goal, double dt);
  bool reached(const factory_geometry::Pose2D& pose, const factory_geometry::Pose2D& target, double yaw_goal) const;

private:
  MotionSettings s_;
  double last_vx_ = 0.0, last_vy_ = 0.0;  // map frame
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_MOTION_CONTROLLER_H
