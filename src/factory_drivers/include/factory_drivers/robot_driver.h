// RobotDriver: one interface, several backends (youBot, NXT, mock).
// ROS-free: the node hands in clocks, localisation and topic I/O through
// DriverIo and gets results, feedback and state back.
#ifndef FACTORY_DRIVERS_ROBOT_DRIVER_H
#define FACTORY_DRIVERS_ROBOT_DRIVER_H

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "factory_drivers/geometry.h"

namespace factory_drivers
{
// Same values as factory_msgs/RobotTaskResult.
enum class ResultCode : uint8_t
{
  OK = 0,
  TIMEOUT = 1,
  STALLED = 2,
  LINK_LOST = 3,
  LOW_BATTERY = 4,
  PREEMPTED = 5,
  INVALID_GOAL = 6,
  HARDWARE_ERROR = 7,
};
const char* resultCodeName(ResultCode code);

struct Task
{
  enum class Kind
  {
    MOVE,
    CHANGE_TOOL,
    PROCESS,
    CHARGE,
    STOP,
  };
  Kind kind = Kind::STOP;
  int cell_x = 0, cell_y = 0;  // MOVE: target cell of `team`'s workspace
  std::string team;            // empty: the driver's own team
  std::string tool;            // CHANGE_TOOL
  std::string toy, stage;      // PROCESS
  std::string target;          // CHARGE: the worker
  int step = 0;
  double timeout_s = 0.0;      // 0 = driver default for the kind
};
const char* taskKindName(Task::Kind kind);
// "move", "change_tool", … -> kind; false if unknown.
bool parseTaskKind(const std::string& name, Task::Kind& kind);
// "move to (3,2) of team1", "process t1/cut", …
std::string describeTask(const Task& task);

struct TaskResult
{
  ResultCode code = ResultCode::OK;
  std::string reason;
  bool success() const { return code == ResultCode::OK; }
};

struct TaskFeedback
{
  double progress = 0.0;  // 0..1
  std::string state;      // "moving to (3,2)", "arm: tool pose", …
  Pose2D pose;            // map
};

// Thrown by backend hooks; execute() turns it into a TaskResult.
class DriverFault : public std::runtime_error
{
public:
  DriverFault(ResultCode code, const std::string& reason) : std::runtime_error(reason), code_(code) {}
  ResultCode code() const { return code_; }

private:
  ResultCode code_;
};

// Bad configuration: the node logs it FATAL and exits.
class DriverConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct MotionSettings
{
  double xy_tolerance = 0.03;         // [m]
  double yaw_tolerance = 0.10;        // [rad]
  double max_speed = 0.20;            // [m/s]
  double max_accel = 0.40;            // [m/s^2]
  double max_yaw_rate = 0.8;          // [rad/s]
  double kp_xy = 1.5;                 // [1/s]
  double kp_yaw = 1.5;                // [1/s]
  double control_period = 0.05;       // [s]
  double stall_timeout = 2.0;         // [s] no progress for this long = stalled
  double stall_min_progress = 0.01;   // [m] what counts as progress
  double pose_timeout = 0.5;          // [s] localisation older than this: odometry fallback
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
  std::string robot;           // robot name (frame prefix)
  std::string team;            // team the robot starts in
  MotionSettings motion;
  TaskTimeouts timeouts;
  bool has_initial_pose = false;
  Pose2D initial_pose;         // map; start of odometry if never localised
};

// Everything the core needs from its host (the ROS node, or a test).
struct DriverIo
{
  std::function<double()> now;                    // [s]
  std::function<void(double)> sleep;              // [s]
  std::function<bool(StampedPose&)> localisation;  // map -> base_link, may be empty
  std::function<bool(const std::string& team, WorkspaceGeometry&)> workspace;
};
DriverIo defaultIo();  // steady clock, no localisation, no workspaces

// Map pose from fresh localisation, else from odometry chained to the last
// localisation (or the initial pose).
class PoseEstimator
{
public:
  void setInitialPose(const Pose2D& map_pose) { initial_ = map_pose; has_initial_ = true; }
  void updateOdom(const Pose2D& odom_pose, double stamp);
  void updateLocalisation(const Pose2D& map_pose, double stamp);
  // false if there is neither localisation nor (odometry + an anchor).
  bool estimate(double now, double pose_timeout, Pose2D& out, bool& from_localisation) const;
  bool hasOdom() const { return has_odom_; }
  void resetOdomAnchor();  // the odometry jumped (reconnect): re-anchor on next update

private:
  bool has_initial_ = false, has_odom_ = false, has_loc_ = false, has_anchor_ = false;
  bool reanchor_ = false;
  Pose2D initial_, odom_, loc_, map_from_odom_;
  double odom_stamp_ = 0.0, loc_stamp_ = 0.0;
};

// Holonomic go-to-point controller with speed, acceleration and yaw-rate
// limits; returns a body-frame twist.
class MotionController
{
public:
  explicit MotionController(const MotionSettings& s) : s_(s) {}
  void reset() { last_vx_ = last_vy_ = 0.0; }
  Twist2D compute(const Pose2D& pose, const Pose2D& target, double yaw_goal, double dt);
  bool reached(const Pose2D& pose, const Pose2D& target, double yaw_goal) const;

private:
  MotionSettings s_;
  double last_vx_ = 0.0, last_vy_ = 0.0;  // map frame
};

class RobotDriver
{
public:
  using FeedbackFn = std::function<void(const TaskFeedback&)>;
  using PreemptFn = std::function<bool()>;

