#include "factory_drivers/youbot_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace factory_drivers
{
using factory_geometry::Twist2D;

std::string validateOdometry(double x, double y, double yaw)
{
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
    return "odom pose is not finite (NaN or inf)";
  if (std::fabs(x) > 1e4 || std::fabs(y) > 1e4)
    return "odom pose is absurd (|x| or |y| > 10 km)";
  return "";
}

std::string validateJointState(const std::vector<std::string>& names, size_t positions)
{
  if (names.size() != positions)
    return "joint_states has " + std::to_string(names.size()) + " names but " + std::to_string(positions) +
           " positions (truncated message)";
  return "";
}

namespace
{
ArmPrimitive parsePrimitive(const YAML::Node& v, const std::string& where)
{
  if (!v.IsSequence())
    throw DriverConfigError(where + " must be a list of waypoints like {arm: [5 × rad], gripper: [l, r], dwell: s}");
  ArmPrimitive p;
  for (size_t i = 0; i < v.size(); ++i)
  {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const YAML::Node e = v[i];
    if (!e.IsMap())
      throw DriverConfigError(w + " must be a map {arm: [...], gripper: [...], dwell: s}, found " +
                              Params::describe(e));
    ArmWaypoint wp;
    for (const auto& kv : e)
    {
      const std::string key = kv.first.as<std::string>();
      if (key == "arm")
        wp.arm = Params::toDoubles(kv.second, w + ".arm");
      else if (key == "gripper")
        wp.gripper = Params::toDoubles(kv.second, w + ".gripper");
      else if (key == "dwell")
        wp.dwell = Params::toDouble(kv.second, w + ".dwell");
      else
        throw DriverConfigError(w + ": unknown key '" + key + "'; keys are arm, gripper, dwell");
    }
    p.push_back(wp);
  }
  return p;
}

void readSettings(const Params& p, YoubotSettings& s)
{
  s.joint_tolerance = p.getDouble("joint_tolerance", s.joint_tolerance);
  s.gripper_tolerance = p.getDouble("gripper_tolerance", s.gripper_tolerance);
  s.waypoint_timeout = p.getDouble("waypoint_timeout", s.waypoint_timeout);
  s.odom_timeout = p.getDouble("odom_timeout", s.odom_timeout);
  s.min_battery_v = p.getDouble("min_battery_v", s.min_battery_v);
  const YAML::Node primitives = p.node("primitives");
  if (!primitives.IsDefined() || primitives.IsNull())
  {
    if (s.primitives.empty())
      p.warn(p.name("primitives") + " not set: change_tool and process will be rejected");
    return;
  }
  if (!primitives.IsMap())
    throw DriverConfigError(p.name("primitives") + " must map names (change_tool, process/cut, …) to waypoint lists");
  for (const auto& kv : primitives)
  {
    const std::string name = kv.first.as<std::string>();
    if (kv.second.IsMap())  // nested: process: {cut: [...]}
    {
      for (const auto& sub : kv.second)
      {
        const std::string key = name + "/" + sub.first.as<std::string>();
        s.primitives[key] = parsePrimitive(sub.second, p.name("primitives/" + key));
      }
    }
    else
      s.primitives[name] = parsePrimitive(kv.second, p.name("primitives/" + name));
  }
}
}  // namespace

YoubotDriver::YoubotDriver(const YoubotSettings& settings, YoubotIo& io) : yb_(settings), yio_(io)
{
  checkSettings();
}

void YoubotDriver::checkSettings() const
{
  for (const auto& kv : yb_.primitives)
    for (size_t i = 0; i < kv.second.size(); ++i)
    {
      const ArmWaypoint& w = kv.second[i];
      if (!w.arm.empty() && w.arm.size() != yb_.arm_joints.size())
        throw DriverConfigError("youbot/primitives/" + kv.first + "[" + std::to_string(i) + "].arm has " +
                                std::to_string(w.arm.size()) + " values; give one per arm joint (" +
                                std::to_string(yb_.arm_joints.size()) + "), in radians");
      if (!w.gripper.empty() && w.gripper.size() != yb_.gripper_joints.size())
        throw DriverConfigError("youbot/primitives/" + kv.first + "[" + std::to_string(i) + "].gripper has " +
                                std::to_string(w.gripper.size()) + " values; give [left, right] in metres");
    }
}

void YoubotDriver::onInitialize(const Params& own)
{
  readSettings(own, yb_);
  checkSettings();
}

Health YoubotDriver::health() const
{
  StampedPose odom;
  if (!yio_.latestOdom(odom))
    return { ResultCode::LINK_LOST, "no odom received yet" };
  const double age = io_.now() - odom.stamp;
  if (age > yb_.odom_timeout)
  {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "no odom for %.1f s", age);
    return { ResultCode::LINK_LOST, buf };
  }
  std::string reason;
  double stamp = 0;
  if (yio_.lastMalformed(reason, stamp) && io_.now() - stamp <= yb_.odom_timeout)
    return { ResultCode::HARDWARE_ERROR, "malformed data: " + reason };
  double v = 0;
  if (yb_.min_battery_v > 0 && yio_.latestBattery(v) && v < yb_.min_battery_v)
    return { ResultCode::LOW_BATTERY, "battery low" };
  return {};
}

