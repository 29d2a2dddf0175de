// Helpers for the perception ROS nodes (ar_localization, obstacle_detector, camera_node,
// mock_overhead_camera); the core libraries never include this.
#ifndef FACTORY_PERCEPTION_NODE_UTIL_H
#define FACTORY_PERCEPTION_NODE_UTIL_H

#include <memory>
#include <string>

#include <ros/ros.h>

#include "factory_geometry/run_store.h"
#include "factory_perception/team_workspace.h"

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

// The node's share of the scenario, `~scenario_yaml`: read once and deleted from the parameter
// server (docs/security.md), kept in the node's run store where a respawned process finds it
// (docs/reliability.md). Throws WorkspaceError when there is neither.
inline std::string readKeptShare(ros::NodeHandle& pnh)
{
  const std::string node = ros::this_node::getName();
  std::unique_ptr<factory_geometry::RunStore> store;
  try
  {
    store.reset(new factory_geometry::RunStore(factory_geometry::defaultRunStoreRoot(),
                                               ros::param::param<std::string>("/run_id", ""), node));
  }
  catch (const factory_geometry::RunStoreError& e)
  {
    ROS_WARN("%s: no share kept for a restart: %s", node.c_str(), e.what());
  }
  std::string given;
  const bool have = pnh.getParam("scenario_yaml", given);
  pnh.deleteParam("scenario_yaml");
  const KeptShare share = keepShare(have ? &given : nullptr, store.get(), pnh.resolveName("scenario_yaml"));
  if (!share.warning.empty())
    ROS_WARN("%s: %s", node.c_str(), share.warning.c_str());
  if (share.from_store)
    ROS_WARN("%s: restarted: its share of the scenario read back from %s", node.c_str(), store->path().c_str());
  return share.text;
}
}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_NODE_UTIL_H
