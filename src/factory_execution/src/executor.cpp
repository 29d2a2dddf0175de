#include "factory_execution/executor.h"

#include <algorithm>
#include <deque>
#include <cmath>
#include <cstdio>

namespace factory_execution
{
namespace state
{
const char* const IDLE = "idle";
const char* const RUNNING = "running";
const char* const WAITING = "waiting";
const char* const REPLANNING = "replanning";
const char* const DONE = "done";
const char* const FAILED = "failed";
}  // namespace state

namespace cause
{
const char* const NONE = "none";
const char* const TASK_FAILED = "task_failed";
const char* const STEP_TIMEOUT = "step_timeout";
const char* const DEVIATION = "deviation";
const char* const ROBOT_LOST = "robot_lost";
const char* const SERVER_LOST = "server_lost";
const char* const ROBOT_UNREACHABLE = "robot_unreachable";
const char* const POSE_SOURCE_SILENT = "pose_source_silent";
const char* const ARRIVAL = "arrival";
const char* const ARRIVAL_TIMEOUT = "arrival_timeout";
const char* const UNEXPECTED_ARRIVAL = "unexpected_arrival";
const char* const OBSTACLE = "obstacle";
const char* const RESTART_MISMATCH = "restart_mismatch";
const char* const REPLAN_FAILED = "replan_failed";
const char* const PLAN_REJECTED = "plan_rejected";
const char* const HOLD = "hold";
const char* const RECOORDINATION_FAILED = "recoordination_failed";
const char* const NOT_STARTED = "not_started";
const char* const RUN_STORE = "run_store";
const char* const PAUSED = "paused";
}  // namespace cause

namespace mediator
{
const char* const COORDINATING = "coordinating";
const char* const DONE = "done";
const char* const RECOORDINATING = "recoordinating";
const char* const RECOORDINATED = "recoordinated";
const char* const ERROR = "error";
}  // namespace mediator

namespace
{
bool listed(const std::vector<std::string>& names, const std::string& name)
{
  return std::find(names.begin(), names.end(), name) != names.end();
}
}  // namespace

bool MediatorStatus::serves(const std::string& team) const
{
  return listed(teams, team);
}

bool MediatorStatus::assigns(const std::string& team) const
{
  return listed(assigned, team);
}

namespace
{
// "2.5 s"
std::string secs(double s)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f s", s);
  return buf;
}

// "30 s" for parameters, which are mostly whole seconds
std::string param(double s)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g s", s);
  return buf;
}

std::string joined(const std::vector<std::string>& names)
{
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A cause with its robots.
Cause because(const char* kind, const std::vector<std::string>& robots = {})
{
  Cause c;
  c.kind = kind;
  c.robots = robots;
  return c;
}

bool startsWith(const std::string& s, const char* prefix)
{
  return s.compare(0, std::string(prefix).size(), prefix) == 0;
}

// "<robot>: <reason>"; drivers often name the robot themselves, so not twice.
std::string robotSays(const std::string& robot, const std::string& reason)
{
  return startsWith(reason, (robot + ": ").c_str()) ? reason : robot + ": " + reason;
}
}  // namespace

bool blocksTarget(TaskFailure f)
{
  return f == TaskFailure::STALLED || f == TaskFailure::TIMEOUT || f == TaskFailure::INVALID_GOAL ||
         f == TaskFailure::OTHER;
}

bool isTransient(TaskFailure f)
{
  return f == TaskFailure::LINK_LOST || f == TaskFailure::HARDWARE_ERROR;
}

std::string describeTask(const RobotTask& task)
{
  if (task.action == "move")
    return "move to " + formatCell(task.to);
  if (task.action == "change_tool")
    return "change_tool to " + (task.tool.empty() ? std::string("none") : task.tool);
  if (task.action == "process")
    return "process " + task.toy + "/" + task.stage;
  if (task.action == "charge")
    return "charge " + task.target;
  return task.action;
}

Executor::Executor(const ExecutorSettings& settings, ExecutorIo& io) : settings_(settings), io_(io) {}

void Executor::setGeometry(const WorkspaceGeometry& geometry)
{
  geometry_ = geometry;
  have_geometry_ = geometry.cell_size > 0;
}

void Executor::setBatteryCapacity(const std::string& robot, int capacity)
{
  capacities_[robot] = capacity;
  tracker_.setCapacity(robot, capacity);
}

void Executor::setBorrowedCapacity(const std::string& robot_type, int capacity)
{
  borrowed_capacities_[robot_type] = capacity;
}

void Executor::setPitStop(const Cell& pit_stop)
{
  pit_stop_ = pit_stop;
  have_pit_stop_ = true;
}

void Executor::setLineCells(const std::vector<Cell>& cells)
{
  line_cells_ = std::set<Cell>(cells.begin(), cells.end());
}

bool Executor::keptFree(const Cell& c) const
{
  return line_cells_.count(c) || (have_pit_stop_ && c == pit_stop_);
}

void Executor::addBorrowed(const std::string& borrowed, const Cell* seen_at)
{
  tracker_.addRobot(borrowed);
  const auto capacity = borrowed_capacities_.find(borrowedType(borrowed));
  if (capacity != borrowed_capacities_.end())
    tracker_.setCapacity(borrowed, capacity->second);
  noteSeen(borrowed);
  Cell c;
  if (seen_at)
    tracker_.setCell(borrowed, *seen_at);
  else if (poseCell(borrowed, c))
    tracker_.setCell(borrowed, c);
  else if (have_pit_stop_)
    tracker_.setCell(borrowed, pit_stop_);  // arrived: the transport left it at the pit stop
}

// ---------------------------------------------------------------- status and time

void Executor::publish(const std::string& st, int step, const std::vector<std::string>& busy, const std::string& detail,
                       const Cause& why)
{
  StatusReport s;
  s.state = st;
  s.step = step;
  s.makespan = schedule_.makespan();
  s.busy = busy;
  s.cause = why;
  s.detail = detail;
  io_.publishStatus(s);
  if (st != last_state_ || detail != last_detail_)
  {
    const std::string line = settings_.team + ": " + st + ": " + detail;
    if (st == state::FAILED)
      io_.log(LogLevel::ERROR, settings_.team + ": execution failed: " + detail);
    else if (st != state::RUNNING || step == 0)
      io_.log(LogLevel::INFO, line);
    else
      io_.log(LogLevel::DEBUG, line);
  }
  last_state_ = st;
  last_detail_ = detail;
}

void Executor::fail(int step, const std::string& detail, const Cause& why, bool with_step)
{
  failed_ = true;
  failed_step_ = step;
  failed_cause_ = why;
  failed_detail_ = (with_step ? "step " + std::to_string(step) + ": " : std::string()) + detail + " (" +
                   secs(elapsed()) + " into the run)";
  publish(state::FAILED, step, {}, failed_detail_, why);
  ended_ = state::FAILED;
  keep(step);  // a restarted executor reports the same failure instead of running again
}

void Executor::setWhy(const char* kind, const std::vector<std::string>& robots, const std::string& text)
{
  why_ = text;
  why_cause_ = because(kind, robots);
}

bool Executor::pause(double seconds)
{
  const double until = io_.now() + std::max(0.0, seconds);
  while (!io_.shuttingDown())
  {
    const double left = until - io_.now();
    if (left <= 0)
      return true;
    io_.sleep(std::min(settings_.poll_period_s, left));
  }
  return false;
}

bool Executor::healthy(const ServerLink& link) const
{
  return link.connected && link.status_age_s <= settings_.server_lost_s;
}

bool Executor::freshPose(const std::string& plan_name, PoseSample& pose)
{
  return io_.robotPose(realName(plan_name), pose) && pose.age_s <= settings_.pose_timeout_s;
}

bool Executor::poseCell(const std::string& plan_name, Cell& cell)
{
  PoseSample pose;
  if (!have_geometry_ || !freshPose(plan_name, pose))
    return false;
  cell = geometry_.cellAt(pose.x, pose.y);
  return geometry_.contains(cell);
}

std::set<Cell> Executor::occupied() const
{
  std::set<Cell> out = obstacles_.static_cells;
  for (const auto& c : obstacles_.perceived_cells)
  {
    if (!keptFree(c))
      out.insert(c);
    else if (ignored_perceived_.insert(c).second)
      io_.log(LogLevel::WARN,
              settings_.team + ": perceived obstacle at " + formatCell(c) +
                  " ignored: the pit stop and the line cells stay free, as the team planner keeps them");
  }
  return out;
}

// ---------------------------------------------------------------- the run

