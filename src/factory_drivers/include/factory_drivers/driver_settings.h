// Settings every backend shares (the robot, its motion limits and task timeouts) and the
// workspace table, read from the driver's parameters.
#ifndef FACTORY_DRIVERS_DRIVER_SETTINGS_H
#define FACTORY_DRIVERS_DRIVER_SETTINGS_H

#include <map>
#include <string>

#include "factory_drivers/params.h"
#include "factory_drivers/task.h"
#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
struct MotionSettings
{
  double xy_tolerance = 0.03;        // [m]
  double yaw_tolerance = 0.10;       // [rad]
  double max_speed = 0.20;           // [m/s]
  double max_accel = 0.40;           // [m/s^2]
  double max_yaw_rate = 0.8;         // [rad/s]
  double kp_xy = 1.5;                // [1/s]
  double kp_yaw = 1.5;               // [1/s]
  double control_period = 0.05;      // [s]
  double stall_timeout = 2.0;        // [s] no progress for this long = stalled
  double stall_min_progress = 0.01;  // [m] what counts as progress
  double pose_timeout = 2.0;         // [s] a localisation fix older than this is dropped
};

struct TaskTimeouts
{
  double move = 30.0;         // [s]
  double change_tool = 20.0;  // [s]
  double process = 20.0;      // [s]
  double charge = 20.0;       // [s]
  double stop = 5.0;          // [s]
  double forKind(Task::Kind kind) const;
};

struct DriverSettings
{
  std::string robot;  // robot name (frame prefix)
  std::string team;   // team the robot starts in
  MotionSettings motion;
  TaskTimeouts timeouts;
  bool has_initial_pose = false;
  factory_geometry::Pose2D initial_pose;  // map; start of odometry if never localised
  // Where the robot parks in a pit stop that several robots share: [m] from the pit stop's
  // centre in the workspace frame ({0, 0}: the centre). Robots standing apart keep every tag in
  // the overhead camera's view; team_launcher gives each robot its own spot with cameras on.
  factory_geometry::Point2D pit_stop_slot;
};

// `robot` (default `default_robot`), `team`, `motion/…`, `timeouts/…`, `initial_pose`
// ([x, y, yaw] in map) and `pit_stop_slot` ([x, y] in m, each within +-1). DriverConfigError
// naming the parameter on a bad value.
DriverSettings readDriverSettings(Params& params, const std::string& default_robot);

// `workspaces: {<team>: {cell_size: m, origin: [x, y, yaw], size: [W, H]}}`; empty if unset.
std::map<std::string, factory_geometry::WorkspaceGeometry> readWorkspaces(const Params& params);

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_DRIVER_SETTINGS_H
