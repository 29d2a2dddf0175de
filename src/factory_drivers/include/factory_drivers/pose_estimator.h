// The robot's map pose from fresh localisation, else from odometry chained to the last
// localisation (or the initial pose).
#ifndef FACTORY_DRIVERS_POSE_ESTIMATOR_H
#define FACTORY_DRIVERS_POSE_ESTIMATOR_H

#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
class PoseEstimator
{
public:
  void setInitialPose(const factory_geometry::Pose2D& map_pose)
  {
    initial_ = map_pose;
    has_initial_ = true;
  }
  void updateOdom(const factory_geometry::Pose2D& odom_pose, double stamp);
  void updateLocalisation(const factory_geometry::Pose2D& map_pose, double stamp);
  // false if there is neither localisation nor (odometry + an anchor).
  bool estimate(double now, double pose_timeout, factory_geometry::Pose2D& out, bool& from_localisation) const;

private:
  bool has_initial_ = false, has_odom_ = false, has_loc_ = false, has_anchor_ = false;
  factory_geometry::Pose2D initial_, odom_, loc_, map_from_odom_;
  double odom_stamp_ = 0.0, loc_stamp_ = 0.0;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_POSE_ESTIMATOR_H
