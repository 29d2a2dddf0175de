#include "factory_drivers/robot_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

namespace factory_drivers
{
const char* resultCodeName(ResultCode code)
{
  switch (code)
  {
    case ResultCode::OK: return "OK";
    case ResultCode::TIMEOUT: return "TIMEOUT";
    case ResultCode::STALLED: return "STALLED";
    case ResultCode::LINK_LOST: return "LINK_LOST";
    case ResultCode::LOW_BATTERY: return "LOW_BATTERY";
    case ResultCode::PREEMPTED: return "PREEMPTED";
    case ResultCode::INVALID_GOAL: return "INVALID_GOAL";
    case ResultCode::HARDWARE_ERROR: return "HARDWARE_ERROR";
  }
  return "?";
}

const char* taskKindName(Task::Kind kind)
{
  switch (kind)
  {
    case Task::Kind::MOVE: return "move";
    case Task::Kind::CHANGE_TOOL: return "change_tool";
    case Task::Kind::PROCESS: return "process";
    case Task::Kind::CHARGE: return "charge";
    case Task::Kind::STOP: return "stop";
  }
  return "?";
}

bool parseTaskKind(const std::string& name, Task::Kind& kind)
{
  for (Task::Kind k : { Task::Kind::MOVE, Task::Kind::CHANGE_TOOL, Task::Kind::PROCESS, Task::Kind::CHARGE,
                        Task::Kind::STOP })
    if (name == taskKindName(k))
    {
      kind = k;
      return true;
    }
  return false;
}

std::string describeTask(const Task& t)
{
  std::ostringstream os;
  switch (t.kind)
  {
    case Task::Kind::MOVE:
      os << "move to (" << t.cell_x << "," << t.cell_y << ")";
      if (!t.team.empty())
        os << " of " << t.team;
      break;
    case Task::Kind::CHANGE_TOOL: os << "change_tool " << t.tool; break;
    case Task::Kind::PROCESS: os << "process " << t.toy << "/" << t.stage; break;
    case Task::Kind::CHARGE: os << "charge " << t.target; break;
    case Task::Kind::STOP: os << "stop"; break;
  }
  return os.str();
}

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

DriverIo defaultIo()
{
  DriverIo io;
  io.now = [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  io.sleep = [](double dt) { std::this_thread::sleep_for(std::chrono::duration<double>(dt)); };
  io.workspace = [](const std::string&, WorkspaceGeometry&) { return false; };
  return io;
}

// ---------------------------------------------------------------- PoseEstimator
void PoseEstimator::updateOdom(const Pose2D& odom_pose, double stamp)
{
  odom_ = odom_pose;
  odom_stamp_ = stamp;
  const bool first = !has_odom_;
  has_odom_ = true;
  if (reanchor_ || (first && !has_anchor_))
  {
    reanchor_ = false;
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

void PoseEstimator::resetOdomAnchor()
{
  if (has_anchor_ && has_odom_)
  {
    // Keep the current map estimate as the new initial pose.
    initial_ = compose(map_from_odom_, odom_);
    has_initial_ = true;
  }
  has_anchor_ = false;
  has_odom_ = false;
  reanchor_ = true;
}

void PoseEstimator::updateLocalisation(const Pose2D& map_pose, double stamp)
{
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

// ------------------------------------------------------------- MotionController
Twist2D MotionController::compute(const Pose2D& pose, const Pose2D& target, double yaw_goal, double dt)
{
  const double ex = target.x - pose.x, ey = target.y - pose.y;
  const double d = std::hypot(ex, ey);
  double speed = std::min({ s_.max_speed, s_.kp_xy * d, std::sqrt(2.0 * s_.max_accel * d) });
  double vx = 0.0, vy = 0.0;
  if (d > 1e-6)
  {
    vx = speed * ex / d;
    vy = speed * ey / d;
  }
  // Acceleration limit on the map-frame velocity command.
  const double dvx = vx - last_vx_, dvy = vy - last_vy_;
  const double dv = std::hypot(dvx, dvy), dv_max = s_.max_accel * dt;
  if (dv > dv_max && dv > 0.0)
  {
    vx = last_vx_ + dvx * dv_max / dv;
    vy = last_vy_ + dvy * dv_max / dv;
  }
  last_vx_ = vx;
  last_vy_ = vy;
  double wz = s_.kp_yaw * normalizeAngle(yaw_goal - pose.yaw);
  wz = std::max(-s_.max_yaw_rate, std::min(s_.max_yaw_rate, wz));
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  Twist2D body;
  body.vx = c * vx + s * vy;
  body.vy = -s * vx + c * vy;
  body.wz = wz;
  return body;
}

bool MotionController::reached(const Pose2D& pose, const Pose2D& target, double yaw_goal) const
{
  return std::hypot(target.x - pose.x, target.y - pose.y) <= s_.xy_tolerance &&
         std::fabs(normalizeAngle(yaw_goal - pose.yaw)) <= s_.yaw_tolerance;
}

// ------------------------------------------------------------------ RobotDriver
void RobotDriver::TaskContext::check(const std::string& doing) const
{
  if (driver_.cancel_requested_ || (preempted_ && preempted_()))
    throw DriverFault(ResultCode::PREEMPTED, describeTask(task_) + " preempted while " + doing);
  if (driver_.io_.now() > deadline_)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.1f s", deadline_ - driver_.task_start_);
    throw DriverFault(ResultCode::TIMEOUT, describeTask(task_) + " not done within its timeout of " + buf +
                                               " (still " + doing + ")");
  }
}

void RobotDriver::TaskContext::feedback(double progress, const std::string& state)
{
  driver_.setState(state);
  if (!feedback_)
    return;
  TaskFeedback f;
  f.progress = std::max(0.0, std::min(1.0, progress));
  f.state = state;
  driver_.pose(f.pose);
  feedback_(f);
}

void RobotDriver::initialize(const DriverSettings& settings, const DriverIo& io)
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
      !(m.yaw_tolerance > 0))
    throw DriverConfigError("motion: max_speed, max_accel, control_period, xy_tolerance and yaw_tolerance must be > 0");
  onInitialize();
}

std::string RobotDriver::state() const
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  return state_;
}

void RobotDriver::setState(const std::string& state)
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  state_ = state;
}

