#include "factory_drivers/pose_estimator.h"

namespace factory_drivers
{
using factory_geometry::compose;
using factory_geometry::inverse;
using factory_geometry::normalizeAngle;
using factory_geometry::Pose2D;

void PoseEstimator::updateOdom(const Pose2D& odom_pose, double stamp)
{
  if (!odom_.empty() && stamp < odom_.back().stamp)
    return;  // out of order: the history stays sorted
  if (!odom_.empty() && stamp == odom_.back().stamp)
    odom_.back().pose = odom_pose;
  else
    odom_.push_back({ stamp, odom_pose });
  // Keep one entry at or before the window's start, so a fix inside the window interpolates.
  while (odom_.size() > 2 && odom_[1].stamp <= stamp - history_s_)
    odom_.pop_front();
  if (!has_anchor_)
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

bool PoseEstimator::odomAt(double stamp, Pose2D& out) const
{
  if (odom_.empty() || stamp < odom_.front().stamp)
    return false;
  if (stamp >= odom_.back().stamp)
  {
    out = odom_.back().pose;  // stood still since, or the fix is newer than the last odometry read
    return true;
  }
  size_t i = 1;
  while (odom_[i].stamp < stamp)
    ++i;
  const StampedOdom& a = odom_[i - 1];
  const StampedOdom& b = odom_[i];
  const double f = b.stamp > a.stamp ? (stamp - a.stamp) / (b.stamp - a.stamp) : 1.0;
  out.x = a.pose.x + f * (b.pose.x - a.pose.x);
  out.y = a.pose.y + f * (b.pose.y - a.pose.y);
  out.yaw = normalizeAngle(a.pose.yaw + f * normalizeAngle(b.pose.yaw - a.pose.yaw));
  return true;
}

bool PoseEstimator::updateLocalisation(const Pose2D& map_pose, double stamp)
{
  // The same (or an older) fix again is no news: re-anchoring odometry on it would pull a
  // moving robot back to where it was last seen (a camera that lost its tag keeps the last tf).
  if (has_loc_ && stamp <= loc_stamp_)
    return false;
  if (odom_.empty())
  {
    loc_ = map_pose;
    loc_stamp_ = stamp;
    has_loc_ = true;
    return true;
  }
  Pose2D odom_then;
  if (!odomAt(stamp, odom_then))
  {
    // Older than the odometry kept: where the robot was then is unknown. Only a first fix
    // (nothing better than the initial pose to anchor on) is taken, with the oldest odometry.
    if (has_loc_)
      return false;
    odom_then = odom_.front().pose;
  }
  loc_ = map_pose;
  loc_stamp_ = stamp;
  has_loc_ = true;
  map_from_odom_ = compose(map_pose, inverse(odom_then));
  has_anchor_ = true;
  return true;
}

bool PoseEstimator::estimate(Pose2D& out) const
{
  if (!odom_.empty() && has_anchor_)
  {
    out = compose(map_from_odom_, odom_.back().pose);
    return true;
  }
  if (has_loc_)  // no odometry: the last fix
  {
    out = loc_;
    return true;
  }
  if (has_initial_)
  {
    out = initial_;
    return true;
  }
  return false;
}

}  // namespace factory_drivers
