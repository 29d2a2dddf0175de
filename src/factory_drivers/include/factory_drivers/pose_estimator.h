// The robot's map pose: odometry chained to the last localisation fix (or the initial pose).
// A fix is matched with the odometry of its own stamp, not of its arrival: a camera's pose is
// a frame's age old when it comes (0.1-1 s under load), and anchoring it on the odometry of
// now would place a moving robot where it was then, so a move would stop short of or past its
// target by the distance driven meanwhile.
#ifndef FACTORY_DRIVERS_POSE_ESTIMATOR_H
#define FACTORY_DRIVERS_POSE_ESTIMATOR_H

#include <deque>

#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
class PoseEstimator
{
public:
  // history_s: how long odometry is kept to match a fix with its stamp; an older fix is dropped.
  explicit PoseEstimator(double history_s = 2.0) : history_s_(history_s) {}
  void setHistory(double history_s) { history_s_ = history_s; }
  void setInitialPose(const factory_geometry::Pose2D& map_pose)
  {
    initial_ = map_pose;
    has_initial_ = true;
  }
  void updateOdom(const factory_geometry::Pose2D& odom_pose, double stamp);
  // false if the fix was not taken: not newer than the last one, or older than the odometry kept.
  bool updateLocalisation(const factory_geometry::Pose2D& map_pose, double stamp);
  // false if there is neither a fix, nor odometry with an anchor, nor an initial pose.
  bool estimate(factory_geometry::Pose2D& out) const;

private:
  struct StampedOdom
  {
    double stamp;
    factory_geometry::Pose2D pose;
  };
  // The odometry at `stamp`, interpolated in the history (the newest one for a later stamp).
  bool odomAt(double stamp, factory_geometry::Pose2D& out) const;

  double history_s_;
  std::deque<StampedOdom> odom_;  // oldest first, stamps increasing
  bool has_initial_ = false, has_loc_ = false, has_anchor_ = false;
  factory_geometry::Pose2D initial_, loc_, map_from_odom_;
  double loc_stamp_ = 0.0;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_POSE_ESTIMATOR_H
