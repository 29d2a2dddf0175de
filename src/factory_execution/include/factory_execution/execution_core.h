// ROS-free building blocks of the per-team executor: the plan as a step
// schedule, its checks (commitments, obstacles, consistency with the tracked
// state), the step barrier, the binding of borrowed robots to real ones and the
// tracked team state sent to `replan`. The control loop that uses them is
// `Executor` (executor.h); the executor node only converts messages.
#ifndef FACTORY_EXECUTION_EXECUTION_CORE_H
#define FACTORY_EXECUTION_EXECUTION_CORE_H

#include <map>
#include <set>
#include <string>
#include <vector>

#include "factory_geometry/workspace_geometry.h"

namespace factory_execution
{
// Cells and their conversions live in factory_geometry (the one home of that geometry).
using factory_geometry::Cell;
using factory_geometry::formatCell;
using factory_geometry::WorkspaceGeometry;

Cell makeCell(int x, int y);
// Neighbouring or equal cells (one of the 8 moves of DESIGN section 4, or none).
bool adjacentOrSame(const Cell& a, const Cell& b);

// One action of a team plan (DESIGN section 5).
struct PlanAction
{
  int t = 0;
  std::string robot;
  std::string action;  // move | change_tool | process | charge | lend
  Cell to;
  std::string tool, toy, stage, target, team;
};

// A lend/borrow commitment of the team (factory_msgs/Commitment).
struct Commitment
{
  std::string kind;  // lend | borrow
  std::string robot_type;
  int count = 0;
  int step = 0;  // lend: the step the robots are lent at; borrow: their arrival step
};
bool operator==(const Commitment& a, const Commitment& b);
bool operator<(const Commitment& a, const Commitment& b);
// "lend 1 wet_worker at step 4"
std::string describe(const Commitment& c);

// A team plan as the executor receives it (factory_msgs/Plan).
struct PlanData
{
  int makespan = 0;
  std::vector<PlanAction> actions;
  std::vector<Commitment> commitments;             // the commitments the plan keeps
  std::map<std::string, std::string> robot_types;  // the team's own robots -> type; may be empty
  long long stamp_ns = 0;                          // [ns] header stamp: when the planner computed it; 0 unknown
  long long assignment_ns = 0;                     // [ns] the mediator's assignment its commitments come from; 0 none
};
// Same makespan, actions and commitments (the planner's latched echo of a replan answer).
bool samePlan(const PlanData& a, const PlanData& b);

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
  // Robots that get at least one RobotTask (any action but lend), sorted.
  std::vector<std::string> taskRobots() const;

private:
  int makespan_ = 0;
  std::vector<std::vector<PlanAction>> steps_;
  std::vector<PlanAction> negative_;  // actions at t < 0, kept for validate()
};

// Checks a replanned schedule: valid (StepSchedule::validate) and no action before `from_step`.
// Empty if fine, else one line.
std::string validateReplan(const StepSchedule& s, int from_step);

// Checks that the plan's actions from `from_step` on keep the commitments: every lend
// commitment at step l >= from_step is met by exactly that many `lend` actions at l (of own
// robots of its type, when `robot_types` knows them), no lend happens without a commitment,
// and no borrowed robot that has not arrived yet (`arrived` holds the plan names of those
// that have) acts before its commitment's arrival step or beyond the committed count.
// Empty if kept, else one line naming the commitment, the step and the robot.
std::string checkCommitments(const StepSchedule& s, const std::vector<Commitment>& commitments,
                             const std::map<std::string, std::string>& robot_types,
                             const std::set<std::string>& arrived, int from_step);

// Which commitments differ: "lend 1 wet_worker at step 4 is missing; borrow … is new". Empty if
// both hold the same commitments (in any order).
std::string compareCommitments(const std::vector<Commitment>& expected, const std::vector<Commitment>& got);

