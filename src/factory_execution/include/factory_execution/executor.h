// Executor: the per-team control loop, ROS-free. It waits for the start, runs
// the plan step by step (step barrier), binds borrowed robots, publishes lends,
// watches the robots' action servers, poses and the team's obstacles, and is
// the one place that decides every run-time correction of the plan: re-issue a
// task after a driver restart, replan from the tracked state (task failure,
// step timeout, deviation, lost robot, dead driver, missing borrowed robot,
// obstacle on the remaining plan), take a new plan at a step boundary, or stop
// with a one-line report. Everything outside (actionlib, tf, topics, services,
// the clock) comes through ExecutorIo, so tests drive it with a scripted fake
// and a fake clock. See docs/execution.md.
#ifndef FACTORY_EXECUTION_EXECUTOR_H
#define FACTORY_EXECUTION_EXECUTOR_H

#include <map>
#include <set>
#include <string>
#include <vector>

#include "factory_execution/execution_core.h"
#include "factory_execution/executor_progress.h"

namespace factory_execution
{
// Everything the executor node reads from its params (docs/execution.md has the table).
struct ExecutorSettings
{
  std::string team;                        // team whose plan is executed
  std::string run_id;                      // the master's /run_id: progress kept under another is never resumed
  std::string start_mode = "mediator";     // mediator: start on the mediator's "done…"; plan: on the first plan
  double settle_s = 1.0;                   // [s] wait after the start signal (the assigned plan is the one taken)
  double start_timeout_s = 1800.0;         // [s] plan and start signal by then, else failed
  double step_duration_s = 2.0;            // [s] minimum wall time of one plan step (scenario step_duration)
  double step_timeout_s = 120.0;           // [s] a task not done this long after it was sent fails the step
  double arrival_timeout_s = 120.0;        // [s] wait for a borrowed robot's robot_arrived
  double server_timeout_s = 30.0;          // [s] at the start: wait for each robot's `execute` action server
  double server_lost_s = 2.0;              // [s] a server disconnected or silent (no status) this long is lost
  double reconnect_timeout_s = 30.0;       // [s] wait for a lost server to come back before replanning without it
  double cancel_timeout_s = 3.0;           // [s] wait for cancelled tasks to end before reading where robots are
  double retry_period_s = 1.0;             // [s] between tries of a task whose driver cannot reach its robot
  double goal_timeout_s = 0.0;             // [s] RobotTask timeout per goal; 0 = driver default
  bool check_deviation = true;             // compare poses with the tracked cells at every step boundary
  double deviation_tolerance_cells = 0.5;  // [cells] further from the cell centre = deviation
  double pose_timeout_s = 3.0;             // [s] a robot not seen this long is lost
  int max_replans = 2;                     // replans per run; 0 = never replan
  double replan_wait_s = 5.0;              // [s] wait for the `replan` service to exist
  double replan_timeout_s = 180.0;         // [s] wait for the `replan` answer
  double recoord_timeout_s = 300.0;        // [s] hold for the mediator's re-coordination; 0 = never report
  double poll_period_s = 0.02;             // [s] how often task states are polled
};

// One RobotTask goal.
struct RobotTask
{
  std::string action;  // move | change_tool | process | charge
  Cell to;             // move: target cell of `team`'s workspace
  std::string team, tool, toy, stage, target;
  int step = 0;
  double timeout_s = 0.0;  // 0 = driver default
};
std::string describeTask(const RobotTask& task);  // "move to (3,2)", "process t1/cut", …

enum class TaskState
{
  NONE,       // no task was sent
  PENDING,    // sent, not started
  ACTIVE,     // running
  SUCCEEDED,  // done
  FAILED,     // aborted, rejected or preempted; `reason` says why
  LOST,       // the server no longer knows the goal (it restarted)
};
// Why a task failed (factory_msgs/RobotTaskResult codes).
enum class TaskFailure
{
  OTHER,      // no code (e.g. the server aborted without a result)
  TIMEOUT,    // the driver's own timeout
  STALLED,    // no progress: the robot could not get there
  LINK_LOST,  // the driver cannot reach its hardware (link down, no odometry yet)
  LOW_BATTERY,
  PREEMPTED,
  INVALID_GOAL,    // e.g. a cell outside the workspace
  HARDWARE_ERROR,  // malformed replies, no pose
};
// A failed move of this kind blocks its target for the next plan (the robot could not get there).
bool blocksTarget(TaskFailure f);
// A task failed this way is tried again while the driver recovers (up to ~reconnect_timeout).
bool isTransient(TaskFailure f);

struct TaskPoll
{
  TaskState state = TaskState::NONE;
  std::string reason;
  TaskFailure failure = TaskFailure::OTHER;  // FAILED: why
};

// Whether a robot's `execute` action server can be talked to.
struct ServerLink
{
  bool connected = false;     // actionlib's isServerConnected
  double status_age_s = 1e9;  // [s] since the server's last status message
};

// A robot's pose in map from the pose source (tf or robot_poses), with its age.
struct PoseSample
{
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m, m, rad] in map
  double age_s = 0.0;                  // [s] now - stamp
};

