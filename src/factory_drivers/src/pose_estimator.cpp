#include "factory_drivers/pose_estimator.h"

namespace factory_drivers
{
using factory_geometry::compose;
using factory_geometry::inverse;
using factory_geometry::Pose2D;

void PoseEstimator::updateOdom(const Pose2D& odom_pose, double stamp)
{
  odom_ = odom_pose;
  odom_stamp_ = stamp;
  const bool first = !has_odom_;
  has_odom_ = true;
  if (first && !has_anchor_)
  {
    // Anchor on the best map pose we have.
    Pose2D map_pose;
    if (has_loc_)
      map_pose = loc_;
    else if (has_initial_)
      map_pose = initial_;
    else
      return;
    map_from_odom_ = compose(map_pose, inverse(odom_pose));
    has_anchor_ = true;
  }
}

void PoseEstimator::updateLocalisation(const Pose2D& map_pose, double stamp)
{
  // The same (or an older) fix again is no news: re-anchoring odometry on it would pull a
  // moving robot back to where it was last seen (a camera that lost its tag keeps the last tf).
  if (has_loc_ && stamp <= loc_stamp_)
    return;
  loc_ = map_pose;
  loc_stamp_ = stamp;
  has_loc_ = true;
  if (has_odom_)
  {
    map_from_odom_ = compose(map_pose, inverse(odom_));
    has_anchor_ = true;
  }
}

bool PoseEstimator::estimate(double now, double pose_timeout, Pose2D& out, bool& from_localisation) const
{
  if (has_loc_ && now - loc_stamp_ <= pose_timeout)
  {
    out = loc_;
    from_localisation = true;
    return true;
  }
  from_localisation = false;
  if (has_odom_ && has_anchor_)
  {
    out = compose(map_from_odom_, odom_);
    return true;
  }
  if (has_loc_)  // stale localisation, no odometry: better than nothing
  {
    out = loc_;
    return true;
  }
  if (has_initial_ && !has_odom_)
  {
    out = initial_;
    return true;
  }
  return false;
}

}  // namespace factory_drivers
