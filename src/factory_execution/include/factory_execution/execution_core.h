// ROS-free core of the per-team executor: the plan as a step schedule, the
// step barrier, the binding of borrowed robots to real ones and deviation
// detection. The executor node only converts messages and talks actionlib.
#ifndef FACTORY_EXECUTION_EXECUTION_CORE_H
#define FACTORY_EXECUTION_EXECUTION_CORE_H

#include <map>
#include <set>
#include <string>
#include <vector>

namespace factory_execution
{
// Everything the executor node reads from its params (docs/execution.md).
struct ExecutorSettings
{
  std::string team;                    // team whose plan is executed
  double step_duration_s = 2.0;        // [s] minimum wall time of one plan step (scenario step_duration)
  double step_timeout_s = 120.0;       // [s] step barrier: every task of the step done by then
  double arrival_timeout_s = 120.0;    // [s] wait for a borrowed robot's robot_arrived
  double server_timeout_s = 30.0;      // [s] wait for a robot's `execute` action server
  double goal_timeout_s = 0.0;         // [s] RobotTask timeout per goal; 0 = driver default
  double deviation_tolerance_m = 0.2;  // [m] pose further from the expected cell centre = deviation
  bool check_deviation = true;         // compare localisation with the expected cells after each step
  int max_replans = 2;                 // replans per run after a failure or deviation; 0 = never replan
};

struct Cell
{
  int x = 0;
  int y = 0;
};

// One action of a team plan (DESIGN section 5).
struct PlanAction
{
  int t = 0;
  std::string robot;
  std::string action;  // move | change_tool | process | charge | lend
  Cell to;
  std::string tool, toy, stage, target, team;
};

// `borrowed:<type>:<k>` names of DESIGN section 4.
bool isBorrowedName(const std::string& name);
// The type in a borrowed name, empty if `name` is not one.
std::string borrowedType(const std::string& name);
// k of `borrowed:<type>:<k>`, 0 if `name` is not one.
int borrowedIndex(const std::string& name);

// The plan as steps 0..makespan-1.
class StepSchedule
{
public:
  StepSchedule() = default;
  StepSchedule(const std::vector<PlanAction>& actions, int makespan);