  virtual ~RobotDriver() = default;

  // Stores settings and io, then calls onInitialize(). DriverConfigError on
  // bad settings.
  void initialize(const DriverSettings& settings, const DriverIo& io);

  // Runs one task to completion, failure, timeout or preemption (blocking).
  TaskResult execute(const Task& task, const FeedbackFn& feedback, const PreemptFn& preempted);
  // Asks the running execute() to stop (also used on shutdown).
  void cancel() { cancel_requested_ = true; }

  // Fresh data from the hardware (link up, odometry flowing).
  virtual bool isCurrent() const = 0;
  // Empty if healthy, else why not ("NXT link lost: …").
  virtual std::string health() const = 0;
  // Idle-time housekeeping (battery, keep-alive, reconnect); call it
  // periodically. Must not block long.
  virtual void update() {}
  virtual std::string backendName() const = 0;

  // What the driver is doing ("idle", "moving to (3,2)", …).
  std::string state() const;
  // Current map pose estimate; false if unknown.
  bool pose(Pose2D& out) const;
  // Pulls the latest localisation into the estimator (call it while idle,
  // too, so pose() and health stay current).
  void updateLocalisation();
  // Odometry pose (frame <robot>/odom) and body twist, for backends that
  // compute odometry themselves (NXT, mock); false otherwise.
  virtual bool odometry(Pose2D& /*pose*/, Twist2D& /*twist*/) const { return false; }

protected:
  // Context handed to the task hooks.
  class TaskContext
  {
  public:
    TaskContext(RobotDriver& d, const Task& t, double deadline, const FeedbackFn& f, const PreemptFn& p)
      : driver_(d), task_(t), deadline_(deadline), feedback_(f), preempted_(p)
    {
    }
    // Throws DriverFault(TIMEOUT / PREEMPTED) when it is time to give up.
    void check(const std::string& doing) const;
    void feedback(double progress, const std::string& state);
    void sleep(double dt) const { driver_.io_.sleep(dt); }
    double now() const { return driver_.io_.now(); }
    double deadline() const { return deadline_; }
    const Task& task() const { return task_; }

  private:
    RobotDriver& driver_;
    const Task& task_;
    double deadline_;
    const FeedbackFn& feedback_;
    const PreemptFn& preempted_;
  };

  virtual void onInitialize() = 0;
  // Throws DriverFault if the hardware cannot take a task (link, battery).
  virtual void checkHardware() = 0;
  // Reads the latest odometry (may do I/O) into the estimator; throws DriverFault.
  virtual void refreshOdometry() = 0;
  virtual void commandVelocity(const Twist2D& body) = 0;
  // Best effort, must not throw.
  virtual void stopMotion() = 0;

  // Non-motion tasks; the defaults reject the task as INVALID_GOAL.
  virtual void changeTool(TaskContext& ctx);
  virtual void process(TaskContext& ctx);
  virtual void charge(TaskContext& ctx);

  // The common closed-loop move to a cell centre.
  virtual void moveToCell(TaskContext& ctx);

  void setState(const std::string& state);
  // Current pose or DriverFault(HARDWARE_ERROR) naming what is missing.
  Pose2D requirePose();

  DriverSettings settings_;
  DriverIo io_;
  PoseEstimator estimator_;
  mutable std::mutex estimator_mutex_;
  std::atomic<bool> cancel_requested_{ false };
  std::atomic<bool> busy_{ false };
  double task_start_ = 0.0;

private:
  mutable std::mutex state_mutex_;
  std::string state_ = "idle";
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_ROBOT_DRIVER_H
