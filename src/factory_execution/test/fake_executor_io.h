// A scripted ExecutorIo for the Executor's unit tests: a fake clock that only moves in
// sleep(), robots whose drivers follow a per-task script (succeed, fail, hang), can die,
// come back or go silent, poses that follow executed moves unless a script says otherwise,
// plans, arrivals and obstacle grids that appear at given times, and a scripted `replan`.
#ifndef FACTORY_EXECUTION_TEST_FAKE_EXECUTOR_IO_H
#define FACTORY_EXECUTION_TEST_FAKE_EXECUTOR_IO_H

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "factory_execution/executor.h"

namespace factory_execution
{
namespace testing_io
{
// What a driver does with one task.
struct Behaviour
{
  enum Kind
  {
    SUCCEED,
    FAIL,
    HANG,  // never ends (until cancelled)
  };
  Kind kind = SUCCEED;
  double duration_s = 1.0;                   // until it ends
  std::string reason;                        // FAIL: the driver's reason
  TaskFailure failure = TaskFailure::OTHER;  // FAIL: its code
  double end_dx = 0.0, end_dy = 0.0;         // a move ends this far [m] from the target centre
  std::function<void()> on_send;             // runs when the task is sent (e.g. to kill the driver)
};

struct FakeRobot
{
  // driver / action server
  bool connected = true;
  bool silent = false;  // connected, but no status messages (a hung driver)
  double silent_since = 0.0;
  double down_since = 0.0;
  bool forgot_goal = false;      // restarted: the goal in flight is unknown to the new server
  std::deque<Behaviour> script;  // one per task sent, then `usual`
  Behaviour usual;
  // the task in flight
  bool has_task = false;
  RobotTask task;
  Behaviour current;
  double sent_at = 0.0;
  bool cancelled = false;
  bool finished = false;
  std::vector<RobotTask> sent;  // every task sent, in order
  int cancels = 0;
  // localisation
  bool has_pose = false;
  bool visible = true;  // false: the pose stops being updated (robot lost)
  PoseSample pose;
  double pose_stamp = 0.0;
  double pose_latency_s = 0.0;  // > 0: the pose source hands out where the robot was this long ago
  std::deque<std::pair<double, PoseSample>> pose_history;  // (stamp, pose), oldest first
};

class FakeExecutorIo : public ExecutorIo
{
public:
  explicit FakeExecutorIo(const WorkspaceGeometry& geometry) : geometry_(geometry) {}

  // --- scripting ---
  double limit_s = 20000.0;  // fake time after which shuttingDown() (a run that never ends)
  MediatorStatus mediator;   // the mediator's latched status; set it with say()
  bool paused = false;       // the operator paused the factory (/factory/operator)
  std::string pause_reason;
  std::function<ReplanReply(const ReplanRequest&)> on_replan;  // unset: no service
  std::function<ReportReply(const BrokenReport&)> on_report;   // unset: no mediator to report to

  FakeRobot& robot(const std::string& name) { return robots_[name]; }
  // A robot standing on a cell centre, its driver up.
  FakeRobot& addRobot(const std::string& name, int x, int y)
  {
    FakeRobot& r = robots_[name];
    placeOn(name, makeCell(x, y));
    return r;
  }
  void placeOn(const std::string& name, const Cell& c, double dx = 0.0, double dy = 0.0)
  {
    FakeRobot& r = robots_[name];
    const factory_geometry::Pose2D p = geometry_.cellCentre(c);
    r.has_pose = true;
    r.pose.x = p.x + dx;
    r.pose.y = p.y + dy;
    r.pose_stamp = clock_;
  }
  void at(double t, std::function<void()> fn) { events_.push_back({ t, std::move(fn) }); }
  void offerPlan(const PlanData& p) { plans_.push_back(p); }
  // The mediator publishes `status`: a new stamp each time, as every publication has.
  void say(MediatorStatus status)
  {
    status.stamp_ns = ++statuses_;
    mediator = status;
    said_.push_back(status);
  }
  void arrive(const Arrival& a) { arrivals_.push_back(a); }
  void depart(const Arrival& a) { departures_.push_back(a); }
  // The run store: what a previous process kept (`stored` unset: none), or a read error.
  bool has_store = false;
  std::string stored;
  std::string store_error;  // loadProgress fails with it
  bool store_writable = true;
  int saves = 0;
  void grid(const ObstacleSnapshot& g) { grids_.push_back(g); }
  void killDriver(const std::string& name)
  {
    FakeRobot& r = robots_[name];
    r.connected = false;
    r.down_since = clock_;
  }
  void restartDriver(const std::string& name)
  {
    FakeRobot& r = robots_[name];
    r.connected = true;
    r.silent = false;
    r.forgot_goal = r.has_task && !r.finished;
  }
  void silence(const std::string& name)
  {
    FakeRobot& r = robots_[name];
    r.silent = true;
    r.silent_since = clock_;
  }