bool RobotDriver::pose(Pose2D& out) const
{
  std::lock_guard<std::mutex> lock(estimator_mutex_);
  bool from_loc = false;
  return estimator_.estimate(io_.now(), settings_.motion.pose_timeout, out, from_loc);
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
  setState(result.success() ? "idle" : std::string("idle (last task failed: ") + resultCodeName(result.code) + ")");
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
    throw DriverFault(ResultCode::INVALID_GOAL, "unknown workspace of team '" + team +
                                                    "'; set ~workspaces/" + (team.empty() ? "<team>" : team) +
                                                    "/{cell_size, origin} (or publish tf map -> " + team +
                                                    "/workspace)");
  if (task.cell_x < 1 || task.cell_y < 1 || (ws.width > 0 && task.cell_x > ws.width) ||
      (ws.height > 0 && task.cell_y > ws.height))
    throw DriverFault(ResultCode::INVALID_GOAL,
                      "cell (" + std::to_string(task.cell_x) + "," + std::to_string(task.cell_y) +
                          ") is outside the workspace of " + team + " (x = 1.." +
                          (ws.width > 0 ? std::to_string(ws.width) : std::string("W")) + ", y = 1.." +
                          (ws.height > 0 ? std::to_string(ws.height) : std::string("H")) + ")");
  const Pose2D target = cellCentre(ws, task.cell_x, task.cell_y);
  const std::string doing = "moving to (" + std::to_string(task.cell_x) + "," + std::to_string(task.cell_y) + ")";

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
      ctx.feedback(1.0, "arrived at (" + std::to_string(task.cell_x) + "," + std::to_string(task.cell_y) + ")");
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
      std::snprintf(buf, sizeof(buf), "no progress for %.1f s (%.2f m from the centre of (%d,%d)); blocked, wheels "
                    "slipping or motors stalled",
                    now - t_best, d, task.cell_x, task.cell_y);
      throw DriverFault(ResultCode::STALLED, describeTask(task) + ": " + buf);
    }
    commandVelocity(controller.compute(pose, target, yaw_goal, dt));
    ctx.feedback(start_dist > 1e-6 ? 1.0 - d / start_dist : 1.0, doing);
    ctx.sleep(dt);
  }
}

}  // namespace factory_drivers