RunOutcome Executor::run()
{
  run_start_ = io_.now();
  publish(state::IDLE, 0, {},
          settings_.start_mode == "mediator" ? "waiting for the plan and the mediator" : "waiting for the plan");
  auto ended = [this]() {
    RunOutcome out;
    out.state = failed_ ? state::FAILED : "stopped";
    out.step = failed_step_;
    out.cause = failed_cause_;
    out.detail = failed_ ? failed_detail_ : "shutting down";
    out.replans = replans_;
    return out;
  };
  PlanData first;
  if (!waitForStart(first))
    return ended();
  int t = 0;
  Next pending = Next::GO;  // a restart that does not match goes to a replan at once
  ExecutorProgress stored;
  switch (readProgress(stored))
  {
    case Stored::UNUSABLE: return ended();
    case Stored::FOUND:
      if (!stored.ended.empty())
      {
        // The run had ended before the restart: say so again, run nothing.
        adopt(stored.plan, StepSchedule(stored.plan.actions, stored.plan.makespan));
        RunOutcome out;
        out.state = stored.ended;
        out.step = stored.step;
        out.detail = stored.end_detail;
        out.cause = because(stored.end_cause.c_str(), stored.end_robots);
        out.replans = stored.replans;
        failed_ = stored.ended == state::FAILED;
        failed_step_ = stored.step;
        failed_detail_ = stored.end_detail;
        failed_cause_ = out.cause;
        io_.log(LogLevel::WARN,
                settings_.team + ": restarted after the run ended (" + stored.ended + "); nothing to run");
        publish(stored.ended, stored.step, {}, stored.end_detail, out.cause);
        return out;
      }
      if (!resume(stored, first, t, pending))
        return ended();
      if (hold_.holding)
      {
        const HoldProgress hold = hold_;
        if (!endHold(t, holdForRecoordination(t, true, hold.why, hold.queued, &hold.mediator_status_ns)))
          return ended();
      }
      break;
    case Stored::NONE:
      if (!adoptFirstPlan(first))
        return ended();
      break;
  }
  if (!waitForServersAtStart())
    return ended();
  seedCellsFromPoses();
  keep(t);
  char line[200];
  std::snprintf(line, sizeof(line), "%s: executing plan: makespan %d, %zu robot(s), step %.2f s, up to %d replan(s)",
                settings_.team.c_str(), schedule_.makespan(), tracker_.robots().size(), settings_.step_duration_s,
                settings_.max_replans);
  io_.log(LogLevel::INFO, line);
  const double started = io_.now();
  while (t < schedule_.makespan())
  {
    if (io_.shuttingDown())
      return ended();
    Next next = pending != Next::GO ? pending : boundary(t);
    pending = Next::GO;
    if (next == Next::GO)
    {
      keep(t);  // step t reached: a restart from here re-issues its tasks
      const double step_start = io_.now();
      next = runStep(t);
      if (next == Next::GO)
      {
        ++steps_done_;
        ++t;
        keep(t);
        if (!pause(settings_.step_duration_s - (io_.now() - step_start)))
          return ended();
        continue;
      }
    }
    if (next == Next::REPLAN && replan(t))
    {
      keep(t);
      continue;
    }
    return ended();
  }
  RunOutcome out;
  out.state = state::DONE;
  out.step = schedule_.makespan();
  out.replans = replans_;
  out.detail = "all " + std::to_string(schedule_.makespan()) + " step(s) executed in " + secs(io_.now() - started);
  if (replans_)
    out.detail += ", after " + std::to_string(replans_) + " replan(s)";
  out.detail += history_;
  publish(state::DONE, schedule_.makespan(), {}, out.detail);
  ended_ = state::DONE;
  failed_detail_ = out.detail;  // kept as the end's detail
  failed_cause_ = Cause();
  keep(schedule_.makespan());
  return out;
}

bool Executor::waitForStart(PlanData& plan)
{
  const double deadline = io_.now() + settings_.start_timeout_s;
  const bool mediator = settings_.start_mode == "mediator";
  bool got = false, ready = false;
  double ready_at = 0.0;
  while (!io_.shuttingDown())
  {
    PlanData p;
    if (io_.takePlan(p))
    {
      plan = p;  // the newest one: the team's plan is published before the mediator's status
      got = true;
    }
    const MediatorStatus ms = io_.mediatorStatus();
    if (mediator && ms.is(mediator::ERROR))
    {
      fail(0, "not started: mediator reports " + ms.detail, because(cause::NOT_STARTED), false);
      return false;
    }
    // after a re-coordination the mediator's latched status says so instead of DONE (a
    // restarted executor starts on it); a team it assigned starts on the plan of that assignment
    const bool signal = ms.is(mediator::DONE) || ms.is(mediator::RECOORDINATED);
    if (got && (!mediator || (signal && (!ms.assigns(settings_.team) || ms.owns(plan)))) && !ready)
    {
      ready = true;
      ready_at = io_.now();
    }
    if (ready && io_.now() - ready_at >= settings_.settle_s)
      return true;
    if (io_.now() > deadline)
    {
      std::string what = !got ? "no plan on `plan`"
                              : "the mediator did not report done (" +
                                    (ms.state.empty() ? std::string("no /mediator/status")
                                                      : "last: " + ms.state + ", '" + ms.detail + "'") +
                                    ")";
      fail(0, "not started: " + what + " within " + param(settings_.start_timeout_s) + " (~start_timeout)",
           because(cause::NOT_STARTED), false);
      return false;
    }
    io_.sleep(0.05);
  }
  return false;
}

bool Executor::adoptFirstPlan(const PlanData& plan)
{
  StepSchedule s(plan.actions, plan.makespan);
  std::string invalid = s.validate();
  if (invalid.empty())
    invalid = checkCommitments(s, plan.commitments, plan.robot_types, {}, 0);
  if (!invalid.empty())
  {
    schedule_ = s;
    fail(0, "plan rejected: " + invalid, because(cause::PLAN_REJECTED));
    return false;
  }
  commitments_ = plan.commitments;
  robot_types_ = plan.robot_types;
  adopt(plan, s);
  std::set<std::string> own;
  for (const auto& kv : robot_types_)
    own.insert(kv.first);
  for (const auto& r : s.robots())
    if (!isBorrowedName(r))
      own.insert(r);
  for (const auto& r : own)
    tracker_.addRobot(r);
  return true;
}

bool Executor::waitForServersAtStart()
{
  for (const auto& r : schedule_.taskRobots())
  {
    if (isBorrowedName(r) || !tracker_.present(r))
      continue;  // checked when it arrives; or (a restart) lent or out of the plan already
    const double deadline = io_.now() + settings_.server_timeout_s;
    while (!healthy(io_.server(r)))
    {
      if (io_.shuttingDown())
        return false;
      if (io_.now() > deadline)
      {
        fail(0,
             r + ": action server " + io_.serverName(r) + " not available after " + param(settings_.server_timeout_s) +
                 " (~server_timeout); is its driver running?",
             because(cause::SERVER_LOST, { r }));
        return false;
      }
      io_.sleep(0.1);
    }
  }
  return true;
}

void Executor::seedCellsFromPoses()
{
  for (const auto& snap : tracker_.robots())
  {
    noteSeen(snap.robot);
    Cell c;
    if (!snap.cell_known && poseCell(snap.robot, c))
      tracker_.setCell(snap.robot, c);
  }
}

void Executor::noteSeen(const std::string& plan_name)
{
  PoseSample pose;
  if (io_.robotPose(realName(plan_name), pose))
    last_seen_[plan_name] = std::max(last_seen_.count(plan_name) ? last_seen_[plan_name] : -1e18,
                                     io_.now() - pose.age_s);
}

void Executor::adopt(const PlanData& plan, const StepSchedule& s)
{
  plan_ = plan;
  schedule_ = s;
}

std::string Executor::adoptWithCommitments(const PlanData& plan, const StepSchedule& s)
{
  const std::string changed = compareCommitments(commitments_, plan.commitments);
  commitments_ = plan.commitments;
  if (!plan.robot_types.empty())
    robot_types_ = plan.robot_types;
  adopt(plan, s);
  return changed;
}

// ---------------------------------------------------------------- run store (restarts)

void Executor::keep(int t)
{
  if (store_unusable_)
    return;
  ExecutorProgress p;
  p.run_id = settings_.run_id;
  p.team = settings_.team;
  p.plan = plan_;
  p.step = t;
  p.steps_done = steps_done_;
  p.replans = replans_;
  p.ended = ended_;
  p.end_detail = ended_.empty() ? std::string() : failed_detail_;
  p.end_cause = ended_.empty() ? std::string() : failed_cause_.kind;
  p.end_robots = ended_.empty() ? std::vector<std::string>() : failed_cause_.robots;
  p.commitments = commitments_;
  p.robot_types = robot_types_;
  p.robots = tracker_.entries();
  p.done = tracker_.done();
  p.bindings = bindings_.bindings();
  p.lends = lends_done_;
  p.on_the_way = on_the_way_;
  p.given_up = given_up_;
  p.dropped = dropped_;
  p.blocked = blocked_;
  p.dropped_cells = dropped_cells_;
  p.history = history_;
  p.hold = hold_;
  std::string error;
  if (io_.saveProgress(formatProgress(p), error))
  {
    if (keep_failed_)
      io_.log(LogLevel::INFO, settings_.team + ": run store written again (step " + std::to_string(t) + ")");
    keep_failed_ = false;
    return;
  }
  if (!keep_failed_)
    io_.log(LogLevel::ERROR, settings_.team + ": " + error + "; a restart of this executor would resume from " +
                                 "the last progress kept, or from step 0");
  keep_failed_ = true;
}

