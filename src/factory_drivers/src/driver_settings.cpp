#include "factory_drivers/driver_settings.h"

#include <cmath>

namespace factory_drivers
{
double TaskTimeouts::forKind(Task::Kind kind) const
{
  switch (kind)
  {
    case Task::Kind::MOVE: return move;
    case Task::Kind::CHANGE_TOOL: return change_tool;
    case Task::Kind::PROCESS: return process;
    case Task::Kind::CHARGE: return charge;
    case Task::Kind::STOP: return stop;
  }
  return move;
}

DriverSettings readDriverSettings(Params& p, const std::string& default_robot)
{
  DriverSettings ds;
  ds.robot = p.getString("robot", default_robot);
  ds.team = p.getString("team", "");
  MotionSettings& m = ds.motion;
  m.xy_tolerance = p.getDouble("motion/xy_tolerance", m.xy_tolerance);
  m.yaw_tolerance = p.getDouble("motion/yaw_tolerance", m.yaw_tolerance);
  m.max_speed = p.getDouble("motion/max_speed", m.max_speed);
  m.max_accel = p.getDouble("motion/max_accel", m.max_accel);
  m.max_yaw_rate = p.getDouble("motion/max_yaw_rate", m.max_yaw_rate);
  m.kp_xy = p.getDouble("motion/kp_xy", m.kp_xy);
  m.kp_yaw = p.getDouble("motion/kp_yaw", m.kp_yaw);
  m.control_period = 1.0 / p.getDouble("motion/control_rate", 1.0 / m.control_period);
  m.stall_timeout = p.getDouble("motion/stall_timeout", m.stall_timeout);
  m.stall_min_progress = p.getDouble("motion/stall_min_progress", m.stall_min_progress);
  m.pose_timeout = p.getDouble("motion/pose_timeout", m.pose_timeout);
  TaskTimeouts& t = ds.timeouts;
  t.move = p.getDouble("timeouts/move", t.move);
  t.change_tool = p.getDouble("timeouts/change_tool", t.change_tool);
  t.process = p.getDouble("timeouts/process", t.process);
  t.charge = p.getDouble("timeouts/charge", t.charge);
  t.stop = p.getDouble("timeouts/stop", t.stop);
  if (p.has("initial_pose"))
  {
    const std::vector<double> ip = p.getDoubles("initial_pose", {}, 3);
    ds.has_initial_pose = true;
    ds.initial_pose.x = ip[0];
    ds.initial_pose.y = ip[1];
    ds.initial_pose.yaw = ip[2];
  }
  const std::vector<double> slot = p.getDoubles("pit_stop_slot", { 0.0, 0.0 }, 2);
  if (!(std::abs(slot[0]) <= 1.0 && std::abs(slot[1]) <= 1.0))
    throw DriverConfigError(p.name("pit_stop_slot") +
                            " must be [x, y] in metres from the pit stop's centre, "
                            "each within +-1, found [" +
                            std::to_string(slot[0]) + ", " + std::to_string(slot[1]) + "]");
  ds.pit_stop_slot.x = slot[0];
  ds.pit_stop_slot.y = slot[1];
  return ds;
}

std::map<std::string, factory_geometry::WorkspaceGeometry> readWorkspaces(const Params& p)
{
  std::map<std::string, factory_geometry::WorkspaceGeometry> out;
  const YAML::Node all = p.node("workspaces");
  if (!all.IsDefined() || all.IsNull())
    return out;
  if (!all.IsMap())
    throw DriverConfigError(p.name("workspaces") +
                            " must map team names to {cell_size: m, origin: [x, y, yaw], size: [W, H]}");
  for (const auto& team : all)
  {
    const std::string name = team.first.as<std::string>();
    const std::string w = p.name("workspaces/" + name);
    if (!team.second.IsMap())
      throw DriverConfigError(w + " must be a map {cell_size: m, origin: [x, y, yaw], size: [W, H]}");
    factory_geometry::WorkspaceGeometry ws;
    for (const auto& field : team.second)
    {
      const std::string key = field.first.as<std::string>();
      if (key == "cell_size")
        ws.cell_size = Params::toDouble(field.second, w + "/cell_size");
      else if (key == "origin")
      {
        const std::vector<double> o = Params::toDoubles(field.second, w + "/origin");
        if (o.size() != 3)
          throw DriverConfigError(w + "/origin must be [x, y, yaw] in metres and radians, found " +
                                  std::to_string(o.size()) + " values");
        ws.origin_x = o[0];
        ws.origin_y = o[1];
        ws.origin_yaw = o[2];
      }
      else if (key == "size")
      {
        const std::vector<double> s = Params::toDoubles(field.second, w + "/size");
        if (s.size() != 2)
          throw DriverConfigError(w + "/size must be [W, H]");
        ws.width = static_cast<int>(s[0]);
        ws.height = static_cast<int>(s[1]);
      }
      else
        throw DriverConfigError(w + ": unknown key '" + key + "'; keys are cell_size, origin, size");
    }
    if (!(ws.cell_size > 0))
      throw DriverConfigError(w + "/cell_size must be > 0 m");
    out[name] = ws;
  }
  return out;
}

}  // namespace factory_drivers