// A robot_arrived event addressed to this team; or (takeDepartures) a lender's transfer_out the
// mediator relayed to this team (a robot on its way).
struct Arrival
{
  std::string robot, robot_type, from_team, borrowed_as;
  int step = 0;  // the event's plan step (transfer_out: the lender's step)
};

// The team's occupied cells (factory_msgs/ObstacleGrid).
struct ObstacleSnapshot
{
  std::set<Cell> static_cells;     // from the scenario
  std::set<Cell> perceived_cells;  // added by perception at run time
};

struct ReplanRequest
{
  int from_step = 0;
  std::vector<RobotSnapshot> robots;  // plan names, cells known
  std::vector<std::string> done;      // "<toy>:<stage>"
  std::vector<Cell> extra_obstacles;  // blocked at run time and perceived, minus cells under robots
};
struct ReplanReply
{
  bool ok = false;
  std::string error;              // why not: no service, no answer in time, the planner's reason
  bool planner_answered = false;  // !ok: the planner answered that it has no plan (not a lost call)
  PlanData plan;
};

// What a team tells the mediator when it cannot keep its commitments (factory_msgs/ReportBroken):
// nothing private, no cell, no plan (docs/coordination.md).
struct BrokenReport
{
  int step = 0;                         // the step the team is held at
  std::vector<Commitment> commitments;  // those it can no longer keep
  std::string reason;                   // one line
};
struct ReportReply
{
  bool accepted = false;
  std::string error;    // why not
  bool queued = false;  // accepted behind another re-coordination: this team's comes after it
};

// The executor's state strings (factory_msgs/ExecutionStatus).
namespace state
{
extern const char* const IDLE;
extern const char* const RUNNING;
extern const char* const WAITING;
extern const char* const REPLANNING;
extern const char* const DONE;
extern const char* const FAILED;
}  // namespace state

// The mediator's state (factory_msgs/CoordinationStatus, latched on /mediator/status), read by
// its fields: which plan belongs to which status comes from the assignment stamp
// (PlanData::assignment_ns), never from the wording of `detail` or from a wait.
namespace mediator
{
extern const char* const COORDINATING;
extern const char* const DONE;
extern const char* const RECOORDINATING;
extern const char* const RECOORDINATED;
extern const char* const ERROR;
}  // namespace mediator

// Why the executor is in its state (factory_msgs/ExecutionStatus cause; the .msg says when
// each is used). Readers act on it and on the robots concerned, never on `detail`.
namespace cause
{
extern const char* const NONE;
extern const char* const TASK_FAILED;
extern const char* const STEP_TIMEOUT;
extern const char* const DEVIATION;
extern const char* const ROBOT_LOST;
extern const char* const SERVER_LOST;
extern const char* const ROBOT_UNREACHABLE;
extern const char* const POSE_SOURCE_SILENT;
extern const char* const ARRIVAL;
extern const char* const ARRIVAL_TIMEOUT;
extern const char* const UNEXPECTED_ARRIVAL;
extern const char* const OBSTACLE;
extern const char* const RESTART_MISMATCH;
extern const char* const REPLAN_FAILED;
extern const char* const PLAN_REJECTED;
extern const char* const HOLD;
extern const char* const RECOORDINATION_FAILED;
extern const char* const NOT_STARTED;
extern const char* const RUN_STORE;
extern const char* const PAUSED;
}  // namespace cause