Executor::Stored Executor::readProgress(ExecutorProgress& p)
{
  std::string text, error;
  if (!io_.loadProgress(text, error))
  {
    if (error.empty())
      return Stored::NONE;
    // Unreadable: starting from step 0 would run steps (and lends) again, so stop clearly.
    store_unusable_ = true;
    fail(0,
         "restarted, but its run store cannot be read: " + error +
             "; not resumed (a restart from step 0 would run steps and lends again)",
         because(cause::RUN_STORE), false);
    return Stored::UNUSABLE;
  }
  const std::string where = io_.progressLocation();
  error = parseProgress(text, "the run store" + (where.empty() ? std::string() : " " + where), p);
  if (!error.empty())
  {
    store_unusable_ = true;
    fail(0, "restarted, but " + error + " (a restart from step 0 would run steps and lends again)",
         because(cause::RUN_STORE), false);
    return Stored::UNUSABLE;
  }
  if (p.run_id != settings_.run_id || p.team != settings_.team)
  {
    // Another run's (or team's) progress is never resumed; the host keys its store by run, so
    // this is a misplaced file.
    io_.log(LogLevel::WARN, settings_.team + ": the run store holds the progress of run '" + p.run_id + "', team '" +
                                p.team + "', not of this one (run '" + settings_.run_id +
                                "'); it is ignored and the plan starts at step 0");
    return Stored::NONE;
  }
  return Stored::FOUND;
}

bool Executor::resume(const ExecutorProgress& p, const PlanData& latched, int& t, Next& next)
{
  const StepSchedule stored(p.plan.actions, p.plan.makespan);
  std::string invalid = stored.validate();
  if (invalid.empty() && (p.step > p.plan.makespan))
    invalid = "step " + std::to_string(p.step) + " is past the plan's makespan " + std::to_string(p.plan.makespan);
  if (!invalid.empty())
  {
    schedule_ = stored;
    store_unusable_ = true;
    fail(p.step, "restarted, but the plan in its run store is not executable: " + invalid, because(cause::RUN_STORE));
    return false;
  }
  t = p.step;
  steps_done_ = p.steps_done;
  replans_ = p.replans;
  commitments_ = p.commitments;
  robot_types_ = p.robot_types;
  tracker_.restore(p.robots, p.done);
  for (const auto& kv : capacities_)
    tracker_.setCapacity(kv.first, kv.second);
  bindings_.restore(p.bindings);
  lends_done_ = p.lends;
  on_the_way_ = p.on_the_way;
  given_up_ = p.given_up;
  dropped_ = p.dropped;
  blocked_ = p.blocked;
  dropped_cells_ = p.dropped_cells;
  history_ = p.history + "; restarted at step " + std::to_string(t);
  adopt(p.plan, stored);
  if (p.hold.holding)
  {
    // It had reported and was holding its robots for the mediator: it holds again (the step is
    // not re-run, the report not sent again); a re-coordinated plan latched while it was down is
    // taken when the mediator's status says the re-coordination is done (run()).
    hold_ = p.hold;
    recoordination_seen_ = p.hold.mediator_status_ns;
    if (latched.stamp_ns > p.plan.stamp_ns && !samePlan(latched, p.plan))
    {
      pending_ = latched;
      pending_from_ = t;
    }
    bindArrivedWhileDown();
    io_.log(LogLevel::WARN, settings_.team + ": restarted: holding again at step " + std::to_string(t) +
                                " for the mediator's re-coordination it had " +
                                (p.hold.queued ? "been queued for" : "reported to") + " (" +
                                std::to_string(p.hold.reported.size()) + " commitment(s) reported)");
    return true;
  }
  const std::string at = settings_.team + ": restarted: resuming at step " + std::to_string(t) + " of " +
                         std::to_string(p.plan.makespan) + " (" + std::to_string(p.done.size()) + " stage(s) done, " +
                         std::to_string(p.replans) + " replan(s) used)";
  if (samePlan(latched, p.plan))
    io_.log(LogLevel::WARN, at + ": the latched plan is the one it ran");
  else if (latched.stamp_ns > p.plan.stamp_ns)
  {
    // A plan newer than the one it ran (a replan answered, or a new plan, while it was down):
    // taken if it fits the tracked state at t, as a new plan at a boundary would be.
    const StepSchedule s(latched.actions, latched.makespan);
    const std::string problem = checkPlan(latched, s, t, latched.commitments);
    if (problem.empty())
    {
      const std::string changed = adoptWithCommitments(latched, s);
      if (!changed.empty())
        io_.log(LogLevel::WARN, settings_.team + ": the later plan changes the team's commitments: " + changed);
      history_ += " with a later plan";
      io_.log(LogLevel::WARN, at + ": took the later latched plan, makespan " + std::to_string(latched.makespan));
    }
    else
    {
      io_.log(LogLevel::WARN, at + ": the later latched plan does not fit the tracked state (" + problem + ")");
      setWhy(cause::RESTART_MISMATCH, {},
             "restarted at step " + std::to_string(t) + " with a later plan that does not fit the tracked state (" +
                 problem + ")");
      next = Next::REPLAN;
    }
  }
  else
    // Older than the one it ran (a planner that lost its last plan): the executor's own copy is
    // the plan it checked and ran.
    io_.log(LogLevel::WARN, at + ": the latched plan is older than the one it ran; resuming that one (kept in the "
                                 "run store)");
  bindArrivedWhileDown();
  const std::string plan_why = why_;
  if (checkResumedPoses(t, next == Next::REPLAN) == Next::REPLAN)
  {
    why_ = plan_why.empty() ? why_ : plan_why + "; " + why_.substr(why_.find(" and the robots") + 5);
    why_cause_.kind = cause::RESTART_MISMATCH;
    next = Next::REPLAN;
  }
  else
    why_ = plan_why;
  return true;
}

void Executor::bindArrivedWhileDown()
{
  if (!have_geometry_)
    return;
  for (const auto& kv : on_the_way_)
  {
    const std::string& borrowed = kv.first;
    const std::string& robot = kv.second.robot;
    if (bindings_.isBound(borrowed) || given_up_.count(borrowed))
      continue;
    PoseSample pose;
    if (!io_.robotPose(robot, pose) || pose.age_s > settings_.pose_timeout_s)
      continue;
    const Cell c = geometry_.cellAt(pose.x, pose.y);
    if (!geometry_.contains(c))
      continue;  // still on its way (or elsewhere): its robot_arrived is waited for as usual
    std::string error;
    if (bindings_.bind({ borrowed }, borrowed, borrowedType(borrowed), robot, error).empty())
      continue;
    addBorrowed(borrowed, &c);
    io_.server(robot);
    io_.log(LogLevel::WARN, settings_.team + ": restarted: " + robot + " of " + kv.second.from_team +
                                " (released for " + borrowed + ") stands on " + formatCell(c) +
                                " of this workspace: bound as arrived (its robot_arrived may have come while the "
                                "executor was down)");
  }
}

Executor::Next Executor::checkResumedPoses(int t, bool replanning)
{
  if (!have_geometry_)
    return Next::GO;                    // no workspace: the poses cannot be compared (documented)
  std::map<std::string, Cell> targets;  // moves of step t: the old executor may have finished them
  for (const auto& a : schedule_.actionsAt(t))
    if (a.action == "move")
      targets[a.robot] = a.to;
  std::string mismatches;
  std::vector<std::string> moved;
  for (const auto& snap : tracker_.robots())
  {
    if (!snap.cell_known)
      continue;
    PoseSample pose;
    if (!freshPose(snap.robot, pose))
    {
      io_.log(LogLevel::WARN, settings_.team + ": restarted: no pose of " + realName(snap.robot) +
                                  " yet; its cell is checked at the next boundaries");
      continue;
    }
    const Cell c = geometry_.cellAt(pose.x, pose.y);
    factory_geometry::Point2D measured;
    measured.x = pose.x;
    measured.y = pose.y;
    if (c == snap.cell)
      continue;
    const auto target = targets.find(snap.robot);
    if (target != targets.end() && c == target->second && replanning)
    {
      tracker_.setCell(snap.robot, c);  // the replan starts from where its move took it
      reference_.erase(snap.robot);
      continue;
    }
    if (target != targets.end() && c == target->second)
    {
      // Its move of step t was done before the restart: the move is re-issued and the driver
      // succeeds at once (it is already there); until then it stands where it is, no deviation.
      reference_[snap.robot] = measured;
      io_.log(LogLevel::INFO, settings_.team + ": restarted: " + realName(snap.robot) + " is already on " +
                                  formatCell(c) + ", the target of its move of step " + std::to_string(t));
      continue;
    }
    moved.push_back(realName(snap.robot));
    mismatches += (mismatches.empty() ? "" : "; ") + realName(snap.robot) + " is on " + formatCell(c) +
                  ", the tracked state has " + formatCell(snap.cell) +
                  (target != targets.end()
                       ? " (its move of step " + std::to_string(t) + " goes to " + formatCell(target->second) + ")"
                       : std::string());
    if (geometry_.contains(c))
      tracker_.setCell(snap.robot, c);
    reference_[snap.robot] = measured;
  }
  if (mismatches.empty())
    return Next::GO;
  setWhy(cause::RESTART_MISMATCH, moved,
         "restarted at step " + std::to_string(t) +
             " and the robots are not where the tracked state has them: " + mismatches);
  return Next::REPLAN;
}

