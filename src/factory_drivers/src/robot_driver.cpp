#include "factory_drivers/robot_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "factory_drivers/motion_controller.h"

namespace factory_drivers
{
using factory_geometry::formatCell;
using factory_geometry::Pose2D;
using factory_geometry::WorkspaceGeometry;

void RobotDriver::TaskContext::check(const std::string& doing) const
{
  if (driver_.cancel_requested_ || (preempted_ && preempted_()))
    throw DriverFault(ResultCode::PREEMPTED, describeTask(task_) + " preempted while " + doing);
  if (driver_.io_.now() > deadline_)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.1f s", deadline_ - driver_.task_start_);
    throw DriverFault(ResultCode::TIMEOUT,
                      describeTask(task_) + " not done within its timeout of " + buf + " (still " + doing + ")");
  }
}

void RobotDriver::TaskContext::feedback(double progress, const std::string& state)
{
  if (!feedback_)
    return;
  TaskFeedback f;
  f.progress = std::max(0.0, std::min(1.0, progress));
  f.state = state;
  driver_.pose(f.pose);
  feedback_(f);
}

void RobotDriver::initialize(const DriverSettings& settings, const DriverIo& io, const Params& params)
{
  settings_ = settings;
  io_ = io;
  const DriverIo def = defaultIo();
  if (!io_.now)
    io_.now = def.now;
  if (!io_.sleep)
    io_.sleep = def.sleep;
  if (!io_.workspace)
    io_.workspace = def.workspace;
  if (settings_.has_initial_pose)
    estimator_.setInitialPose(settings_.initial_pose);
  const MotionSettings& m = settings_.motion;
  if (!(m.max_speed > 0) || !(m.max_accel > 0) || !(m.control_period > 0) || !(m.xy_tolerance > 0) ||
      !(m.yaw_tolerance > 0) || !(m.pose_timeout > 0))
    throw DriverConfigError(
        "motion: max_speed, max_accel, control_period, xy_tolerance, yaw_tolerance and pose_timeout must be > 0");
  estimator_.setHistory(m.pose_timeout);
  onInitialize(params.scoped(backendName()));
}

bool RobotDriver::pose(Pose2D& out) const
{
  std::lock_guard<std::mutex> lock(estimator_mutex_);
  return estimator_.estimate(out);
}

void RobotDriver::updateLocalisation()
{
  if (!io_.localisation)
    return;
  StampedPose sp;
  if (io_.localisation(sp))
  {
    std::lock_guard<std::mutex> lock(estimator_mutex_);
    estimator_.updateLocalisation(sp.pose, sp.stamp);
  }
}

Pose2D RobotDriver::requirePose()
{
  updateLocalisation();
  Pose2D p;
  if (!pose(p))
    throw DriverFault(ResultCode::HARDWARE_ERROR,
                      "no pose for " + settings_.robot + ": no localisation (tf map -> " + settings_.robot +
                          "/base_link) and no odometry anchor; start ar_localization or set ~initial_pose");
  return p;
}

TaskResult RobotDriver::execute(const Task& task, const FeedbackFn& feedback, const PreemptFn& preempted)
{
  busy_ = true;
  cancel_requested_ = false;
  task_start_ = io_.now();
  const double timeout = task.timeout_s > 0.0 ? task.timeout_s : settings_.timeouts.forKind(task.kind);
  TaskContext ctx(*this, task, task_start_ + timeout, feedback, preempted);
  TaskResult result;
  try
  {
    if (task.kind != Task::Kind::STOP)
      checkHardware();
    switch (task.kind)
    {
      case Task::Kind::MOVE: moveToCell(ctx); break;
      case Task::Kind::CHANGE_TOOL: changeTool(ctx); break;
      case Task::Kind::PROCESS: process(ctx); break;
      case Task::Kind::CHARGE: charge(ctx); break;
      case Task::Kind::STOP: stopMotion(); break;
    }
    result.code = ResultCode::OK;
    result.reason = describeTask(task) + " done";
  }
  catch (const DriverFault& f)
  {
    stopMotion();
    result.code = f.code();
    result.reason = settings_.robot + ": " + f.what();
  }
  catch (const std::exception& e)
  {
    stopMotion();
    result.code = ResultCode::HARDWARE_ERROR;
    result.reason = settings_.robot + ": " + describeTask(task) + " failed: " + e.what();
  }
  busy_ = false;
  return result;
}

void RobotDriver::changeTool(TaskContext& ctx)
{
  throw DriverFault(ResultCode::INVALID_GOAL, backendName() + " robot " + settings_.robot + " cannot " +
                                                  describeTask(ctx.task()) + ": it has no tool changer");
}