// A cause with the robots it concerns (real names).
struct Cause
{
  std::string kind = cause::NONE;
  std::vector<std::string> robots;
};

struct MediatorStatus
{
  std::string state;                  // one of mediator::…; empty: none received yet
  int from_step = 0;                  // recoordinating / recoordinated: step s
  std::vector<std::string> teams;     // the reporting teams it serves (or an error names)
  std::vector<std::string> assigned;  // teams that latch a new plan with this assignment
  int makespan = 0;                   // done / recoordinated: the global makespan
  long long assignment_ns = 0;        // [ns] stamp of the assignment its plans carry
  long long stamp_ns = 0;             // [ns] when the mediator published it (its identity)
  std::string detail;                 // for people only

  bool is(const char* s) const { return state == s; }
  // `team` among the reporting teams it serves.
  bool serves(const std::string& team) const;
  // `team` latches a new plan under this status's assignment.
  bool assigns(const std::string& team) const;
  // `plan` is the one this status assigned (its assignment stamp).
  bool owns(const PlanData& plan) const { return assignment_ns != 0 && plan.assignment_ns == assignment_ns; }
};

struct StatusReport
{
  std::string state;
  int step = 0;
  int makespan = 0;
  std::vector<std::string> busy;  // robots (real names) whose task of this step runs
  Cause cause;                    // why it is in this state (cause::NONE: nothing wrong)
  std::string detail;
};

enum class LogLevel
{
  DEBUG,
  INFO,
  WARN,
  ERROR,
};

// What the executor needs from its host: the ROS node, or a test's scripted fake.
class ExecutorIo
{
public:
  virtual ~ExecutorIo() = default;

  // --- clock ---
  virtual double now() = 0;                // [s], monotonic
  virtual void sleep(double seconds) = 0;  // a test's fake clock advances here
  virtual bool shuttingDown() = 0;         // true: stop at once

  // --- inputs (buffered by the host between calls) ---
  // The newest plan received since the last call; false if none.
  virtual bool takePlan(PlanData& plan) = 0;
  // The mediator's latest status; its state is empty if none yet.
  virtual MediatorStatus mediatorStatus() = 0;
  // Every status received since the last call, oldest first: a hold must see each one (a
  // RECOORDINATED can be followed within milliseconds by the next RECOORDINATING, which
  // replaces it as the latest). The default: the latest only.
  virtual std::vector<MediatorStatus> takeMediatorStatuses() { return { mediatorStatus() }; }
  // robot_arrived events for this team since the last call.
  virtual std::vector<Arrival> takeArrivals() = 0;
  // transfer_out events relayed to this team (to_team = this team) since the last call: which
  // real robot of which lender comes as which borrowed robot.
  virtual std::vector<Arrival> takeDepartures() = 0;
  // The newest obstacle grid received since the last call; false if none.
  virtual bool takeObstacles(ObstacleSnapshot& obstacles) = 0;
  // The latest pose of a robot (real name); false if it was never seen.
  virtual bool robotPose(const std::string& robot, PoseSample& pose) = 0;
  // The operator paused the factory (/factory/operator PAUSED): true, and `reason` its reason.
  // The default: no operator.
  virtual bool operatorPaused(std::string& reason)
  {
    (void)reason;
    return false;
  }

  // --- robots' action servers (real names) ---
  virtual ServerLink server(const std::string& robot) = 0;
  virtual void sendTask(const std::string& robot, const RobotTask& task) = 0;
  virtual TaskPoll pollTask(const std::string& robot) = 0;
  virtual void cancelTask(const std::string& robot) = 0;
  // The server's name for messages ("/w1/execute").
  virtual std::string serverName(const std::string& robot) = 0;

