// ExecutorProgress: what an executor keeps in its run store (factory_geometry::RunStore) so
// that a restarted executor resumes the run at the boundary of the step that was in flight
// instead of running its plan from step 0 (docs/reliability.md, docs/execution.md). ROS-free;
// written as YAML (yaml-cpp) with a checksum line at the end, so a truncated or damaged file is
// refused instead of being half read.
#ifndef FACTORY_EXECUTION_EXECUTOR_PROGRESS_H
#define FACTORY_EXECUTION_EXECUTOR_PROGRESS_H

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "factory_execution/execution_core.h"

namespace factory_execution
{
// A lender's robot on its way to this team, from the mediator's relayed transfer_out.
struct OnTheWay
{
  std::string robot, from_team;
  int step = 0;  // the lender's step of the transfer_out
};

// A team that reported broken commitments to the mediator and holds its robots at `step` for the
// re-coordination (docs/execution.md, "The hold"): a restarted executor holds again instead of
// re-running the step or reporting again.
struct HoldProgress
{
  bool holding = false;
  std::string why;                   // the failure that led to the report
  std::vector<Commitment> reported;  // the commitments reported broken
  bool queued = false;               // the report waits behind another team's re-coordination
  long long mediator_status_ns = 0;  // stamp of the mediator's status when the hold began
};

struct ExecutorProgress
{
  // 2: typed mediator status (hold.mediator_status_ns), plan.assignment_ns; 3: the end's cause
  int version = 3;
  std::string run_id;  // the master's /run_id it was written in (never read in another run)
  std::string team;
  PlanData plan;       // the plan being run (its stamp, makespan, actions, commitments, robot types)
  int step = 0;        // the step reached: in flight, or the next one to start
  int steps_done = 0;  // steps completed (pose checks start after the first)
  int replans = 0;     // replans used
  std::string ended;   // "" running | done | failed
  std::string end_detail;
  std::string end_cause;                              // the end's ExecutionStatus cause ("" running)
  std::vector<std::string> end_robots;                // the robots it concerns
  std::vector<Commitment> commitments;                // the team's commitments (kept by every replan)
  std::map<std::string, std::string> robot_types;     // own robots -> type
  std::map<std::string, StateTracker::Entry> robots;  // the StateTracker's state, by plan name
  std::vector<std::string> done;                      // stages done, "<toy>:<stage>"
  std::map<std::string, std::string> bindings;        // borrowed name -> real robot
  std::set<std::pair<std::string, int>> lends;        // (robot, step) whose transfer_out was published
  std::map<std::string, OnTheWay> on_the_way;         // borrowed name -> the real robot released for it
  std::set<std::string> given_up;                     // borrowed robots that did not arrive
  std::map<std::string, std::string> dropped;         // robots out of the plan -> why
  std::vector<Cell> blocked, dropped_cells;
  std::string history;
  HoldProgress hold;  // written as `hold:` only while holding (absent: not holding)
};

// A transfer event addressed to the team (robot_arrived, or a relayed transfer_out), as the node
// keeps them beside the progress: robot_arrived is not latched, so an event the executor had
// received but not yet bound when it died would be lost; a restarted executor replays them
// (binding is idempotent).
struct TransferNote
{
  bool arrived = false;  // robot_arrived; false: transfer_out relayed to the team
  std::string robot, robot_type, from_team, borrowed_as;
  int step = 0;
};
std::string formatTransferNotes(const std::vector<TransferNote>& notes);
std::string parseTransferNotes(const std::string& text, const std::string& where, std::vector<TransferNote>& out);

// The progress as text (YAML, then `checksum: <16 hex>` over everything before it).
std::string formatProgress(const ExecutorProgress& p);
// Parses `text` (from `where`, for messages); empty on success, else one line: a missing or
// wrong checksum (truncated, damaged), YAML that does not parse, a field of the wrong type.
std::string parseProgress(const std::string& text, const std::string& where, ExecutorProgress& out);

}  // namespace factory_execution

#endif  // FACTORY_EXECUTION_EXECUTOR_PROGRESS_H
