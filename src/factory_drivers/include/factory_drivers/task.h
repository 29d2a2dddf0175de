// The task vocabulary of the drivers: what a RobotTask goal asks for, how it ends, and the
// fault a backend throws to end it.
#ifndef FACTORY_DRIVERS_TASK_H
#define FACTORY_DRIVERS_TASK_H

#include <cstdint>
#include <stdexcept>
#include <string>

#include "factory_geometry/workspace_geometry.h"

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
  factory_geometry::Cell cell;  // MOVE: target cell of `team`'s workspace
  std::string team;             // empty: the driver's own team
  std::string tool;             // CHANGE_TOOL
  std::string toy, stage;       // PROCESS
  std::string target;           // CHARGE: the worker
  int step = 0;
  double timeout_s = 0.0;  // 0 = driver default for the kind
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

// A driver's health: OK, or the code a task would fail with now (LINK_LOST, LOW_BATTERY,
// HARDWARE_ERROR) and why, in one line.
struct Health
{
  ResultCode code = ResultCode::OK;
  std::string reason;
  bool ok() const { return code == ResultCode::OK; }
};

struct TaskFeedback
{
  double progress = 0.0;          // 0..1
  std::string state;              // "moving to (3,2)", "arm: tool pose", …
  factory_geometry::Pose2D pose;  // map
};

// Thrown by backend hooks; RobotDriver::execute() turns it into a TaskResult.
class DriverFault : public std::runtime_error
{
public:
  DriverFault(ResultCode code, const std::string& reason) : std::runtime_error(reason), code_(code) {}
  ResultCode code() const { return code_; }

private:
  ResultCode code_;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_TASK_H