  // --- outputs ---
  virtual void publishStatus(const StatusReport& status) = 0;
  // A lend: transfer_out of `robot` (real name) at `step`; `to_team` may be empty.
  virtual void publishTransferOut(const std::string& robot, const std::string& to_team, int step) = 0;
  // Calls the team planner's `replan`: waits up to wait_s for the service, then up to timeout_s
  // for the answer. Never longer.
  virtual ReplanReply replan(const ReplanRequest& request, double wait_s, double timeout_s) = 0;
  // Tells the mediator the team cannot keep its commitments (its `report_broken`), waiting up to
  // wait_s for the service. The default: no mediator to report to.
  virtual ReportReply reportBroken(const BrokenReport& report, double wait_s)
  {
    (void)report;
    (void)wait_s;
    ReportReply r;
    r.error = "no mediator to report to";
    return r;
  }
  virtual void log(LogLevel level, const std::string& text) = 0;

  // --- run store (docs/reliability.md): the executor's progress, kept for a restart ---
  // The text a previous process of this executor saved in this run: false if there is none, or
  // (with `error` set) if the store cannot be read.
  virtual bool loadProgress(std::string& text, std::string& error) = 0;
  // Replaces the saved text atomically; false with `error` set if it cannot be written.
  virtual bool saveProgress(const std::string& text, std::string& error) = 0;
  // Where it is kept, for messages (the node: the file's path); empty if it has no name.
  virtual std::string progressLocation() { return ""; }
};

// How a run ended.
struct RunOutcome
{
  std::string state;  // done | failed | stopped (shutdown)
  int step = 0;
  Cause cause;  // failed: why
  std::string detail;
  int replans = 0;
};

class Executor
{
public:
  Executor(const ExecutorSettings& settings, ExecutorIo& io);

  // The team's workspace: enables the deviation and lost-robot checks and lets robots that
  // have not moved be placed from their poses. Without it those checks are off.
  void setGeometry(const WorkspaceGeometry& geometry);
  // Battery capacity [units] of a robot, for the battery sent to `replan`.
  void setBatteryCapacity(const std::string& robot, int capacity);
  // Battery capacity [units] of the robots of a type that the team borrows: they arrive full.
  void setBorrowedCapacity(const std::string& robot_type, int capacity);
  // The team's pit stop: where a borrowed robot stands when it arrives (DESIGN section 4), so
  // its cell is known even before (or without) a pose of it.
  void setPitStop(const Cell& pit_stop);
  // The line cells of the team's toys: with the pit stop, cells the team planner keeps free
  // whatever perception says (a plan needs them), so a perceived obstacle there is no obstacle
  // for the executor either, or its replans would be refused.
  void setLineCells(const std::vector<Cell>& cells);

  // Runs one plan to its end: done, failed (status says what, where, when) or stopped. Bounded.
  RunOutcome run();

  const ExecutorSettings& settings() const { return settings_; }

private:
  enum class Next
  {
    GO,      // carry on
    REPLAN,  // replan from the current step (why in why_)
    FAILED,  // status already says failed
    STOPPED  // shutting down
  };

