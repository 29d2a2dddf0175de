// Helpers for the AprilTag side's ROS nodes (ar_localization, camera_node,
// mock_overhead_camera); the core libraries never include this.
#ifndef FACTORY_PERCEPTION_NODE_UTIL_H
#define FACTORY_PERCEPTION_NODE_UTIL_H

#include <ros/ros.h>

namespace factory_perception
{
// A FATAL at start-up goes out on /rosout before the node exits (rosout's connection and the
// log publisher's queue need a moment), so the operator's console and the bag have it.
inline void drainRosout()
{
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(1.0);
  while (ros::WallTime::now() < until)
  {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
}
}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_NODE_UTIL_H