  // Empty when the plan can be executed; else one line naming the step, the
  // robot and the rule (negative step, step >= makespan, two actions of one
  // robot in one step, an action of a robot after it was lent).
  std::string validate() const;
  int makespan() const { return makespan_; }
  const std::vector<PlanAction>& actionsAt(int t) const;
  // Every robot name in the plan (own and borrowed), sorted.
  std::vector<std::string> robots() const;
  // Borrowed names in the order of their first action.
  std::vector<std::string> borrowedRobots() const;
  // Step of `robot`'s first action, -1 if none.
  int firstStep(const std::string& robot) const;

private:
  int makespan_ = 0;
  std::vector<std::vector<PlanAction>> steps_;
  std::vector<PlanAction> empty_;
};

// Borrowed names -> real robots, filled from robot_arrived events.
class BindingTable
{
public:
  // An arrival: `borrowed_as` names the borrowed robot when the transport or
  // mediator knows it; otherwise the lowest-numbered unbound borrowed robot of
  // `robot_type` in `expected` gets it (arrival order). Returns the name bound,
  // or empty with `error` set (unknown name, already bound, nothing expected).
  std::string bind(const std::vector<std::string>& expected, const std::string& borrowed_as,
                   const std::string& robot_type, const std::string& robot, std::string& error);
  bool isBound(const std::string& borrowed) const { return real_.count(borrowed) > 0; }
  // The real name of `name`: its binding if borrowed and bound, `name` itself otherwise.
  std::string resolve(const std::string& name) const;
  const std::map<std::string, std::string>& bindings() const { return real_; }

private:
  std::map<std::string, std::string> real_;
  std::set<std::string> robots_;
};

// Bookkeeping of one step: which robots still run their task, and the first failure.
class StepBarrier
{
public:
  void start(int step, const std::vector<std::string>& robots);
  // A task ended. Returns false if `robot` had no task running in this step.
  bool finish(const std::string& robot, bool success, const std::string& reason);
  bool complete() const { return busy_.empty(); }
  bool failed() const { return !failure_.empty(); }
  // `<robot>: <reason>` of the first failed task.
  const std::string& failure() const { return failure_; }
  std::vector<std::string> busy() const { return std::vector<std::string>(busy_.begin(), busy_.end()); }
  int step() const { return step_; }

private:
  int step_ = -1;
  std::set<std::string> busy_;
  std::string failure_;
};

// Team workspace geometry (as in the drivers' workspaces.yaml).
struct WorkspaceFrame
{
  double cell_size = 0.5;                                   // [m]
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;  // [m, m, rad] in map
  // Map coordinates of the centre of `c`.
  void centre(const Cell& c, double& x, double& y) const;
  // The cell that contains map point (x, y) (cells are 1-based, as in plans).
  Cell cellAt(double x, double y) const;
};

struct Deviation
{
  std::string robot;
  Cell expected;
  double distance_m = 0.0;
};

// Expected cell of each robot (after its moves) against measured poses.
class DeviationDetector
{
public:
  DeviationDetector(const WorkspaceFrame& frame, double tolerance_m) : frame_(frame), tolerance_m_(tolerance_m) {}
  void setExpected(const std::string& robot, const Cell& c) { expected_[robot] = c; }
  void forget(const std::string& robot) { expected_.erase(robot); }
  bool expected(const std::string& robot, Cell& c) const;
  // The moves of one step took effect.
  void apply(const std::vector<PlanAction>& actions);
  // Deviation of one robot at map pose (x, y); false if within tolerance or no expectation.
  bool check(const std::string& robot, double x, double y, Deviation& out) const;

private:
  WorkspaceFrame frame_;
  double tolerance_m_;
  std::map<std::string, Cell> expected_;
};

// "(3,2)"
std::string formatCell(const Cell& c);

// One robot's state as sent to the team planner's `replan` (factory_msgs/RobotState).
struct RobotSnapshot
{
  std::string robot;  // plan name (borrowed robots as `borrowed:<type>:<k>`)
  Cell cell;
  bool cell_known = false;  // false: no executed move and no seeded cell
  std::string tool = "none";
  int battery = -1;  // -1: unknown / not modelled (the planner then assumes full)
};

// The team's state as far as execution got: each robot's cell (executed moves or a seeded
// cell), tool (executed change_tool), battery (when its capacity is known: -1 per move,
// process and change_tool, full after a charge) and the stages done per toy (executed
// process actions). Only actions that succeeded are applied. Names are plan names.
class StateTracker
{
public:
  // A robot of the team (own robot in the plan, or a borrowed robot that arrived).
  void addRobot(const std::string& robot);
  // Cell from localisation or the start; an executed move overrides it.
  void setCell(const std::string& robot, const Cell& c);
  // Battery capacity [units]; without it the battery is reported as -1.
  void setCapacity(const std::string& robot, int capacity);
  // One action that succeeded.
  void apply(const PlanAction& a);
  void apply(const std::vector<PlanAction>& actions);
  bool present(const std::string& robot) const;
  // The robots still in the team (not lent), sorted by name.
  std::vector<RobotSnapshot> robots() const;
  // `<toy>:<stage>` in the order they were done.
  const std::vector<std::string>& done() const { return done_; }

private:
  struct Entry
  {
    Cell cell;
    bool cell_known = false;
    std::string tool = "none";
    int used = 0;
    int capacity = -1;
    bool lent = false;
  };
  Entry& entry(const std::string& robot) { return robots_[robot]; }
  std::map<std::string, Entry> robots_;
  std::vector<std::string> done_;
};

// What one failed step means for a replan.
struct StepFailure
{
  int step = 0;
  std::vector<PlanAction> succeeded;  // actions of the step whose task succeeded (or lends)
  std::vector<Cell> blocked;          // targets of moves that failed: treated as obstacles
};

// Splits the actions of a failed step by their robots' outcome; `ok` holds the robots whose
// task succeeded. Failed moves' targets become blocked cells (a robot could not get there).
StepFailure classifyFailedStep(int step, const std::vector<PlanAction>& actions, const std::set<std::string>& ok);

// Checks a replanned schedule: valid (StepSchedule::validate) and no action before `from_step`.
// Empty if fine, else one line.
std::string validateReplan(const StepSchedule& s, int from_step);

}  // namespace factory_execution

#endif  // FACTORY_EXECUTION_EXECUTION_CORE_H