  bool waitForStart(PlanData& plan);
  // The progress a previous process of this executor kept in this run.
  enum class Stored
  {
    NONE,      // none (first start, or another run's): start from step 0
    FOUND,     // resume from it
    UNUSABLE,  // unreadable, truncated or damaged: failed (status says why)
  };
  Stored readProgress(ExecutorProgress& p);
  // Takes the stored progress back and decides where to go on: the same plan at step `t`, a
  // later latched plan that fits the tracked state, or a replan from `t` (next = REPLAN, why in
  // why_) when the plan or the robots' poses do not match. False: failed (status says why).
  bool resume(const ExecutorProgress& p, const PlanData& latched, int& t, Next& next);
  // After resume(): robots not where the tracked state has them at step t (nor at the target of
  // their move of step t) mean a replan from t. With `replanning` (a replan is due anyway) every
  // robot seen is placed where it is, those on their move's target too.
  Next checkResumedPoses(int t, bool replanning);
  // After resume(): a borrowed robot whose release was relayed (on_the_way_) but that is not
  // bound, and whose pose is in the team's workspace, arrived while the executor was down
  // (robot_arrived is not latched): bound from its pose.
  void bindArrivedWhileDown();
  // The progress as it stands at step `t` into the run store (logs a write failure once).
  void keep(int t);
  // "borrowed:wet_worker:1 (w3 of team2, released at step 4)", or the name alone when no
  // relayed transfer_out named its real robot.
  std::string describeMissing(const std::string& borrowed) const;
  // The real robot a relayed transfer_out named for `borrowed`, else the borrowed name.
  std::string missingRobot(const std::string& borrowed) const;
  bool adoptFirstPlan(const PlanData& plan);
  bool waitForServersAtStart();
  void seedCellsFromPoses();
  Next boundary(int t);
  Next takeOfferedPlan(int t);
  Next checkObstacles(int t);
  Next checkPoses(int t);
  // Until every robot that moved in the last step has a pose taken after its move ended (at
  // most ~pose_timeout): the pose at hand may be older than the move's end.
  void waitForPosesAfterMoves();
  // At a boundary: when no robot seen so far has a fresh pose, the pose source is silent (a
  // restarted ar_localization): waits up to ~reconnect_timeout for it. False: shutting down.
  bool waitForPoseSource(int t);
  Next waitForArrivals(int t);
  Next ensureServers(int t, const std::vector<std::string>& robots);
  Next runStep(int t);
  bool replan(int t);  // false: failed (status says why) or shutting down
  // Re-coordination (docs/execution.md, "The hold"): report what the team cannot keep and hold
  // the robots until the mediator's new plan; false: failed (status says why) or shutting down.
  bool reportAndHold(int t, const std::string& why, const Cause& cause);
  // The hold reported by this team ended (`held`: re-coordinated): clears it from the progress.
  // Shutting down during the hold leaves it there for a restart.
  bool endHold(int t, bool held);
  // While the operator has paused the factory: holds at the boundary of step t (robots idle,
  // status waiting / paused). false if the executor is shutting down.
  bool holdForOperator(int t);
  // Holds at step t for the mediator's re-coordination (RECOORDINATING from s) until
  // RECOORDINATED and, for a team it assigned, the plan carrying its assignment stamp.
  // `queued`: the report waits behind another re-coordination; the hold ends only after one
  // that serves this team (or assigns it a plan). `before`: the stamp of the mediator's status
  // when the hold began (a RECOORDINATED status with it is not an end).
  bool holdForRecoordination(int t, bool reporter, const std::string& why, bool queued = false,
                             const long long* before = nullptr);
  // Takes a re-coordinated plan (from step `from`) at step t; the problem if it is rejected.
  std::string adoptRecoordinated(const PlanData& p, int t, int from);
  // Problems of a plan taken at step t (replan answer or a new plan), empty if none.
  std::string checkPlan(const PlanData& plan, const StepSchedule& s, int t,
                        const std::vector<Commitment>& commitments) const;
  void adopt(const PlanData& plan, const StepSchedule& s);
  // Adopts a plan that brings its own commitments (and robot types): a new or later latched plan,
  // a re-coordinated one. Returns how the commitments changed, empty if they did not.
  std::string adoptWithCommitments(const PlanData& plan, const StepSchedule& s);

  bool processArrivals(int t);
  void dropRobot(const std::string& plan_name, const std::string& why);
  // Cancels the running tasks of the step, waits (bounded) for them to end; returns those that
  // succeeded anyway.
  std::set<std::string> cancelRunning(const std::vector<std::string>& busy);
  // A step that cannot complete: applies what succeeded, blocks the targets of the moves of
  // `blocked_robots`, places robots whose move did not succeed from their poses, sets why_.
  void stepFailed(int t, const std::vector<PlanAction>& planned, const std::set<std::string>& ok,
                  const std::set<std::string>& blocked_robots, const std::string& why, const Cause& cause);