void RobotDriver::process(TaskContext& ctx)
{
  throw DriverFault(ResultCode::INVALID_GOAL, backendName() + " robot " + settings_.robot + " cannot " +
                                                  describeTask(ctx.task()) + ": it has no manipulator");
}

void RobotDriver::charge(TaskContext& ctx)
{
  throw DriverFault(ResultCode::INVALID_GOAL, backendName() + " robot " + settings_.robot + " cannot " +
                                                  describeTask(ctx.task()) + ": it is not a charger");
}

void RobotDriver::moveToCell(TaskContext& ctx)
{
  const Task& task = ctx.task();
  const std::string team = task.team.empty() ? settings_.team : task.team;
  WorkspaceGeometry ws;
  if (team.empty() || !io_.workspace(team, ws))
    throw DriverFault(ResultCode::INVALID_GOAL,
                      "unknown workspace of team '" + team + "'; set ~workspaces/" + (team.empty() ? "<team>" : team) +
                          "/{cell_size, origin} (or publish tf map -> " + team + "/workspace)");
  // Cells are 1-based even when the grid's size is unknown.
  if (task.cell.x < 1 || task.cell.y < 1 || !ws.contains(task.cell))
    throw DriverFault(ResultCode::INVALID_GOAL,
                      "cell " + formatCell(task.cell) + " is outside the workspace of " + team + " (x = 1.." +
                          (ws.width > 0 ? std::to_string(ws.width) : std::string("W")) + ", y = 1.." +
                          (ws.height > 0 ? std::to_string(ws.height) : std::string("H")) + ")");
  Pose2D target = ws.cellCentre(task.cell);
  factory_geometry::Cell pit;
  const bool has_slot = settings_.pit_stop_slot.x != 0.0 || settings_.pit_stop_slot.y != 0.0;
  if (has_slot && io_.pit_stop && io_.pit_stop(team, pit) && pit == task.cell)
  {
    // A shared pit stop: this robot's own spot in it.
    if (!(std::abs(settings_.pit_stop_slot.x) < ws.cell_size / 2 &&
          std::abs(settings_.pit_stop_slot.y) < ws.cell_size / 2))
      throw DriverFault(ResultCode::INVALID_GOAL, "~pit_stop_slot [" + std::to_string(settings_.pit_stop_slot.x) +
                                                      ", " + std::to_string(settings_.pit_stop_slot.y) +
                                                      "] m leaves the pit stop " + formatCell(task.cell) + " of " +
                                                      team + " (cells of " + std::to_string(ws.cell_size) + " m)");
    factory_geometry::Point2D spot = ws.cellCentreLocal(task.cell);
    spot.x += settings_.pit_stop_slot.x;
    spot.y += settings_.pit_stop_slot.y;
    const factory_geometry::Point2D m = ws.toMap(spot);
    target.x = m.x;
    target.y = m.y;
  }
  const std::string doing = "moving to " + formatCell(task.cell);

  refreshOdometry();
  Pose2D pose = requirePose();
  const double yaw_goal = pose.yaw;  // holonomic: keep the heading
  const double start_dist = std::hypot(target.x - pose.x, target.y - pose.y);
  MotionController controller(settings_.motion);
  double best = start_dist, t_best = io_.now();
  const double dt = settings_.motion.control_period;
  for (;;)
  {
    ctx.check(doing);
    checkHardware();
    refreshOdometry();
    pose = requirePose();
    const double d = std::hypot(target.x - pose.x, target.y - pose.y);
    if (controller.reached(pose, target, yaw_goal))
    {
      stopMotion();
      ctx.feedback(1.0, "arrived at " + formatCell(task.cell));
      return;
    }
    const double now = io_.now();
    if (d < best - settings_.motion.stall_min_progress)
    {
      best = d;
      t_best = now;
    }
    else if (now - t_best > settings_.motion.stall_timeout)
    {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "no progress for %.1f s (%.2f m from the centre of (%d,%d)); blocked, wheels "
                    "slipping or motors stalled",
                    now - t_best, d, task.cell.x, task.cell.y);
      throw DriverFault(ResultCode::STALLED, describeTask(task) + ": " + buf);
    }
    commandVelocity(controller.compute(pose, target, yaw_goal, dt));
    ctx.feedback(start_dist > 1e-6 ? 1.0 - d / start_dist : 1.0, doing);
    ctx.sleep(dt);
  }
}

}  // namespace factory_drivers