  // --- what happened ---
  std::vector<StatusReport> statuses;
  std::vector<std::pair<std::string, int>> transfers;  // (robot, step)
  std::vector<ReplanRequest> replans;
  std::vector<BrokenReport> reports;
  std::vector<std::pair<LogLevel, std::string>> logs;
  std::vector<std::pair<double, std::string>> status_times;  // (time, state)

  double clock() const { return clock_; }
  const StatusReport& last() const { return statuses.back(); }
  bool sawState(const std::string& s) const
  {
    for (const auto& st : statuses)
      if (st.state == s)
        return true;
    return false;
  }
  // A status in `state` with this cause and exactly these robots was published.
  bool sawCause(const std::string& state, const char* kind, const std::vector<std::string>& robots) const
  {
    for (const auto& st : statuses)
      if (st.state == state && st.cause.kind == kind && st.cause.robots == robots)
        return true;
    return false;
  }
  // Time of the first status whose detail contains `text`; -1 if none.
  double firstDetail(const std::string& text) const
  {
    for (size_t i = 0; i < statuses.size(); ++i)
      if (statuses[i].detail.find(text) != std::string::npos)
        return status_times[i].first;
    return -1.0;
  }
  bool logged(LogLevel level, const std::string& text) const
  {
    for (const auto& l : logs)
      if (l.first == level && l.second.find(text) != std::string::npos)
        return true;
    return false;
  }

  // --- ExecutorIo ---
  double now() override { return clock_; }
  void sleep(double seconds) override
  {
    clock_ += std::max(seconds, 1e-3);
    runEvents();
    for (auto& kv : robots_)
    {
      advance(kv.second);
      if (kv.second.visible && kv.second.has_pose)
      {
        kv.second.pose_stamp = clock_;
        kv.second.pose_history.emplace_back(clock_, kv.second.pose);
        while (kv.second.pose_history.size() > 1 && kv.second.pose_history.front().first < clock_ - 10.0)
          kv.second.pose_history.pop_front();
      }
    }
  }
  bool shuttingDown() override { return clock_ > limit_s; }

  bool takePlan(PlanData& plan) override
  {
    if (plans_.empty())
      return false;
    plan = plans_.back();  // the newest
    plans_.clear();
    return true;
  }
  MediatorStatus mediatorStatus() override { return mediator; }
  std::vector<MediatorStatus> takeMediatorStatuses() override
  {
    std::vector<MediatorStatus> out;
    out.swap(said_);
    if (out.empty())
      out.push_back(mediator);
    return out;
  }
  bool operatorPaused(std::string& reason) override
  {
    reason = pause_reason;
    return paused;
  }
  std::vector<Arrival> takeArrivals() override
  {
    std::vector<Arrival> out;
    out.swap(arrivals_);
    return out;
  }
  std::vector<Arrival> takeDepartures() override
  {
    std::vector<Arrival> out;
    out.swap(departures_);
    return out;
  }
  bool loadProgress(std::string& text, std::string& error) override
  {
    error = store_error;
    if (!error.empty() || !has_store)
      return false;
    text = stored;
    return true;
  }
  std::string progressLocation() override { return "/tmp/run_state/r1/team1_executor.yaml"; }
  bool saveProgress(const std::string& text, std::string& error) override
  {
    if (!store_writable)
    {
      error = "/tmp/run_state/r1/team1_executor.yaml: cannot write the node's state (Read-only file system)";
      return false;
    }
    ++saves;
    stored = text;
    has_store = true;
    return true;
  }
  bool takeObstacles(ObstacleSnapshot& obstacles) override
  {
    if (grids_.empty())
      return false;
    obstacles = grids_.back();
    grids_.clear();
    return true;
  }
  bool robotPose(const std::string& robot, PoseSample& pose) override
  {
    auto it = robots_.find(robot);
    if (it == robots_.end() || !it->second.has_pose)
      return false;
    if (it->second.pose_latency_s > 0.0)
    {
      const auto& history = it->second.pose_history;
      for (auto h = history.rbegin(); h != history.rend(); ++h)
        if (h->first <= clock_ - it->second.pose_latency_s)
        {
          pose = h->second;
          pose.age_s = clock_ - h->first;
          return true;
        }
      return false;
    }
    pose = it->second.pose;
    pose.age_s = clock_ - it->second.pose_stamp;
    return true;
  }