std::string Executor::missingRobot(const std::string& borrowed) const
{
  const auto it = on_the_way_.find(borrowed);
  return it == on_the_way_.end() ? borrowed : it->second.robot;
}

std::string Executor::describeMissing(const std::string& borrowed) const
{
  const auto it = on_the_way_.find(borrowed);
  if (it == on_the_way_.end())
    return borrowed;
  return borrowed + " (" + it->second.robot + " of " + it->second.from_team + ", released at step " +
         std::to_string(it->second.step) + ")";
}

// ---------------------------------------------------------------- step boundary

bool Executor::holdForOperator(int t)
{
  std::string reason;
  if (!io_.operatorPaused(reason))
    return true;
  const double since = io_.now();
  const std::string detail = "step " + std::to_string(t) + ": paused by the operator" +
                             (reason.empty() ? std::string() : " (" + reason + ")") + "; holding the robots";
  io_.log(LogLevel::WARN, settings_.team + ": " + detail);
  publish(state::WAITING, t, {}, detail, because(cause::PAUSED));
  while (io_.operatorPaused(reason))
  {
    if (io_.shuttingDown())
      return false;
    io_.sleep(0.1);
  }
  io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": resumed by the operator after " +
                              secs(io_.now() - since));
  return true;
}

Executor::Next Executor::boundary(int t)
{
  // The operator's pause comes first: nothing of the boundary (poses, obstacles, plans) is
  // judged while the factory stands; it is all looked at when it resumes.
  if (!holdForOperator(t))
    return Next::STOPPED;
  if (!processArrivals(t))
    return Next::FAILED;
  // Another team reported broken commitments: the mediator re-coordinates from step s and every
  // team holds at the boundary of s (docs/execution.md, "The hold").
  const MediatorStatus ms = io_.mediatorStatus();
  const int s = ms.from_step;
  if (ms.is(mediator::RECOORDINATING) && ms.stamp_ns != recoordination_seen_)
  {
    if (t > s)
    {
      // The mediator leaves out a team whose plan it believes ends by s; one that passed s
      // cannot hold there. It goes on with its plan; a re-coordinated plan from s that still
      // comes is refused at the next boundary (it reaches back), with a warning.
      io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) +
                                  ": the mediator re-coordinates from step " + std::to_string(s) +
                                  ", which this team has passed; it keeps its plan");
      recoordination_seen_ = ms.stamp_ns;
    }
    if (t == s && !holdForRecoordination(t, false, ms.detail))
      return io_.shuttingDown() ? Next::STOPPED : Next::FAILED;
  }
  Next next = takeOfferedPlan(t);
  if (next != Next::GO)
    return next;
  why_.clear();
  why_cause_ = Cause();
  if (steps_done_ > 0)
    waitForPosesAfterMoves();
  if (steps_done_ > 0 && !waitForPoseSource(t))
    return Next::STOPPED;
  const Next poses = steps_done_ > 0 ? checkPoses(t) : Next::GO;
  const std::string pose_why = why_;
  const Cause pose_cause = why_cause_;
  const Next obstacles = checkObstacles(t);
  if (poses == Next::REPLAN && obstacles == Next::REPLAN)
  {
    // the pose's cause first (it came first); the robots of both
    why_ = pose_why + "; " + why_;
    const std::vector<std::string> robots = why_cause_.robots;
    why_cause_ = pose_cause;
    for (const auto& r : robots)
      if (!listed(why_cause_.robots, r))
        why_cause_.robots.push_back(r);
  }
  else if (poses == Next::REPLAN)
  {
    why_ = pose_why;
    why_cause_ = pose_cause;
  }
  return poses == Next::REPLAN || obstacles == Next::REPLAN ? Next::REPLAN : Next::GO;
}

Executor::Next Executor::takeOfferedPlan(int t)
{
  if (pending_from_ >= 0 && t >= pending_from_)
  {
    const int from = pending_from_;
    pending_from_ = -1;
    const std::string problem = adoptRecoordinated(pending_, t, from);
    if (!problem.empty())
    {
      fail(t, "the re-coordinated plan (from step " + std::to_string(from) + ") is rejected: " + problem,
           because(cause::PLAN_REJECTED));
      return Next::FAILED;
    }
  }
  PlanData p;
  if (!io_.takePlan(p))
    return Next::GO;
  if (samePlan(p, plan_))
  {
    io_.log(LogLevel::DEBUG, settings_.team + ": the plan received again (the planner latches its answers)");
    plan_.assignment_ns = p.assignment_ns;  // the same plan under a new assignment
    return Next::GO;
  }
  // A plan of the mediator's re-coordination changes the commitments on purpose: it carries the
  // new assignment's stamp (the RECOORDINATED status's, or, still RECOORDINATING, another than
  // the plan in force). It may come before the boundary of s: it starts from the state the old
  // plan reaches at s, so the old plan runs until s and the new one is taken there.
  const MediatorStatus ms = io_.mediatorStatus();
  const bool recoordinated = ms.is(mediator::RECOORDINATED) && ms.owns(p);
  const bool coming = ms.is(mediator::RECOORDINATING) && p.assignment_ns != plan_.assignment_ns;
  const int from = recoordinated || coming ? ms.from_step : -1;
  if (from > t)
  {
    pending_ = p;
    pending_from_ = from;
    io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": a re-coordinated plan from step " +
                                std::to_string(from) + " arrived; it is taken at step " + std::to_string(from));
    if (recoordinated)
      recoordination_seen_ = ms.stamp_ns;
    return Next::GO;
  }
  if (from == t)
  {
    pending_from_ = -1;
    const std::string problem = adoptRecoordinated(p, t, from);
    if (!problem.empty())
    {
      fail(t, "the re-coordinated plan (from step " + std::to_string(from) + ") is rejected: " + problem,
           because(cause::PLAN_REJECTED));
      return Next::FAILED;
    }
    if (recoordinated)
      recoordination_seen_ = ms.stamp_ns;
    return Next::GO;
  }
  StepSchedule s(p.actions, p.makespan);
  const std::string problem = checkPlan(p, s, t, p.commitments);
  if (!problem.empty())
  {
    io_.log(LogLevel::WARN, settings_.team + ": a new plan (makespan " + std::to_string(p.makespan) +
                                ") arrived while executing step " + std::to_string(t) + "; it is ignored: " + problem);
    return Next::GO;
  }
  const std::string changed = adoptWithCommitments(p, s);
  if (!changed.empty())
    io_.log(LogLevel::WARN, settings_.team + ": the new plan changes the team's commitments: " + changed);
  history_ += "; new plan taken at step " + std::to_string(t);
  io_.log(LogLevel::INFO,
          settings_.team + ": step " + std::to_string(t) + ": took a new plan, makespan " + std::to_string(p.makespan));
  return Next::GO;
}

Executor::Next Executor::checkObstacles(int t)
{
  ObstacleSnapshot snap;
  if (io_.takeObstacles(snap))
    obstacles_ = snap;
  const std::set<Cell> now_occupied = occupied();
  std::set<Cell> fresh;
  for (const auto& c : now_occupied)
    if (!known_occupied_.count(c))
      fresh.insert(c);
  known_occupied_ = now_occupied;
  if (fresh.empty())
    return Next::GO;
  const PlanHit hit = findOnPlan(schedule_, t, tracker_.cells(), fresh);
  if (!hit.found)
  {
    std::string cells;
    for (const auto& c : fresh)
      if (obstacles_.perceived_cells.count(c))
        cells += (cells.empty() ? "" : " ") + formatCell(c);
    if (!cells.empty())
      io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": obstacle(s) " + cells +
                                  " away from the remaining plan: no replan");
    return Next::GO;
  }
  setWhy(cause::OBSTACLE, { realName(hit.robot) },
         "obstacle at " + formatCell(hit.cell) + " on the plan: " + hit.describe());
  return Next::REPLAN;
}

void Executor::waitForPosesAfterMoves()
{
  // A camera's pose is a frame's age old when it comes (render, detection and tf: 1-2 s on a
  // loaded machine); the one at hand when a move has just ended can show the robot on its way.
  const double since = io_.now();
  auto waiting = [this]() {
    for (const auto& m : moved_at_)
    {
      PoseSample pose;
      if (io_.robotPose(realName(m.first), pose) && io_.now() - pose.age_s < m.second)
        return true;
    }
    return false;
  };
  while (settings_.check_deviation && have_geometry_ && waiting() && io_.now() - since <= settings_.pose_timeout_s &&
         !io_.shuttingDown())
    io_.sleep(0.05);
}

