#include "factory_drivers/mock_driver.h"

#include <algorithm>
#include <cmath>

namespace factory_drivers
{
using factory_geometry::normalizeAngle;
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;

void MockDriver::onInitialize(const Params& own)
{
  mock_.speed_factor = own.getDouble("speed_factor", mock_.speed_factor);
  mock_.action_duration = own.getDouble("action_duration", mock_.action_duration);
  mock_.link_down = own.getBool("link_down", mock_.link_down);
  mock_.low_battery = own.getBool("low_battery", mock_.low_battery);
  mock_.can_charge = own.getBool("can_charge", mock_.can_charge);
  mock_.can_manipulate = own.getBool("can_manipulate", mock_.can_manipulate);
  last_ = io_.now();
  std::lock_guard<std::mutex> lock(estimator_mutex_);
  estimator_.updateOdom(odom_, last_);
}

Health MockDriver::health() const
{
  if (mock_.link_down)
    return { ResultCode::LINK_LOST, "mock link down (fault injected)" };
  if (mock_.low_battery)
    return { ResultCode::LOW_BATTERY, "mock battery low (fault injected)" };
  return {};
}

bool MockDriver::odometry(Pose2D& pose, Twist2D& twist) const
{
  std::lock_guard<std::mutex> lock(sim_mutex_);
  pose = odom_;
  twist = command_;
  twist.vx *= mock_.speed_factor;
  twist.vy *= mock_.speed_factor;
  twist.wz *= mock_.speed_factor;
  return true;
}

void MockDriver::checkHardware()
{
  if (mock_.link_down)
    throw DriverFault(ResultCode::LINK_LOST, "mock link down (fault ~mock/link_down)");
  if (mock_.low_battery)
    throw DriverFault(ResultCode::LOW_BATTERY, "mock battery low (fault ~mock/low_battery)");
}

void MockDriver::integrate()
{
  const double now = io_.now();
  std::lock_guard<std::mutex> lock(sim_mutex_);
  const double dt = std::max(0.0, std::min(0.5, now - last_));
  last_ = now;
  const double f = mock_.speed_factor;
  const double c = std::cos(odom_.yaw), s = std::sin(odom_.yaw);
  odom_.x += (c * command_.vx - s * command_.vy) * f * dt;
  odom_.y += (s * command_.vx + c * command_.vy) * f * dt;
  odom_.yaw = normalizeAngle(odom_.yaw + command_.wz * f * dt);
}

void MockDriver::refreshOdometry()
{
  integrate();
  Pose2D p;
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    p = odom_;
  }
  std::lock_guard<std::mutex> lock(estimator_mutex_);
  estimator_.updateOdom(p, io_.now());
}

void MockDriver::commandVelocity(const Twist2D& body)
{
  integrate();
  std::lock_guard<std::mutex> lock(sim_mutex_);
  command_ = body;
}

void MockDriver::stopMotion()
{
  integrate();
  std::lock_guard<std::mutex> lock(sim_mutex_);
  command_ = Twist2D();
}

void MockDriver::wait(TaskContext& ctx, const std::string& doing)
{
  const double t0 = ctx.now();
  for (;;)
  {
    ctx.check(doing);
    const double e = ctx.now() - t0;
    ctx.feedback(mock_.action_duration > 0 ? e / mock_.action_duration : 1.0, doing);
    if (e >= mock_.action_duration)
      return;
    ctx.sleep(settings_.motion.control_period);
  }
}

void MockDriver::changeTool(TaskContext& ctx)
{
  if (!mock_.can_manipulate)
    RobotDriver::changeTool(ctx);
  wait(ctx, "changing tool to " + ctx.task().tool);
}

void MockDriver::process(TaskContext& ctx)
{
  if (!mock_.can_manipulate)
    RobotDriver::process(ctx);
  wait(ctx, "processing " + ctx.task().toy + "/" + ctx.task().stage);
}

void MockDriver::charge(TaskContext& ctx)
{
  if (!mock_.can_charge)
    RobotDriver::charge(ctx);
  wait(ctx, "charging " + ctx.task().target);
}

}  // namespace factory_drivers