  bool freshPose(const std::string& plan_name, PoseSample& pose);
  void noteSeen(const std::string& plan_name);  // updates last_seen_ from the pose source
  bool poseCell(const std::string& plan_name, Cell& cell);
  bool healthy(const ServerLink& link) const;
  std::set<Cell> occupied() const;     // static and perceived cells, less keptFree ones
  bool keptFree(const Cell& c) const;  // the pit stop or a line cell

  void publish(const std::string& state, int step, const std::vector<std::string>& busy, const std::string& detail,
               const Cause& why = Cause());
  // Status failed: "step <t>: <detail> (<s> s into the run)"; `with_step` false drops "step t: ".
  void fail(int step, const std::string& detail, const Cause& why, bool with_step = true);
  // The reason of a pending replan: its cause, its robots and its line.
  void setWhy(const char* kind, const std::vector<std::string>& robots, const std::string& text);
  bool pause(double seconds);  // false when shutting down
  double elapsed() const { return io_.now() - run_start_; }
  std::string realName(const std::string& plan_name) const { return bindings_.resolve(plan_name); }
  // A borrowed robot joins the team's state: its type's capacity, and its cell where it was
  // seen, else from its pose, else the pit stop it arrived at.
  void addBorrowed(const std::string& borrowed, const Cell* seen_at);

  ExecutorSettings settings_;
  ExecutorIo& io_;
  WorkspaceGeometry geometry_;
  bool have_geometry_ = false;
  std::map<std::string, int> capacities_;
  std::map<std::string, int> borrowed_capacities_;  // by robot type
  Cell pit_stop_;
  bool have_pit_stop_ = false;
  std::set<Cell> line_cells_;
  mutable std::set<Cell> ignored_perceived_;  // said once each

  PlanData plan_;  // the plan being executed
  StepSchedule schedule_;
  std::vector<Commitment> commitments_;  // the team's commitments (kept by every replan)
  std::map<std::string, std::string> robot_types_;
  StateTracker tracker_;
  BindingTable bindings_;
  std::set<std::string> given_up_;              // borrowed robots that did not arrive in time
  std::map<std::string, std::string> dropped_;  // robots out of the team (driver gone, lost) -> why
  std::vector<Cell> blocked_;                   // targets of moves that could not get there (advice for the planner)
  std::vector<Cell> dropped_cells_;             // cells of robots that left the plan: they are still there
  ObstacleSnapshot obstacles_;                  // the latest grid
  std::set<Cell> known_occupied_;               // occupied cells already looked at
  std::map<std::string, double> last_seen_;     // plan name -> [s] when last seen
  std::set<std::string> unseen_warned_;         // robots without any pose so far (warned once)
  // Where a robot should be when not on its cell centre: its measured pose after a deviation,
  // until its next move succeeds (so one deviation is not reported again at every boundary).
  std::map<std::string, factory_geometry::Point2D> reference_;
  std::map<std::string, double> moved_at_;            // plan name -> [s] when its move of the last step ended
  std::set<std::pair<std::string, int>> lends_done_;  // (robot, step) whose transfer_out was published
  std::map<std::string, OnTheWay> on_the_way_;        // borrowed name -> the relayed transfer_out naming it
  std::string ended_;                                 // done | failed once the run ended (kept)
  bool keep_failed_ = false;                          // a write of the run store failed (logged once)
  bool store_unusable_ = false;  // a store it could not use: left as found (for the operator), never overwritten
  int steps_done_ = 0;
  int replans_ = 0;
  std::string history_;  // "; replanned at step 1 (fw1: …)"
  std::string why_;      // the reason of a pending replan
  Cause why_cause_;      // its cause
  std::string failed_detail_;
  Cause failed_cause_;
  int failed_step_ = 0;
  bool failed_ = false;
  double run_start_ = 0.0;
  std::string last_state_, last_detail_;
  long long recoordination_seen_ = 0;  // stamp of the mediator's last re-coordination status acted on
  PlanData pending_;                   // a re-coordinated plan from a later step s, taken at s
  int pending_from_ = -1;              // its s; -1: none
  HoldProgress hold_;                  // while holding for a re-coordination this team reported
  int recoordinations_ = 0;
};

}  // namespace factory_execution

#endif  // FACTORY_EXECUTION_EXECUTOR_H