Executor::Next Executor::checkPoses(int t)
{
  if (!settings_.check_deviation || !have_geometry_)
  {
    moved_at_.clear();
    return Next::GO;
  }
  const std::map<std::string, double> moved_at = std::move(moved_at_);
  moved_at_.clear();
  const double now = io_.now();
  const double tolerance_m = settings_.deviation_tolerance_cells * geometry_.cell_size;
  for (const auto& snap : tracker_.robots())
  {
    const std::string& p = snap.robot;
    PoseSample pose;
    const bool seen = io_.robotPose(realName(p), pose);
    noteSeen(p);
    const auto moved = moved_at.find(p);
    if (seen && moved != moved_at.end() && now - pose.age_s < moved->second && pose.age_s <= settings_.pose_timeout_s)
    {
      io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) + ": no pose of " + realName(p) +
                                  " taken since its move ended (the latest is " + secs(pose.age_s) +
                                  " old, ~pose_timeout " + param(settings_.pose_timeout_s) +
                                  "); its position is checked at the next boundary");
      continue;
    }
    if (!seen || pose.age_s > settings_.pose_timeout_s)
    {
      const auto since_it = last_seen_.find(p);
      if (since_it == last_seen_.end())
      {
        // The pose source does not cover this robot at all: it cannot be lost, only unchecked.
        if (unseen_warned_.insert(p).second)
          io_.log(LogLevel::WARN, settings_.team + ": no pose of " + realName(p) +
                                      " yet: its deviation and lost-robot checks wait for its first pose");
        continue;
      }
      const double since = since_it->second;
      if (now - since <= settings_.pose_timeout_s)
        continue;  // not long enough to call it lost
      setWhy(cause::ROBOT_LOST, { realName(p) },
             "robot lost: " + realName(p) + " not seen for " + secs(now - since) + " (~pose_timeout " +
                 param(settings_.pose_timeout_s) + ")" + (snap.cell_known ? "; last on " + formatCell(snap.cell) : ""));
      dropRobot(p, why_);
      return Next::REPLAN;
    }
    if (!snap.cell_known)
    {
      const Cell c = geometry_.cellAt(pose.x, pose.y);
      if (geometry_.contains(c))
        tracker_.setCell(p, c);  // first sighting of a robot that has not moved
      continue;
    }
    factory_geometry::Point2D ref;
    const auto r = reference_.find(p);
    if (r != reference_.end())
      ref = r->second;
    else
    {
      const factory_geometry::Pose2D centre = geometry_.cellCentre(snap.cell);
      ref.x = centre.x;
      ref.y = centre.y;
    }
    const double d = std::hypot(pose.x - ref.x, pose.y - ref.y);
    if (d <= tolerance_m)
      continue;
    const Cell at = geometry_.cellAt(pose.x, pose.y);
    // robots sharing the pit stop park on spots off its centre (up to its corners): anywhere in
    // it is where the plan has them
    if (have_pit_stop_ && snap.cell == pit_stop_ && at == pit_stop_)
      continue;
    char buf[240];
    std::snprintf(buf, sizeof(buf), "deviation: %s is %.2f m from %s %s (tolerance %.2f m = %g cell), in %s",
                  realName(p).c_str(), d, r != reference_.end() ? "where it stood on" : "the centre of",
                  formatCell(snap.cell).c_str(), tolerance_m, settings_.deviation_tolerance_cells,
                  formatCell(at).c_str());
    setWhy(cause::DEVIATION, { realName(p) }, buf);
    if (!geometry_.contains(at))
    {
      why_ += ", outside the workspace";
      dropRobot(p, why_);
      return Next::REPLAN;
    }
    tracker_.setCell(p, at);
    factory_geometry::Point2D measured;
    measured.x = pose.x;
    measured.y = pose.y;
    reference_[p] = measured;
    return Next::REPLAN;
  }
  return Next::GO;
}

bool Executor::waitForPoseSource(int t)
{
  if (!settings_.check_deviation || !have_geometry_)
    return true;
  // Every robot seen so far gone at once is the pose source gone (a restarted ar_localization,
  // a tf publisher), not the robots: wait for it before calling them lost. A lone robot unseen
  // is only ever this case, so it is called lost ~reconnect_timeout later than with others.
  auto silent = [this]() {
    int seen_before = 0;
    for (const auto& snap : tracker_.robots())
    {
      if (!last_seen_.count(snap.robot))
        continue;
      ++seen_before;
      PoseSample pose;
      if (freshPose(snap.robot, pose))
        return false;
    }
    return seen_before > 0;
  };
  if (!silent())
    return true;
  const double since = io_.now();
  const std::string detail = "step " + std::to_string(t) +
                             ": no fresh pose of any robot of the team: the pose "
                             "source is silent (restarted?); waiting up to " +
                             param(settings_.reconnect_timeout_s) + " (~reconnect_timeout) before calling them lost";
  io_.log(LogLevel::WARN, settings_.team + ": " + detail);
  publish(state::WAITING, t, {}, detail, because(cause::POSE_SOURCE_SILENT));
  while (silent())
  {
    if (io_.shuttingDown())
      return false;
    if (io_.now() - since > settings_.reconnect_timeout_s)
      return true;  // checkPoses calls them lost
    io_.sleep(0.1);
  }
  io_.log(LogLevel::INFO,
          settings_.team + ": step " + std::to_string(t) + ": robot poses back after " + secs(io_.now() - since));
  return true;
}

bool Executor::processArrivals(int t)
{
  // The plan's borrowed robots, and those the borrow commitments bring even if the plan does
  // not use them (after a replan): an arrival of one of them is no error.
  std::set<std::string> names;
  for (const auto& b : schedule_.borrowedRobots())
    names.insert(b);
  std::map<std::string, int> committed;
  for (const auto& c : commitments_)
    if (c.kind == "borrow")
      committed[c.robot_type] += c.count;
  for (const auto& kv : committed)
    for (int k = 1; k <= kv.second; ++k)
      names.insert("borrowed:" + kv.first + ":" + std::to_string(k));
  std::vector<std::string> expected;
  for (const auto& b : names)
    if (!given_up_.count(b))
      expected.push_back(b);
  for (const auto& d : io_.takeDepartures())
  {
    // The lender's transfer_out as the mediator relayed it: the real robot on its way.
    std::string as = d.borrowed_as;
    if (as.empty())
      for (const auto& b : expected)
        if (as.empty() && !bindings_.isBound(b) && !on_the_way_.count(b) && borrowedType(b) == d.robot_type)
          as = b;
    if (as.empty())
      continue;
    if (!on_the_way_.count(as))
      io_.log(LogLevel::INFO, settings_.team + ": " + d.robot + " of " + d.from_team + " is on its way as " + as +
                                  " (transfer_out at step " + std::to_string(d.step) + ")");
    OnTheWay w;
    w.robot = d.robot;
    w.from_team = d.from_team;
    w.step = d.step;
    on_the_way_[as] = w;
  }
  for (const auto& e : io_.takeArrivals())
  {
    if (given_up_.count(e.borrowed_as))
    {
      io_.log(LogLevel::WARN, settings_.team + ": " + e.robot + " arrived as " + e.borrowed_as +
                                  " after it was given up; the plan no longer uses it");
      continue;
    }
    std::string error;
    const std::string name = bindings_.bind(expected, e.borrowed_as, e.robot_type, e.robot, error);
    if (name.empty())
    {
      bool late = false;
      for (const auto& g : given_up_)
        late = late || (e.borrowed_as.empty() && borrowedType(g) == e.robot_type);
      if (late)
      {
        io_.log(LogLevel::WARN, settings_.team + ": " + e.robot + " (" + e.robot_type +
                                    ") arrived after a borrowed robot of that type was given up; it is not used");
        continue;
      }
      fail(t, error, because(cause::UNEXPECTED_ARRIVAL, { e.robot }));
      return false;
    }
    if (tracker_.present(name))
      continue;  // the same arrival seen twice
    io_.log(LogLevel::INFO, settings_.team + ": " + e.robot + " arrived from " + e.from_team + ", bound as " + name);
    io_.server(e.robot);  // start talking to its driver now, not at its first task
    addBorrowed(name, nullptr);
    keep(t);  // a restart knows the binding (robot_arrived is not latched)
  }
  return true;
}

void Executor::dropRobot(const std::string& plan_name, const std::string& why)
{
  Cell c;
  if (tracker_.cell(plan_name, c) && std::find(dropped_cells_.begin(), dropped_cells_.end(), c) == dropped_cells_.end())
    dropped_cells_.push_back(c);  // it is still there
  tracker_.remove(plan_name);
  dropped_[plan_name] = why;
  io_.log(LogLevel::WARN, settings_.team + ": " + realName(plan_name) + " leaves the team's plan: " + why);
}

// ---------------------------------------------------------------- one step