  ServerLink server(const std::string& robot) override
  {
    ServerLink l;
    auto it = robots_.find(robot);
    if (it == robots_.end())
      return l;
    l.connected = it->second.connected;
    if (!it->second.connected)
      l.status_age_s = clock_ - it->second.down_since;
    else if (it->second.silent)
      l.status_age_s = clock_ - it->second.silent_since;
    else
      l.status_age_s = 0.1;
    return l;
  }
  void sendTask(const std::string& robot, const RobotTask& task) override
  {
    FakeRobot& r = robots_[robot];
    r.sent.push_back(task);
    r.task = task;
    r.has_task = true;
    r.cancelled = false;
    r.finished = false;
    r.forgot_goal = false;
    r.sent_at = clock_;
    if (!r.script.empty())
    {
      r.current = r.script.front();
      r.script.pop_front();
    }
    else
      r.current = r.usual;
    if (r.current.on_send)
      r.current.on_send();
  }
  TaskPoll pollTask(const std::string& robot) override
  {
    TaskPoll p;
    auto it = robots_.find(robot);
    if (it == robots_.end() || !it->second.has_task)
      return p;
    FakeRobot& r = it->second;
    if (r.forgot_goal)
    {
      p.state = TaskState::LOST;
      return p;
    }
    if (!r.finished)
    {
      p.state = TaskState::ACTIVE;
      return p;
    }
    if (r.cancelled)
    {
      p.state = TaskState::FAILED;
      p.reason = "preempted";
      p.failure = TaskFailure::PREEMPTED;
    }
    else if (r.current.kind == Behaviour::FAIL)
    {
      p.state = TaskState::FAILED;
      p.reason = r.current.reason;
      p.failure = r.current.failure;
    }
    else
      p.state = TaskState::SUCCEEDED;
    return p;
  }
  void cancelTask(const std::string& robot) override
  {
    FakeRobot& r = robots_[robot];
    ++r.cancels;
    if (r.has_task && !r.finished && r.connected)
    {
      r.cancelled = true;
      r.finished = true;
    }
  }
  std::string serverName(const std::string& robot) override { return "/" + robot + "/execute"; }

  void publishStatus(const StatusReport& status) override
  {
    statuses.push_back(status);
    status_times.push_back({ clock_, status.state });
  }
  void publishTransferOut(const std::string& robot, const std::string& /*to_team*/, int step) override
  {
    transfers.push_back({ robot, step });
  }
  ReplanReply replan(const ReplanRequest& request, double /*wait_s*/, double /*timeout_s*/) override
  {
    replans.push_back(request);
    clock_ += 0.5;  // the planner thinks
    if (!on_replan)
    {
      ReplanReply r;
      r.error = "no replan: service /team1/replan not available";
      return r;
    }
    ReplanReply r = on_replan(request);
    if (r.ok)
      plans_.push_back(r.plan);  // the planner also latches its answer on `plan`
    return r;
  }
  ReportReply reportBroken(const BrokenReport& report, double wait_s) override
  {
    reports.push_back(report);
    if (!on_report)
      return ExecutorIo::reportBroken(report, wait_s);
    return on_report(report);
  }
  void log(LogLevel level, const std::string& text) override { logs.push_back({ level, text }); }

private:
  void runEvents()
  {
    // Events may add events: take the due ones first.
    std::vector<std::function<void()>> due;
    for (auto it = events_.begin(); it != events_.end();)
    {
      if (it->first <= clock_)
      {
        due.push_back(it->second);
        it = events_.erase(it);
      }
      else
        ++it;
    }
    for (auto& fn : due)
      fn();
  }
  void advance(FakeRobot& r)
  {
    if (!r.has_task || r.finished || !r.connected || r.silent || r.forgot_goal)
      return;
    if (r.current.kind == Behaviour::HANG || clock_ - r.sent_at < r.current.duration_s)
      return;
    r.finished = true;
    if (r.current.kind == Behaviour::SUCCEED && r.task.action == "move")
    {
      const factory_geometry::Pose2D c = geometry_.cellCentre(r.task.to);
      r.pose.x = c.x + r.current.end_dx;
      r.pose.y = c.y + r.current.end_dy;
      r.has_pose = true;
    }
  }

  WorkspaceGeometry geometry_;
  double clock_ = 0.0;
  std::map<std::string, FakeRobot> robots_;
  std::vector<std::pair<double, std::function<void()>>> events_;
  long long statuses_ = 0;
  std::vector<MediatorStatus> said_;  // statuses said since the last take
  std::vector<PlanData> plans_;
  std::vector<Arrival> arrivals_, departures_;
  std::vector<ObstacleSnapshot> grids_;
};

}  // namespace testing_io
}  // namespace factory_execution

#endif  // FACTORY_EXECUTION_TEST_FAKE_EXECUTOR_IO_H
