// RobotDriver: one interface, several backends (youBot, NXT, mock).
// ROS-free: the node hands in clocks, localisation and topic I/O through DriverIo and the
// parameters as a Params tree, and gets results, feedback and state back.
#ifndef FACTORY_DRIVERS_ROBOT_DRIVER_H
#define FACTORY_DRIVERS_ROBOT_DRIVER_H

#include <atomic>
#include <functional>
#include <mutex>
#include <string>

#include "factory_drivers/driver_io.h"
#include "factory_drivers/driver_settings.h"
#include "factory_drivers/params.h"
#include "factory_drivers/pose_estimator.h"
#include "factory_drivers/task.h"
#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
// A backend's own battery measurement.
struct BatteryReading
{
  double voltage = 0.0;     // [V]
  double percentage = 0.0;  // 0..1 between the backend's empty and full voltages
  bool low = false;         // below the backend's minimum: tasks fail with LOW_BATTERY
  bool present = false;     // the battery can be read now (link up)
};

class RobotDriver
{
public:
  using FeedbackFn = std::function<void(const TaskFeedback&)>;
  using PreemptFn = std::function<bool()>;

  virtual ~RobotDriver() = default;

  // Stores settings and io, then calls onInitialize() with the backend's own parameters,
  // `params.scoped(backendName())` (costmap_2d's layer pattern). Empty params keep the
  // settings the backend was built with. DriverConfigError on bad settings.
  void initialize(const DriverSettings& settings, const DriverIo& io, const Params& params = Params());

  // Runs one task to completion, failure, timeout or preemption (blocking).
  TaskResult execute(const Task& task, const FeedbackFn& feedback, const PreemptFn& preempted);
  // Asks the running execute() to stop (also used on shutdown).
  void cancel() { cancel_requested_ = true; }

  // OK, or the fault and why ({LINK_LOST, "NXT link lost: …"}).
  virtual Health health() const = 0;
  // Idle-time housekeeping (battery, keep-alive, reconnect); call it
  // periodically. Must not block long.
  virtual void update() {}
  // "mock", "youbot", "nxt": also the namespace of the backend's parameters.
  virtual std::string backendName() const = 0;

  // Current map pose estimate; false if unknown.
  bool pose(factory_geometry::Pose2D& out) const;
  // Pulls the latest localisation into the estimator (call it while idle,
  // too, so pose() and health stay current).
  void updateLocalisation();
  // Odometry pose (frame <robot>/odom) and body twist, for backends that
  // compute odometry themselves (NXT, mock); false otherwise.
  virtual bool odometry(factory_geometry::Pose2D& /*pose*/, factory_geometry::Twist2D& /*twist*/) const
  {
    return false;
  }
  // The backend's own battery reading; false if it measures none (a youBot's battery
  // comes from the youBot's driver) or has no reading yet.
  virtual bool battery(BatteryReading& /*reading*/) const { return false; }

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

  // Reads the backend's own settings from `own` (`~<backend>/…`; each key falls back to the
  // value the backend was built with), checks them and connects to the hardware.
  virtual void onInitialize(const Params& own) = 0;
  // Throws DriverFault if the hardware cannot take a task (link, battery).
  virtual void checkHardware() = 0;
  // Reads the latest odometry (may do I/O) into the estimator; throws DriverFault.
  virtual void refreshOdometry() = 0;
  virtual void commandVelocity(const factory_geometry::Twist2D& body) = 0;
  // Best effort, must not throw.
  virtual void stopMotion() = 0;

  // Non-motion tasks; the defaults reject the task as INVALID_GOAL.
  virtual void changeTool(TaskContext& ctx);
  virtual void process(TaskContext& ctx);
  virtual void charge(TaskContext& ctx);

  // The common closed-loop move to a cell centre.
  virtual void moveToCell(TaskContext& ctx);

  // Current pose or DriverFault(HARDWARE_ERROR) naming what is missing.
  factory_geometry::Pose2D requirePose();

  DriverSettings settings_;
  DriverIo io_;
  PoseEstimator estimator_;
  mutable std::mutex estimator_mutex_;
  std::atomic<bool> cancel_requested_{ false };
  std::atomic<bool> busy_{ false };
  double task_start_ = 0.0;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_ROBOT_DRIVER_H