Executor::Next Executor::waitForArrivals(int t)
{
  for (const auto& a : schedule_.actionsAt(t))
  {
    if (!isBorrowedName(a.robot) || bindings_.isBound(a.robot))
      continue;
    const double deadline = io_.now() + settings_.arrival_timeout_s;
    bool announced = false;
    while (!bindings_.isBound(a.robot))
    {
      if (io_.shuttingDown())
        return Next::STOPPED;
      if (!processArrivals(t))
        return Next::FAILED;
      if (bindings_.isBound(a.robot))
        break;
      if (!announced)
      {
        publish(state::WAITING, t, {}, "waiting for " + a.robot + " to arrive",
                because(cause::ARRIVAL, { missingRobot(a.robot) }));
        announced = true;
      }
      if (io_.now() > deadline)
      {
        given_up_.insert(a.robot);
        setWhy(cause::ARRIVAL_TIMEOUT, { missingRobot(a.robot) },
               describeMissing(a.robot) + " did not arrive within " + param(settings_.arrival_timeout_s) +
                   " (~arrival_timeout; no robot_arrived for team " + settings_.team + ")");
        return Next::REPLAN;
      }
      io_.sleep(0.05);
    }
  }
  return Next::GO;
}

Executor::Next Executor::ensureServers(int t, const std::vector<std::string>& robots)
{
  for (const auto& p : robots)
  {
    const std::string r = realName(p);
    if (healthy(io_.server(r)))
      continue;
    const double lost_at = io_.now();
    publish(state::WAITING, t, {},
            "step " + std::to_string(t) + ": " + r + ": action server " + io_.serverName(r) +
                " not connected; waiting up to " + param(settings_.reconnect_timeout_s) + " (~reconnect_timeout)",
            because(cause::SERVER_LOST, { r }));
    while (!healthy(io_.server(r)))
    {
      if (io_.shuttingDown())
        return Next::STOPPED;
      if (io_.now() - lost_at > settings_.reconnect_timeout_s)
      {
        setWhy(cause::SERVER_LOST, { r },
               r + ": action server " + io_.serverName(r) + " not connected for " +
                   param(settings_.reconnect_timeout_s) + " (~reconnect_timeout); is its driver running?");
        dropRobot(p, why_);
        return Next::REPLAN;
      }
      io_.sleep(0.1);
    }
    io_.log(LogLevel::INFO, settings_.team + ": " + r + ": action server back after " + secs(io_.now() - lost_at));
  }
  return Next::GO;
}

std::set<std::string> Executor::cancelRunning(const std::vector<std::string>& busy)
{
  std::set<std::string> succeeded;
  std::set<std::string> waiting(busy.begin(), busy.end());
  for (const auto& r : busy)
    io_.cancelTask(r);
  const double deadline = io_.now() + settings_.cancel_timeout_s;
  while (!waiting.empty() && io_.now() < deadline && !io_.shuttingDown())
  {
    for (auto it = waiting.begin(); it != waiting.end();)
    {
      const TaskPoll poll = io_.pollTask(*it);
      if (poll.state == TaskState::SUCCEEDED)
        succeeded.insert(*it);
      if (poll.state != TaskState::PENDING && poll.state != TaskState::ACTIVE)
        it = waiting.erase(it);
      else
        ++it;
    }
    if (!waiting.empty())
      io_.sleep(settings_.poll_period_s);
  }
  return succeeded;
}

void Executor::stepFailed(int t, const std::vector<PlanAction>& planned, const std::set<std::string>& ok,
                          const std::set<std::string>& blocked_robots, const std::string& why, const Cause& cause)
{
  std::set<std::string> ok_plan, blocked_plan;
  for (const auto& r : ok)
    ok_plan.insert(bindings_.planName(r));
  for (const auto& r : blocked_robots)
    blocked_plan.insert(bindings_.planName(r));
  const StepFailure f = classifyFailedStep(t, planned, ok_plan, blocked_plan);
  tracker_.apply(f.succeeded);
  for (const auto& a : f.succeeded)
    if (a.action == "move")
    {
      reference_.erase(a.robot);
      moved_at_[a.robot] = io_.now();
    }
  for (const auto& c : f.blocked)
    if (std::find(blocked_.begin(), blocked_.end(), c) == blocked_.end())
      blocked_.push_back(c);
  // A move that did not succeed may have left its cell: place the robot where it is now.
  for (const auto& a : planned)
  {
    Cell c;
    if (a.action == "move" && !ok_plan.count(a.robot) && tracker_.present(a.robot) && poseCell(a.robot, c))
    {
      tracker_.setCell(a.robot, c);
      reference_.erase(a.robot);
    }
  }
  why_ = why;
  why_cause_ = cause;
}

Executor::Next Executor::runStep(int t)
{
  Next next = waitForArrivals(t);
  if (next != Next::GO)
    return next;
  if (!processArrivals(t))
    return Next::FAILED;
  const std::vector<PlanAction> planned = schedule_.actionsAt(t);
  std::vector<std::string> task_robots;
  for (const auto& a : planned)
    if (a.action != "lend")
      task_robots.push_back(a.robot);
  next = ensureServers(t, task_robots);
  if (next != Next::GO)
    return next;

  struct Running
  {
    std::string plan_name;
    RobotTask task;
    Cell from;
    bool from_known = false;
    double sent_at = 0.0;
    double disconnected_since = -1.0;  // -1: connected
    bool lost = false;                 // waiting for the server to come back
    double lost_at = 0.0;
    bool reissued = false;            // sent again after its server came back
    double unreachable_since = -1.0;  // the driver could not reach its robot (transient failure)
    double retry_at = -1.0;           // when to try the task again; -1: not waiting
  };
  std::map<std::string, Running> running;  // by real name
  std::vector<std::string> busy;
  for (const auto& a : planned)
  {
    const std::string r = realName(a.robot);
    if (a.action == "lend")
    {
      if (lends_done_.count({ r, t }))
      {
        io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": " + r +
                                    " was lent before the restart; its transfer_out is not sent again");
        continue;
      }
      io_.publishTransferOut(r, a.team, t);
      lends_done_.insert({ r, t });
      keep(t);
      io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": " + r + " lent (transfer_out)");
      continue;
    }
    Running run;
    run.plan_name = a.robot;
    run.task.action = a.action;
    run.task.to = a.to;
    run.task.team = settings_.team;
    run.task.tool = a.tool;
    run.task.toy = a.toy;
    run.task.stage = a.stage;
    run.task.target = realName(a.target);
    run.task.step = t;
    run.task.timeout_s = settings_.goal_timeout_s;
    run.from_known = tracker_.cell(a.robot, run.from);
    run.sent_at = io_.now();
    io_.sendTask(r, run.task);
    running[r] = run;
    busy.push_back(r);
  }
  StepBarrier barrier;
  barrier.start(t, busy);
  std::set<std::string> ok, blocked_robots;
  publish(state::RUNNING, t, busy, "step " + std::to_string(t) + ": " + std::to_string(busy.size()) + " task(s)");
  auto others = [&](const std::string& except) {
    std::vector<std::string> v;
    for (const auto& r : barrier.busy())
      if (r != except)
        v.push_back(r);
    return v;
  };
  // The step cannot complete: cancel the others, keep what succeeded anyway, replan.
  auto giveUp = [&](const std::string& r, const std::string& why, const char* kind) {
    const std::set<std::string> done_anyway = cancelRunning(others(r));
    ok.insert(done_anyway.begin(), done_anyway.end());
    stepFailed(t, planned, ok, blocked_robots, why, because(kind, { r }));
    return Next::REPLAN;
  };
  // Sends a task again unless its robot has meanwhile left the move's path (then replans from
  // where it stands). Returns GO when sent.
  auto sendAgain = [&](const std::string& r, Running& run, const std::string& after) {
    Cell at;
    if (run.task.action == "move" && run.from_known && poseCell(run.plan_name, at) && at != run.from &&
        at != run.task.to)
      return giveUp(r,
                    r + ": " + after + " during its " + describeTask(run.task) + " and the robot is on " +
                        formatCell(at) + ", off its path " + formatCell(run.from) + "->" + formatCell(run.task.to),
                    cause::DEVIATION);
    io_.sendTask(r, run.task);
    run.sent_at = io_.now();
    run.retry_at = -1.0;
    return Next::GO;
  };
  while (!barrier.complete())
  {
    if (io_.shuttingDown())
      return Next::STOPPED;
    const double now = io_.now();
    std::vector<std::string> late;
    for (const auto& r : barrier.busy())
    {
      Running& run = running[r];
      if (run.lost)
      {
        if (healthy(io_.server(r)))
        {
          run.lost = false;
          run.disconnected_since = -1.0;
          io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) + ": " + r + ": action server " +
                                      io_.serverName(r) + " back after " + secs(now - run.lost_at));
          if (run.reissued)
            return giveUp(r,
                          r + ": action server " + io_.serverName(r) + " lost again during its " +
                              describeTask(run.task) + " (re-issued once already)",
                          cause::SERVER_LOST);
          // Nothing of the task took effect that re-issuing it would not finish: send it again.
          if (sendAgain(r, run, "its driver restarted") != Next::GO)
            return Next::REPLAN;
          run.reissued = true;
          publish(state::RUNNING, t, barrier.busy(),
                  "step " + std::to_string(t) + ": " + r + ": " + describeTask(run.task) +
                      " re-issued after its action server came back",
                  because(cause::SERVER_LOST, { r }));
        }
        else if (now - run.lost_at > settings_.reconnect_timeout_s)
        {
          const std::string why = r + ": action server " + io_.serverName(r) + " lost during its " +
                                  describeTask(run.task) + " and not back within " +
                                  param(settings_.reconnect_timeout_s) + " (~reconnect_timeout)";
          giveUp(r, why, cause::SERVER_LOST);
          dropRobot(run.plan_name, why);
          return Next::REPLAN;
        }
        continue;
      }
      if (run.retry_at >= 0)
      {
        if (now >= run.retry_at && sendAgain(r, run, "its driver could not reach it") != Next::GO)
          return Next::REPLAN;
        continue;
      }
      const TaskPoll poll = io_.pollTask(r);
      const ServerLink link = io_.server(r);
      if (poll.state == TaskState::SUCCEEDED)
      {
        barrier.finish(r, true, poll.reason);
        ok.insert(r);
        continue;
      }
      if (poll.state == TaskState::FAILED)
      {
        const std::string reason = poll.reason.empty() ? "failed" : poll.reason;
        if (isTransient(poll.failure))
        {
          // The driver cannot reach its robot (link down, restarted and not ready): try again.
          if (run.unreachable_since < 0)
          {
            run.unreachable_since = now;
            const std::string detail = "step " + std::to_string(t) + ": " + robotSays(r, reason) + "; trying its " +
                                       describeTask(run.task) + " again every " + param(settings_.retry_period_s) +
                                       " for up to " + param(settings_.reconnect_timeout_s) + " (~reconnect_timeout)";
            io_.log(LogLevel::WARN, settings_.team + ": " + detail);
            publish(state::WAITING, t, barrier.busy(), detail, because(cause::ROBOT_UNREACHABLE, { r }));
          }
          if (now - run.unreachable_since > settings_.reconnect_timeout_s)
          {
            const std::string why = robotSays(r, reason) + " (still after " + param(settings_.reconnect_timeout_s) +
                                    ", ~reconnect_timeout)";
            giveUp(r, why, cause::ROBOT_UNREACHABLE);
            dropRobot(run.plan_name, why);
            return Next::REPLAN;
          }
          run.retry_at = now + settings_.retry_period_s;
          continue;
        }
        barrier.finish(r, false, reason);
        if (blocksTarget(poll.failure))
          blocked_robots.insert(r);
        continue;
      }
      // A goal the server forgot (it restarted) or a server that went away or silent.
      std::string lost_why;
      if (poll.state == TaskState::LOST)
        lost_why = "it no longer knows the goal";
      else if (!link.connected)
      {
        if (run.disconnected_since < 0)
          run.disconnected_since = now;
        if (now - run.disconnected_since >= settings_.server_lost_s)
          lost_why = "disconnected for " + secs(now - run.disconnected_since);
      }
      else
      {
        run.disconnected_since = -1.0;
        if (link.status_age_s > settings_.server_lost_s)
          lost_why = "no status for " + secs(link.status_age_s);
      }
      if (!lost_why.empty())
      {
        run.lost = true;
        run.lost_at = now;
        const std::string detail = "step " + std::to_string(t) + ": " + r + ": action server " + io_.serverName(r) +
                                   " lost (" + lost_why + ") during its " + describeTask(run.task) +
                                   "; waiting up to " + param(settings_.reconnect_timeout_s) +
                                   " for its driver to come back (~reconnect_timeout)";
        io_.log(LogLevel::WARN, settings_.team + ": " + detail);
        publish(state::WAITING, t, barrier.busy(), detail, because(cause::SERVER_LOST, { r }));
        continue;
      }
      if (now - run.sent_at > settings_.step_timeout_s)
        late.push_back(r);
    }
    if (barrier.failed())
      return giveUp(barrier.failedRobot(), barrier.failure(), cause::TASK_FAILED);
    if (!late.empty())
    {
      const std::set<std::string> done_anyway = cancelRunning(barrier.busy());
      ok.insert(done_anyway.begin(), done_anyway.end());
      std::vector<std::string> still;
      for (const auto& r : late)
        if (!ok.count(r))
          still.push_back(r);
      if (still.empty())
        continue;  // they finished while being cancelled
      blocked_robots.insert(still.begin(), still.end());
      stepFailed(t, planned, ok, blocked_robots,
                 "step barrier: " + joined(still) + " not done within " + param(settings_.step_timeout_s) +
                     " (~step_timeout)",
                 because(cause::STEP_TIMEOUT, still));
      return Next::REPLAN;
    }
    if (!barrier.complete())
      io_.sleep(settings_.poll_period_s);
  }
  tracker_.apply(planned);
  for (const auto& a : planned)
    if (a.action == "move")
    {
      reference_.erase(a.robot);
      moved_at_[a.robot] = io_.now();
    }
  return Next::GO;
}

