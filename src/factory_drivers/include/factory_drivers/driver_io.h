// What the ROS-free core needs from its host (the ROS node, or a test): clocks,
// localisation, the team workspaces and their pit stops.
#ifndef FACTORY_DRIVERS_DRIVER_IO_H
#define FACTORY_DRIVERS_DRIVER_IO_H

#include <functional>
#include <string>

#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
struct StampedPose
{
  factory_geometry::Pose2D pose;
  double stamp = 0.0;  // [s]
};

struct DriverIo
{
  std::function<double()> now;                     // [s]
  std::function<void(double)> sleep;               // [s]
  std::function<bool(StampedPose&)> localisation;  // map -> base_link, may be empty
  std::function<bool(const std::string& team, factory_geometry::WorkspaceGeometry&)> workspace;
  // The team's pit stop cell (the node reads the tf frame <team>/pit_stop); may be empty.
  std::function<bool(const std::string& team, factory_geometry::Cell&)> pit_stop;
};
DriverIo defaultIo();  // steady clock, no localisation, no workspaces

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_DRIVER_IO_H