// Where the remaining plan (steps >= from_step) meets a cell: a robot enters it, or a diagonal
// move passes it (one of the two cells at the corner it cuts).
struct PlanHit
{
  bool found = false;
  std::string robot;
  int step = -1;
  Cell cell;
  Cell from, to;
  bool passes = false;           // true: a diagonal move passes the cell; false: the robot enters it
  std::string describe() const;  // "w1 enters (3,2) at step 5" / "w1's diagonal move (2,1)->(3,2) at step 5 passes
                                 // (3,1)"
};
// `start` gives each robot's cell at from_step (borrowed robots that have not arrived are
// absent: their first move's origin is unknown). A cell under a robot at from_step is not an
// obstacle for that robot. `corners` false: only cells robots enter count (the planner's motion
// checker decides whether a diagonal past an obstacle is feasible).
PlanHit findOnPlan(const StepSchedule& s, int from_step, const std::map<std::string, Cell>& start,
                   const std::set<Cell>& cells, bool corners = true);

// Checks a plan against the tracked state at `from_step`: each robot's first move starts from a
// neighbour of its cell (or the cell itself). Empty if consistent, else one line.
std::string checkAgainstState(const StepSchedule& s, int from_step, const std::map<std::string, Cell>& start);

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
  // The plan name of a real robot (its borrowed name when bound), `robot` itself otherwise.
  std::string planName(const std::string& robot) const;
  const std::map<std::string, std::string>& bindings() const { return real_; }
  // Bindings kept by a previous process of the executor (its run store); replaces all.
  void restore(const std::map<std::string, std::string>& bindings);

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
  // The robot of the first failed task.
  const std::string& failedRobot() const { return failed_robot_; }
  std::vector<std::string> busy() const { return std::vector<std::string>(busy_.begin(), busy_.end()); }
  bool isBusy(const std::string& robot) const { return busy_.count(robot) > 0; }
  int step() const { return step_; }

private:
  int step_ = -1;
  std::set<std::string> busy_;
  std::string failure_, failed_robot_;
};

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
  // What is tracked of one robot (kept in the executor's run store for a restart).
  struct Entry
  {
    Cell cell;
    bool cell_known = false;
    std::string tool = "none";
    int used = 0;       // battery units used since the last charge
    int capacity = -1;  // -1: not modelled
    bool added = false;
    bool lent = false;
    bool removed = false;
  };

  // A robot of the team (own robot in the plan, or a borrowed robot that arrived).
  void addRobot(const std::string& robot);
  // Cell from localisation or the start; an executed move overrides it.
  void setCell(const std::string& robot, const Cell& c);
  // Battery capacity [units]; without it the battery is reported as -1.
  void setCapacity(const std::string& robot, int capacity);
  // One action that succeeded.
  void apply(const PlanAction& a);
  void apply(const std::vector<PlanAction>& actions);
  // The robot left the team for good (its driver is gone, or it is lost): no longer reported.
  void remove(const std::string& robot);
  // In the team: added, not lent, not removed.
  bool present(const std::string& robot) const;
  bool cell(const std::string& robot, Cell& out) const;
  // The robots still in the team, sorted by name.
  std::vector<RobotSnapshot> robots() const;
  // Plan name -> cell of the present robots whose cell is known.
  std::map<std::string, Cell> cells() const;
  // `<toy>:<stage>` in the order they were done.
  const std::vector<std::string>& done() const { return done_; }
  // Everything tracked, by plan name, and its restore (a restarted executor's run store).
  const std::map<std::string, Entry>& entries() const { return robots_; }
  void restore(const std::map<std::string, Entry>& entries, const std::vector<std::string>& done);

private:
  Entry& entry(const std::string& robot) { return robots_[robot]; }
  std::map<std::string, Entry> robots_;
  std::vector<std::string> done_;
};

// What one failed step means for a replan.
struct StepFailure
{
  int step = 0;
  std::vector<PlanAction> succeeded;  // actions of the step whose task succeeded (or lends)
  std::vector<Cell> blocked;          // targets of moves that could not get there: obstacles
};

// Splits the actions of a failed step by their robots' outcome; `ok` holds the robots whose task
// succeeded. The targets of moves of `blocked_robots` (the driver aborted the move, or it did not
// finish in time) become blocked cells; cancelled moves of other robots block nothing.
StepFailure classifyFailedStep(int step, const std::vector<PlanAction>& actions, const std::set<std::string>& ok,
                               const std::set<std::string>& blocked_robots);

}  // namespace factory_execution

#endif  // FACTORY_EXECUTION_EXECUTION_CORE_H