void YoubotDriver::checkHardware()
{
  const double now = io_.now();
  StampedPose odom;
  if (!yio_.latestOdom(odom))
    throw DriverFault(ResultCode::LINK_LOST,
                      "no odom from the youBot yet; is the youBot driver running and odom remapped to " +
                          settings_.robot + "/odom?");
  if (now - odom.stamp > yb_.odom_timeout)
  {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "youBot link lost: no odom for %.1f s (timeout ~youbot/odom_timeout %.1f s); "
                  "check the EtherCAT connection and the youBot driver",
                  now - odom.stamp, yb_.odom_timeout);
    throw DriverFault(ResultCode::LINK_LOST, buf);
  }
  std::string reason;
  double stamp = 0;
  if (yio_.lastMalformed(reason, stamp) && now - stamp <= yb_.odom_timeout)
    throw DriverFault(ResultCode::HARDWARE_ERROR, "youBot sends malformed data: " + reason);
  double v = 0;
  if (yb_.min_battery_v > 0 && yio_.latestBattery(v) && v < yb_.min_battery_v)
  {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "youBot battery at %.2f V, below ~youbot/min_battery_v %.2f V; recharge it", v,
                  yb_.min_battery_v);
    throw DriverFault(ResultCode::LOW_BATTERY, buf);
  }
}

void YoubotDriver::refreshOdometry()
{
  StampedPose odom;
  if (yio_.latestOdom(odom))
  {
    std::lock_guard<std::mutex> lock(estimator_mutex_);
    estimator_.updateOdom(odom.pose, odom.stamp);
  }
}

void YoubotDriver::commandVelocity(const Twist2D& body)
{
  yio_.sendBaseVelocity(body);
}

void YoubotDriver::stopMotion()
{
  yio_.sendBaseVelocity(Twist2D());
}

const ArmPrimitive* YoubotDriver::findPrimitive(const std::string& kind, const std::string& detail) const
{
  auto it = yb_.primitives.find(kind + "/" + detail);
  if (it != yb_.primitives.end())
    return &it->second;
  it = yb_.primitives.find(kind + "/default");
  if (it != yb_.primitives.end())
    return &it->second;
  it = yb_.primitives.find(kind);
  return it != yb_.primitives.end() ? &it->second : nullptr;
}

void YoubotDriver::runPrimitive(TaskContext& ctx, const ArmPrimitive& primitive, const std::string& name)
{
  for (size_t i = 0; i < primitive.size(); ++i)
  {
    const ArmWaypoint& w = primitive[i];
    const std::string doing = "arm: " + name + " waypoint " + std::to_string(i + 1) + "/" +
                              std::to_string(primitive.size());
    if (!w.arm.empty())
      yio_.sendArmPositions(yb_.arm_joints, w.arm);
    if (!w.gripper.empty())
      yio_.sendGripperPositions(yb_.gripper_joints, w.gripper);
    const double t0 = ctx.now();
    for (;;)
    {
      ctx.check(doing);
      checkHardware();
      std::map<std::string, double> q;
      double stamp = 0;
      std::string worst;
      double worst_err = 0, worst_q = 0, worst_goal = 0;
      bool reached = yio_.latestJoints(q, stamp);
      if (!reached)
        worst = "(no joint_states yet)";
      auto compare = [&](const std::vector<std::string>& names, const std::vector<double>& goal, double tol) {
        for (size_t j = 0; j < goal.size() && reached; ++j)
        {
          auto it = q.find(names[j]);
          if (it == q.end())
          {
            reached = false;
            worst = names[j] + " (missing in joint_states)";
            break;
          }
          const double err = std::fabs(it->second - goal[j]);
          if (err > tol)
          {
            reached = false;
            if (err > worst_err)
            {
              worst_err = err;
              worst = names[j];
              worst_q = it->second;
              worst_goal = goal[j];
            }
          }
        }
      };
      compare(yb_.arm_joints, w.arm, yb_.joint_tolerance);
      compare(yb_.gripper_joints, w.gripper, yb_.gripper_tolerance);
      ctx.feedback((i + (reached ? 1.0 : 0.5)) / primitive.size(), doing);
      if (reached)
        break;
      if (ctx.now() - t0 > yb_.waypoint_timeout)
      {
        char buf[200];
        std::snprintf(buf, sizeof(buf), "%s not reached after %.1f s: %s at %.3f, commanded %.3f", doing.c_str(),
                      yb_.waypoint_timeout, worst.c_str(), worst_q, worst_goal);
        throw DriverFault(ResultCode::STALLED, buf);
      }
      ctx.sleep(settings_.motion.control_period);
    }
    const double t1 = ctx.now();
    while (ctx.now() - t1 < w.dwell)
    {
      ctx.check(doing);
      ctx.sleep(settings_.motion.control_period);
    }
  }
}

void YoubotDriver::changeTool(TaskContext& ctx)
{
  const ArmPrimitive* p = findPrimitive("change_tool", ctx.task().tool);
  if (!p)
    throw DriverFault(ResultCode::INVALID_GOAL, "no arm primitive for change_tool " + ctx.task().tool +
                                                    "; define ~youbot/primitives/change_tool in the driver YAML");
  runPrimitive(ctx, *p, "change_tool " + ctx.task().tool);
}

void YoubotDriver::process(TaskContext& ctx)
{
  const ArmPrimitive* p = findPrimitive("process", ctx.task().stage);
  if (!p)
    throw DriverFault(ResultCode::INVALID_GOAL, "no arm primitive for process " + ctx.task().stage +
                                                    "; define ~youbot/primitives/process in the driver YAML");
  runPrimitive(ctx, *p, "process " + ctx.task().stage);
}

}  // namespace factory_drivers