// ---------------------------------------------------------------- replanning

std::string Executor::checkPlan(const PlanData& plan, const StepSchedule& s, int t,
                                const std::vector<Commitment>& commitments) const
{
  std::string problem = validateReplan(s, t);
  if (!problem.empty())
    return problem;
  std::set<std::string> arrived;
  for (const auto& kv : bindings_.bindings())
    arrived.insert(kv.first);
  problem = checkCommitments(s, commitments, plan.robot_types.empty() ? robot_types_ : plan.robot_types, arrived, t);
  if (!problem.empty())
    return "it breaks a commitment: " + problem;
  for (const auto& r : s.robots())
  {
    if (isBorrowedName(r))
    {
      if (given_up_.count(r))
        return "it uses " + r + ", which did not arrive";
      continue;
    }
    if (tracker_.present(r))
      continue;
    const auto d = dropped_.find(r);
    if (d != dropped_.end())
      return "it uses " + r + ", which left the team's plan (" + d->second + ")";
    return "it uses " + r + ", which is not in the team (lent, or unknown)";
  }
  const std::map<std::string, Cell> cells = tracker_.cells();
  problem = checkAgainstState(s, t, cells);
  if (!problem.empty())
    return "it does not start from the team's state: " + problem;
  // Perceived and static obstacles and robots that left the plan; a failed move's target is only
  // advice to the planner, which may keep it free (a line cell, the pit stop).
  std::set<Cell> blocked = occupied();
  blocked.insert(dropped_cells_.begin(), dropped_cells_.end());
  for (const auto& kv : cells)
    blocked.erase(kv.second);  // cells under robots are not obstacles for them
  const PlanHit hit = findOnPlan(s, t, cells, blocked, false);
  if (hit.found)
    return "in it " + hit.describe() + ", which is blocked or an obstacle";
  return "";
}

bool Executor::replan(int t)
{
  const std::string why = why_;
  const Cause trigger = why_cause_;  // a fault it cannot replan around stays the failure's cause
  if (replans_ >= settings_.max_replans)
  {
    fail(t,
         why + "; " +
             (settings_.max_replans == 0
                  ? std::string("replanning is off (~max_replans 0)")
                  : "no replan left (~max_replans " + std::to_string(settings_.max_replans) + ")"),
         trigger);
    return false;
  }
  ReplanRequest req;
  req.from_step = t;
  std::set<Cell> robot_cells;
  for (auto snap : tracker_.robots())
  {
    Cell c = snap.cell;
    if (!snap.cell_known && !poseCell(snap.robot, c))
    {
      if (schedule_.firstStep(snap.robot) < 0)
      {
        io_.log(LogLevel::WARN,
                settings_.team + ": " + snap.robot + " has no action in the plan and no pose: left out of the replan");
        continue;
      }
      fail(t,
           why + "; cannot replan: the cell of " + realName(snap.robot) +
               " is unknown (no executed move, no localisation)",
           trigger);
      return false;
    }
    tracker_.setCell(snap.robot, c);
    snap.cell = c;
    snap.cell_known = true;
    req.robots.push_back(snap);
    robot_cells.insert(c);
  }
  req.done = tracker_.done();
  std::set<Cell> extra(blocked_.begin(), blocked_.end());
  extra.insert(dropped_cells_.begin(), dropped_cells_.end());
  for (const auto& c : obstacles_.perceived_cells)
    if (!keptFree(c))
      extra.insert(c);
  for (const auto& c : extra)
    if (!robot_cells.count(c))
      req.extra_obstacles.push_back(c);
  publish(state::REPLANNING, t, {},
          "step " + std::to_string(t) + ": replanning (" + std::to_string(replans_ + 1) + "/" +
              std::to_string(settings_.max_replans) + ") after " + why,
          trigger);
  io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) + ": asking for a new plan (" +
                              std::to_string(req.robots.size()) + " robot(s), " + std::to_string(req.done.size()) +
                              " stage(s) done, " + std::to_string(req.extra_obstacles.size()) + " extra obstacle(s))");
  const ReplanReply reply = io_.replan(req, settings_.replan_wait_s, settings_.replan_timeout_s);
  if (io_.shuttingDown())
    return false;
  if (!reply.ok)
  {
    if (reply.planner_answered && settings_.recoord_timeout_s > 0)
      return reportAndHold(t, why + "; replan failed: " + reply.error, trigger);
    fail(t, why + "; replan failed: " + reply.error, because(cause::REPLAN_FAILED, trigger.robots));
    return false;
  }
  const StepSchedule s(reply.plan.actions, reply.plan.makespan);
  std::string problem = compareCommitments(commitments_, reply.plan.commitments);
  if (!problem.empty())
    problem = "it changes the team's commitments: " + problem;
  else
    problem = checkPlan(reply.plan, s, t, commitments_);
  if (!problem.empty())
  {
    fail(t, why + "; replanned plan rejected: " + problem, because(cause::PLAN_REJECTED, trigger.robots));
    return false;
  }
  ++replans_;
  adopt(reply.plan, s);
  history_ += "; replanned at step " + std::to_string(t) + " (" + why + ")";
  io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) + ": replanned (" + std::to_string(replans_) +
                              "/" + std::to_string(settings_.max_replans) + "): new makespan " +
                              std::to_string(s.makespan()));
  return true;
}

// ---------------------------------------------------------------- re-coordination

std::string Executor::adoptRecoordinated(const PlanData& p, int t, int from)
{
  // The new commitments replace the old ones on purpose; robots given up belong to the old ones.
  const std::set<std::string> given_up = given_up_;
  given_up_.clear();
  const StepSchedule sched(p.actions, p.makespan);
  const std::string problem = checkPlan(p, sched, t, p.commitments);
  if (!problem.empty())
  {
    given_up_ = given_up;
    return problem;
  }
  const std::string changed = adoptWithCommitments(p, sched);
  ++recoordinations_;
  history_ += "; re-coordinated from step " + std::to_string(from) + " at step " + std::to_string(t);
  io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) +
                              ": took the re-coordinated plan (from step " + std::to_string(from) + "), makespan " +
                              std::to_string(p.makespan) + (changed.empty() ? "" : "; commitments: " + changed));
  return "";
}

bool Executor::reportAndHold(int t, const std::string& why, const Cause& trigger)
{
  // What the team can no longer keep: the borrows whose robot it gave up, else every commitment
  // still ahead.
  // The reason names no cell and no robot of the team (the failure's own text may: it stays in
  // the team's status); a borrowed robot's plan name is the mediator's own numbering.
  BrokenReport report;
  report.step = t;
  std::vector<std::string> missing;
  for (const auto& g : given_up_)
    missing.push_back(g);
  for (const auto& c : commitments_)
  {
    bool lost = false;
    for (const auto& g : given_up_)
      lost = lost || (c.kind == "borrow" && c.robot_type == borrowedType(g) && c.step <= t);
    if (lost)
      report.commitments.push_back(c);
  }
  if (report.commitments.empty())
    for (const auto& c : commitments_)
      if (c.step >= t)
        report.commitments.push_back(c);
  report.reason = missing.empty() ? "its replan after a failure at step " + std::to_string(t) +
                                        " has no plan that meets its commitments"
                                  : joined(missing) +
                                        " did not arrive (~arrival_timeout) and its replan has no "
                                        "plan without " +
                                        (missing.size() == 1 ? "it" : "them");
  const ReportReply reply = io_.reportBroken(report, settings_.replan_wait_s);
  if (io_.shuttingDown())
    return false;
  if (!reply.accepted)
  {
    fail(t, why + "; not re-coordinated: " + reply.error, because(cause::RECOORDINATION_FAILED, trigger.robots));
    return false;
  }
  io_.log(LogLevel::WARN, settings_.team + ": step " + std::to_string(t) + ": reported to the mediator (" +
                              std::to_string(report.commitments.size()) + " commitment(s) it cannot keep)" +
                              (reply.queued ? "; queued behind the re-coordination under way" : ""));
  // Kept: a restarted executor holds again instead of re-running step t or reporting again.
  hold_.holding = true;
  hold_.why = why;
  hold_.reported = report.commitments;
  hold_.queued = reply.queued;
  hold_.mediator_status_ns = recoordination_seen_;
  keep(t);
  return endHold(t, holdForRecoordination(t, true, why, reply.queued));
}

bool Executor::endHold(int t, bool held)
{
  if (io_.shuttingDown() && !held)
    return false;  // the hold stays in the run store: a restart holds again
  hold_ = HoldProgress();
  if (held)
    keep(t);
  return held;
}

bool Executor::holdForRecoordination(int t, bool reporter, const std::string& why, bool queued,
                                     const long long* before_hold)
{
  const double deadline = io_.now() + settings_.recoord_timeout_s;
  publish(state::WAITING, t, {},
          "step " + std::to_string(t) + ": holding the robots for the mediator's re-coordination (" +
              (reporter ? "reported: " : "") + why + "); up to " + param(settings_.recoord_timeout_s) +
              " (~recoordination_timeout)",
          because(cause::HOLD));
  long long before = before_hold ? *before_hold : recoordination_seen_;
  // A queued report: the re-coordination under way is another team's; this team's is the one
  // whose status serves it.
  bool my_turn = !queued;
  std::vector<PlanData> offered;  // plans latched during the hold, newest last
  if (pending_from_ >= 0)
  {
    offered.push_back(pending_);  // taken before this boundary, for the step this team holds at
    pending_from_ = -1;
  }
  // Every status since the hold began, in order (a RECOORDINATED that assigns this team may be
  // replaced as the latest by the next re-coordination's RECOORDINATING within milliseconds).
  // Older ones (stamps up to the hold's) are history.
  const long long hold_start = before;
  std::deque<MediatorStatus> statuses;
  MediatorStatus latest = io_.mediatorStatus();
  if (latest.stamp_ns > hold_start)
    statuses.push_back(latest);
  while (!io_.shuttingDown())
  {
    for (const MediatorStatus& m : io_.takeMediatorStatuses())
      if (m.stamp_ns > hold_start && (statuses.empty() || m.stamp_ns > statuses.back().stamp_ns))
      {
        statuses.push_back(m);
        latest = m;
      }
    PlanData p;
    if (io_.takePlan(p))
      offered.push_back(p);
    // The oldest status not yet dealt with; one that waits for its plan stays first.
    MediatorStatus ms = statuses.empty() ? latest : statuses.front();
    const bool waiting_plan = ms.is(mediator::RECOORDINATED) && ms.stamp_ns != before &&
                              (my_turn || ms.serves(settings_.team) || ms.assigns(settings_.team));
    if (!statuses.empty() && !waiting_plan)
      statuses.pop_front();
    if (ms.is(mediator::ERROR))
    {
      fail(t, "held for the mediator's re-coordination, which failed: " + ms.detail,
           because(cause::RECOORDINATION_FAILED));
      return false;
    }
    if (ms.is(mediator::RECOORDINATING))
    {
      recoordination_seen_ = ms.stamp_ns;
      if (!my_turn && ms.serves(settings_.team))
      {
        my_turn = true;
        before = ms.stamp_ns;
      }
    }
    if (ms.is(mediator::RECOORDINATED) && ms.stamp_ns != before)
    {
      // The plan the status assigns this team carries its assignment stamp; it is latched before
      // the status but may reach us just after it, so a team it assigns waits for that plan.
      const bool mine = my_turn || ms.serves(settings_.team);
      const PlanData* plan = nullptr;
      for (const auto& o : offered)
        if (ms.owns(o))
          plan = &o;
      if (!ms.assigns(settings_.team) && !mine)
      {
        // Another team's re-coordination ended with nothing for this team: hold on for its own.
        recoordination_seen_ = ms.stamp_ns;
        before = ms.stamp_ns;
      }
      else if (!ms.assigns(settings_.team))
      {
        recoordination_seen_ = ms.stamp_ns;
        if (reporter)
        {
          fail(t,
               "re-coordinated from step " + std::to_string(ms.from_step) +
                   " but the mediator assigned this team no new plan",
               because(cause::RECOORDINATION_FAILED));
          return false;
        }
        io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) + ": re-coordinated from step " +
                                    std::to_string(ms.from_step) + "; the team keeps its plan");
        return true;
      }
      else if (plan != nullptr)
      {
        recoordination_seen_ = ms.stamp_ns;
        if (!mine)
          // The re-coordination under way assigned this team a plan from the state it is held
          // at: it runs it (its queued report is served next, from that plan's state).
          io_.log(LogLevel::INFO, settings_.team + ": step " + std::to_string(t) +
                                      ": the re-coordination under way (from step " + std::to_string(ms.from_step) +
                                      ") gave this team a plan; it takes it while its queued report waits");
        const std::string problem = adoptRecoordinated(*plan, t, ms.from_step);
        if (!problem.empty())
        {
          fail(t, "the re-coordinated plan (from step " + std::to_string(ms.from_step) + ") is rejected: " + problem,
               because(cause::PLAN_REJECTED));
          return false;
        }
        return true;
      }
    }
    if (io_.now() > deadline)
    {
      fail(t,
           why + "; no re-coordination within " + param(settings_.recoord_timeout_s) +
               " (~recoordination_timeout; mediator: " + (ms.state.empty() ? "no status" : ms.state) +
               (ms.is(mediator::RECOORDINATED) && ms.assigns(settings_.team) ? ", its plan for this team not received"
                                                                             : "") +
               ")",
           because(cause::RECOORDINATION_FAILED));
      return false;
    }
    io_.sleep(0.05);
  }
  return false;
}

}  // namespace factory_execution
