// executor: the per-team executor node (<team>/executor). Wiring only: params -> ExecutorSettings,
// messages <-> core types, actionlib clients for /<robot>/execute, poses from tf or robot_poses,
// the team planner's `replan` service, the latched `execution/status`, and the executor's run
// store (factory_geometry::RunStore under $ROS_HOME/cogfactory/run_state/<run_id>/, for a
// restart). The control loop and every decision about failures and restarts live in the ROS-free
// Executor (executor.h). See docs/execution.md and docs/reliability.md.
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <actionlib_msgs/GoalStatusArray.h>
#include <factory_msgs/CoordinationStatus.h>
#include <factory_msgs/ExecutionStatus.h>
#include <factory_msgs/ObstacleGrid.h>
#include <factory_msgs/OperatorState.h>
#include <factory_msgs/Plan.h>
#include <factory_msgs/Replan.h>
#include <factory_msgs/ReportBroken.h>
#include <factory_msgs/RobotPoseArray.h>
#include <factory_msgs/RobotTaskAction.h>
#include <factory_msgs/TransferEvent.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Int32.h>
#include <tf2_ros/transform_listener.h>
#include <xmlrpcpp/XmlRpcException.h>

#include "factory_execution/executor.h"
#include "factory_geometry/run_store.h"

namespace factory_execution
{
namespace
{
using Client = actionlib::SimpleActionClient<factory_msgs::RobotTaskAction>;
using SteadyClock = std::chrono::steady_clock;

double steadyNow()
{
  return std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
}

double number(XmlRpc::XmlRpcValue& v)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    return static_cast<int>(v);
  return static_cast<double>(v);
}

Cell toCell(const factory_msgs::Cell& m)
{
  return makeCell(m.x, m.y);
}

factory_msgs::Cell toMsg(const Cell& c)
{
  factory_msgs::Cell m;
  m.x = c.x;
  m.y = c.y;
  return m;
}

TaskFailure failureOf(uint8_t code)
{
  using R = factory_msgs::RobotTaskResult;
  switch (code)
  {
    case R::TIMEOUT: return TaskFailure::TIMEOUT;
    case R::STALLED: return TaskFailure::STALLED;
    case R::LINK_LOST: return TaskFailure::LINK_LOST;
    case R::LOW_BATTERY: return TaskFailure::LOW_BATTERY;
    case R::PREEMPTED: return TaskFailure::PREEMPTED;
    case R::INVALID_GOAL: return TaskFailure::INVALID_GOAL;
    case R::HARDWARE_ERROR: return TaskFailure::HARDWARE_ERROR;
    default: return TaskFailure::OTHER;
  }
}

PlanData toPlanData(const factory_msgs::Plan& msg, std::string& warning)
{
  PlanData p;
  p.makespan = msg.makespan;
  p.stamp_ns = static_cast<long long>(msg.header.stamp.toNSec());
  p.assignment_ns = static_cast<long long>(msg.assignment.toNSec());
  for (const auto& m : msg.actions)
  {
    PlanAction a;
    a.t = m.t;
    a.robot = m.robot;
    a.action = m.action;
    a.to = toCell(m.to);
    a.tool = m.tool;
    a.toy = m.toy;
    a.stage = m.stage;
    a.target = m.target;
    a.team = m.team;
    p.actions.push_back(a);
  }
  for (const auto& m : msg.commitments)
  {
    Commitment c;
    c.kind = m.kind;
    c.robot_type = m.robot_type;
    c.count = m.count;
    c.step = m.step;
    p.commitments.push_back(c);
  }
  if (msg.robots.size() == msg.robot_types.size())
  {
    for (size_t i = 0; i < msg.robots.size(); ++i)
      p.robot_types[msg.robots[i]] = msg.robot_types[i];
  }
  else
    warning = "plan: " + std::to_string(msg.robots.size()) + " robots but " + std::to_string(msg.robot_types.size()) +
              " robot_types; the types are ignored (lends are checked by count only)";
  return p;
}
}  // namespace

// ExecutorIo over ROS. Callbacks (spinner threads) buffer inputs; the Executor's thread reads them.
class RosExecutorIo : public ExecutorIo
{
public:
  RosExecutorIo(ros::NodeHandle& nh, const std::string& team, const std::string& map_frame, bool poses_from_topic)
    : nh_(nh)
    , client_nh_(nh)
    , team_(team)
    , map_frame_(map_frame)
    , poses_from_topic_(poses_from_topic)
    , tf_listener_(tf_buffer_)
  {
    // The action clients' callbacks run on the executor's own thread, between its calls:
    // SimpleActionClient is not thread-safe, and a spinner thread handling a goal's first
    // feedback while sendGoal is still storing its handle drops it with an ERROR ("Got a
    // callback on a goalHandle that we're not tracking").
    client_nh_.setCallbackQueue(&client_queue_);
  }

  void advertise()
  {
    status_pub_ = nh_.advertise<factory_msgs::ExecutionStatus>("execution/status", 1, true);
    // The step alone, for the mediator's re-coordination (it picks s from the teams' steps); the
    // status's detail names cells and robots, which must not reach it (docs/security.md).
    step_pub_ = nh_.advertise<std_msgs::Int32>("execution/step", 1, true);
    transfer_pub_ = nh_.advertise<factory_msgs::TransferEvent>("transfer_events", 10);
    plan_sub_ = nh_.subscribe("plan", 1, &RosExecutorIo::onPlan, this);
    transfer_sub_ = nh_.subscribe("transfer_events", 20, &RosExecutorIo::onTransfer, this);
    // A queue, not only the latest: statuses can follow each other within milliseconds.
    mediator_sub_ = nh_.subscribe("mediator_status", 20, &RosExecutorIo::onMediator, this);
    operator_sub_ = nh_.subscribe("operator", 1, &RosExecutorIo::onOperator, this);
    obstacles_sub_ = nh_.subscribe("obstacles", 1, &RosExecutorIo::onObstacles, this);
    if (poses_from_topic_)
      poses_sub_ = nh_.subscribe("robot_poses", 5, &RosExecutorIo::onPoses, this);
  }

  void stop() { stopping_ = true; }
  // The executor's run store; without one a restarted executor starts its plan from step 0.
  void setStore(std::unique_ptr<factory_geometry::RunStore> store) { store_ = std::move(store); }
  // Beside it, the transfer events addressed to the team (robot_arrived is not latched): those a
  // previous process received are replayed now (before advertise), and every new one is kept as
  // it comes, so an arrival received but not yet bound when the executor died is not lost.
  void setEventStore(std::unique_ptr<factory_geometry::RunStore> store)
  {
    events_store_ = std::move(store);
    std::string text;
    try
    {
      if (!events_store_->load(text))
        return;
    }
    catch (const factory_geometry::RunStoreError& e)
    {
      ROS_ERROR("%s: %s; transfer events received before the restart are not replayed", team_.c_str(), e.what());
      return;
    }
    const std::string error = parseTransferNotes(text, events_store_->path(), notes_);
    if (!error.empty())
    {
      ROS_ERROR("%s: %s; transfer events received before the restart are not replayed", team_.c_str(), error.c_str());
      notes_.clear();
      return;
    }
    for (const auto& n : notes_)
    {
      Arrival a;
      a.robot = n.robot;
      a.robot_type = n.robot_type;
      a.from_team = n.from_team;
      a.borrowed_as = n.borrowed_as;
      a.step = n.step;
      (n.arrived ? arrivals_ : departures_).push_back(a);
    }
    if (!notes_.empty())
      ROS_INFO("%s: restarted: %zu transfer event(s) of this run replayed from %s", team_.c_str(), notes_.size(),
               events_store_->path().c_str());
  }

  // --- clock ---
  double now() override { return steadyNow(); }
  void sleep(double seconds) override
  {
    const double until = steadyNow() + std::max(0.0, seconds);
    for (double left = until - steadyNow(); left > 0.0 && ros::ok(); left = until - steadyNow())
      client_queue_.callAvailable(ros::WallDuration(left));
  }
  bool shuttingDown() override { return stopping_ || !ros::ok(); }

  // --- inputs ---
  bool takePlan(PlanData& plan) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!new_plan_)
      return false;
    new_plan_ = false;
    plan = plan_;
    return true;
  }
  MediatorStatus mediatorStatus() override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return mediator_status_;
  }
  std::vector<MediatorStatus> takeMediatorStatuses() override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<MediatorStatus> out(mediator_history_.begin(), mediator_history_.end());
    mediator_history_.clear();
    return out;
  }
  bool operatorPaused(std::string& reason) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reason = operator_reason_;
    return operator_paused_;
  }
  std::vector<Arrival> takeArrivals() override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Arrival> out;
    out.swap(arrivals_);
    return out;
  }
  std::vector<Arrival> takeDepartures() override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Arrival> out;
    out.swap(departures_);
    return out;
  }
  bool takeObstacles(ObstacleSnapshot& obstacles) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!new_obstacles_)
      return false;
    new_obstacles_ = false;
    obstacles = obstacles_;
    return true;
  }
  bool robotPose(const std::string& robot, PoseSample& pose) override
  {
    if (poses_from_topic_)
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = poses_.find(robot);
      if (it == poses_.end())
        return false;
      pose = it->second.first;
      pose.age_s = (ros::Time::now() - it->second.second).toSec();
      return true;
    }
    try
    {
      const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(map_frame_, robot + "/base_link",
                                                                            ros::Time(0), ros::Duration(0.05));
      pose.x = tf.transform.translation.x;
      pose.y = tf.transform.translation.y;
      const auto& q = tf.transform.rotation;
      pose.yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
      pose.age_s = (ros::Time::now() - tf.header.stamp).toSec();
      return true;
    }
    catch (const tf2::TransformException& e)
    {
      ROS_DEBUG_THROTTLE(5.0, "%s: no tf %s -> %s/base_link: %s", team_.c_str(), map_frame_.c_str(), robot.c_str(),
                         e.what());
      return false;
    }
  }

  // --- action servers ---
  ServerLink server(const std::string& robot) override
  {
    ServerLink l;
    Client* c = client(robot);
    client_queue_.callAvailable();
    l.connected = c->isServerConnected();
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = status_seen_.find(robot);
    l.status_age_s = it == status_seen_.end() ? 1e9 : steadyNow() - it->second;
    return l;
  }
  void sendTask(const std::string& robot, const RobotTask& task) override
  {
    factory_msgs::RobotTaskGoal g;
    g.action = task.action;
    g.to = toMsg(task.to);
    g.team = task.team;
    g.tool = task.tool;
    g.toy = task.toy;
    g.stage = task.stage;
    g.target = task.target;
    g.step = task.step;
    g.timeout = task.timeout_s;
    client(robot)->sendGoal(g);
    sent_.insert(robot);
  }
  TaskPoll pollTask(const std::string& robot) override
  {
    TaskPoll p;
    if (!sent_.count(robot))
      return p;
    Client* c = client(robot);
    client_queue_.callAvailable();
    const actionlib::SimpleClientGoalState st = c->getState();
    using S = actionlib::SimpleClientGoalState;
    if (st == S::PENDING)
      p.state = TaskState::PENDING;
    else if (st == S::ACTIVE)
      p.state = TaskState::ACTIVE;
    else if (st == S::LOST)
      p.state = TaskState::LOST;
    else
    {
      const auto result = c->getResult();
      const bool ok = st == S::SUCCEEDED && result && result->success;
      p.state = ok ? TaskState::SUCCEEDED : TaskState::FAILED;
      p.reason = result && !result->reason.empty() ? result->reason : st.getText();
      if (p.reason.empty())
        p.reason = st.toString();
      p.failure = result ? failureOf(result->code) : TaskFailure::OTHER;
      if (st == S::PREEMPTED || st == S::RECALLED)
        p.failure = TaskFailure::PREEMPTED;
    }
    return p;
  }
  void cancelTask(const std::string& robot) override
  {
    if (!sent_.count(robot))
      return;
    Client* c = client(robot);
    if (!c->getState().isDone())
      c->cancelGoal();
  }
  std::string serverName(const std::string& robot) override { return "/" + robot + "/execute"; }

  // --- outputs ---
  void publishStatus(const StatusReport& s) override
  {
    factory_msgs::ExecutionStatus m;
    m.header.stamp = ros::Time::now();
    m.team = team_;
    m.state = s.state;
    m.step = s.step;
    m.makespan = s.makespan;
    m.busy_robots = s.busy;
    m.cause = s.cause.kind;
    m.robots = s.cause.robots;
    m.detail = s.detail;
    status_pub_.publish(m);
    if (s.step != last_step_)
    {
      std_msgs::Int32 step;
      step.data = s.step;
      step_pub_.publish(step);
      last_step_ = s.step;
    }
  }
  void publishTransferOut(const std::string& robot, const std::string& to_team, int step) override
  {
    factory_msgs::TransferEvent e;
    e.header.stamp = ros::Time::now();
    e.event = factory_msgs::TransferEvent::TRANSFER_OUT;
    e.robot = robot;
    e.from_team = team_;
    e.to_team = to_team;  // empty in a team's own plan: the mediator fills it in
    e.step = step;
    transfer_pub_.publish(e);
  }
  ReplanReply replan(const ReplanRequest& request, double wait_s, double timeout_s) override
  {
    ReplanReply reply;
    ros::ServiceClient probe = nh_.serviceClient<factory_msgs::Replan>("replan");
    if (!probe.waitForExistence(ros::Duration(wait_s)))
    {
      reply.error = "no replan: service " + probe.getService() + " not available (waited " +
                    std::to_string(static_cast<int>(wait_s)) + " s, ~replan_wait)";
      return reply;
    }
    factory_msgs::Replan srv;
    srv.request.from_step = request.from_step;
    for (const auto& r : request.robots)
    {
      factory_msgs::RobotState m;
      m.robot = r.robot;
      m.cell = toMsg(r.cell);
      m.tool = r.tool;
      m.battery = r.battery;
      srv.request.robots.push_back(m);
    }
    srv.request.done = request.done;
    for (const auto& c : request.extra_obstacles)
      srv.request.extra_obstacles.push_back(toMsg(c));
    // ros::ServiceClient::call has no timeout: call in a thread, wait bounded, abandon a late answer.
    const std::string service = probe.getService();
    auto result = std::make_shared<std::promise<std::pair<bool, factory_msgs::Replan>>>();
    std::future<std::pair<bool, factory_msgs::Replan>> answer = result->get_future();
    ros::NodeHandle nh = nh_;
    std::thread([nh, srv, result]() mutable {
      ros::ServiceClient client = nh.serviceClient<factory_msgs::Replan>("replan");
      const bool called = client.call(srv);
      result->set_value({ called, srv });
    }).detach();
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
    while (answer.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready)
    {
      if (shuttingDown())
      {
        reply.error = "shutting down";
        return reply;
      }
      if (SteadyClock::now() > deadline)
      {
        reply.error = "no answer from " + service + " within " + std::to_string(static_cast<int>(timeout_s)) +
                      " s (~replan_timeout)";
        return reply;
      }
    }
    const auto got = answer.get();
    if (!got.first)
    {
      reply.error = "the call to " + service + " failed";
      return reply;
    }
    if (!got.second.response.ok)
    {
      reply.error = got.second.response.error.empty() ? "the planner found no plan" : got.second.response.error;
      reply.planner_answered = true;
      return reply;
    }
    std::string warning;
    reply.plan = toPlanData(got.second.response.plan, warning);
    if (!warning.empty())
      ROS_WARN("%s: %s", team_.c_str(), warning.c_str());
    reply.ok = true;
    return reply;
  }
  ReportReply reportBroken(const BrokenReport& report, double wait_s) override
  {
    ReportReply reply;
    // report_broken: the mediator's /mediator/report_broken (remapped in team.launch); it answers
    // at once and re-coordinates in the background
    ros::ServiceClient client = nh_.serviceClient<factory_msgs::ReportBroken>("report_broken");
    if (!client.waitForExistence(ros::Duration(std::max(wait_s, 0.1))))
    {
      reply.error = "service " + client.getService() + " not available (waited " +
                    std::to_string(static_cast<int>(wait_s)) + " s, ~replan_wait)";
      return reply;
    }
    factory_msgs::ReportBroken srv;
    srv.request.team = team_;
    srv.request.step = report.step;
    for (const auto& c : report.commitments)
    {
      factory_msgs::Commitment m;
      m.kind = c.kind;
      m.robot_type = c.robot_type;
      m.count = c.count;
      m.step = c.step;
      srv.request.commitments.push_back(m);
    }
    srv.request.reason = report.reason.substr(0, 500);
    if (!client.call(srv))
    {
      reply.error = "the call to " + client.getService() + " failed";
      return reply;
    }
    reply.accepted = srv.response.accepted;
    reply.error = srv.response.error;
    reply.queued = srv.response.queued;
    return reply;
  }
  void log(LogLevel level, const std::string& text) override
  {
    switch (level)
    {
      case LogLevel::DEBUG: ROS_DEBUG("%s", text.c_str()); break;
      case LogLevel::INFO: ROS_INFO("%s", text.c_str()); break;
      case LogLevel::WARN: ROS_WARN("%s", text.c_str()); break;
      case LogLevel::ERROR: ROS_ERROR("%s", text.c_str()); break;
    }
  }

  // --- run store ---
  bool loadProgress(std::string& text, std::string& error) override
  {
    if (!store_)
      return false;
    try
    {
      return store_->load(text);
    }
    catch (const factory_geometry::RunStoreError& e)
    {
      error = e.what();
      return false;
    }
  }
  std::string progressLocation() override { return store_ ? store_->path() : std::string("(none)"); }
  bool saveProgress(const std::string& text, std::string& error) override
  {
    if (!store_)
      return true;  // no store (warned at the start)
    try
    {
      store_->save(text);
      return true;
    }
    catch (const factory_geometry::RunStoreError& e)
    {
      error = e.what();
      return false;
    }
  }

private:
  Client* client(const std::string& robot)
  {
    std::lock_guard<std::mutex> lock(clients_mutex_);
    auto it = clients_.find(robot);
    if (it != clients_.end())
      return it->second.get();
    clients_[robot].reset(new Client(client_nh_, "/" + robot + "/execute", false));
    // Our own view of the server's status stream: a silent server (hung driver) is a lost one.
    const boost::function<void(const actionlib_msgs::GoalStatusArray::ConstPtr&)> seen =
        [this, robot](const actionlib_msgs::GoalStatusArray::ConstPtr&) {
          std::lock_guard<std::mutex> lock(mutex_);
          status_seen_[robot] = steadyNow();
        };
    status_subs_.push_back(nh_.subscribe<actionlib_msgs::GoalStatusArray>("/" + robot + "/execute/status", 1, seen));
    return clients_[robot].get();
  }

  void onPlan(const factory_msgs::Plan::ConstPtr& msg)
  {
    std::string warning;
    PlanData p = toPlanData(*msg, warning);
    if (!warning.empty())
      ROS_WARN("%s: %s", team_.c_str(), warning.c_str());
    std::lock_guard<std::mutex> lock(mutex_);
    plan_ = p;
    new_plan_ = true;
  }
  void onMediator(const factory_msgs::CoordinationStatus::ConstPtr& msg)
  {
    MediatorStatus m;
    m.state = msg->state;
    m.from_step = msg->from_step;
    m.teams = msg->teams;
    m.assigned = msg->assigned;
    m.makespan = msg->makespan;
    m.assignment_ns = static_cast<long long>(msg->assignment.toNSec());
    m.stamp_ns = static_cast<long long>(msg->header.stamp.toNSec());
    m.detail = msg->detail;
    std::lock_guard<std::mutex> lock(mutex_);
    mediator_status_ = m;
    mediator_history_.push_back(m);
    if (mediator_history_.size() > 50)  // nobody holding: only the newest can matter
      mediator_history_.pop_front();
  }
  void onOperator(const factory_msgs::OperatorState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    operator_paused_ = msg->state == factory_msgs::OperatorState::PAUSED;
    operator_reason_ = msg->reason;
  }
  void onTransfer(const factory_msgs::TransferEvent::ConstPtr& msg)
  {
    using E = factory_msgs::TransferEvent;
    const bool arrived = msg->event == E::ROBOT_ARRIVED;
    // transfer_out addressed to this team: the mediator's relay of a lender's release
    if ((!arrived && msg->event != E::TRANSFER_OUT) || msg->to_team != team_)
      return;
    Arrival a;
    a.robot = msg->robot;
    a.robot_type = msg->robot_type;
    a.from_team = msg->from_team;
    a.borrowed_as = msg->borrowed_as;
    a.step = msg->step;
    std::lock_guard<std::mutex> lock(mutex_);
    (arrived ? arrivals_ : departures_).push_back(a);
    if (!events_store_)
      return;
    TransferNote n;
    n.arrived = arrived;
    n.robot = a.robot;
    n.robot_type = a.robot_type;
    n.from_team = a.from_team;
    n.borrowed_as = a.borrowed_as;
    n.step = a.step;
    notes_.push_back(n);
    try
    {
      events_store_->save(formatTransferNotes(notes_));
    }
    catch (const factory_geometry::RunStoreError& e)
    {
      ROS_WARN_THROTTLE(60.0, "%s: %s (a restart would not replay this event)", team_.c_str(), e.what());
    }
  }
  void onObstacles(const factory_msgs::ObstacleGrid::ConstPtr& msg)
  {
    if (!msg->team.empty() && msg->team != team_)
    {
      ROS_WARN_THROTTLE(10.0, "%s: obstacles: a grid of team '%s' on this team's topic is ignored", team_.c_str(),
                        msg->team.c_str());
      return;
    }
    ObstacleSnapshot g;
    for (const auto& c : msg->static_cells)
      g.static_cells.insert(toCell(c));
    for (const auto& c : msg->perceived_cells)
      g.perceived_cells.insert(toCell(c));
    std::lock_guard<std::mutex> lock(mutex_);
    obstacles_ = g;
    new_obstacles_ = true;
  }
  void onPoses(const factory_msgs::RobotPoseArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& p : msg->poses)
    {
      const std::string& frame = p.header.frame_id.empty() ? msg->header.frame_id : p.header.frame_id;
      if (!frame.empty() && frame != map_frame_)
      {
        ROS_WARN_THROTTLE(10.0, "%s: robot_poses: %s's pose is in frame '%s', not '%s'; ignored", team_.c_str(),
                          p.robot.c_str(), frame.c_str(), map_frame_.c_str());
        continue;
      }
      if (!std::isfinite(p.pose.position.x) || !std::isfinite(p.pose.position.y))
      {
        ROS_WARN_THROTTLE(10.0, "%s: robot_poses: %s's pose is not finite; ignored", team_.c_str(), p.robot.c_str());
        continue;
      }
      PoseSample s;
      s.x = p.pose.position.x;
      s.y = p.pose.position.y;
      const auto& q = p.pose.orientation;
      s.yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
      const ros::Time stamp = p.header.stamp.isZero() ? msg->header.stamp : p.header.stamp;
      poses_[p.robot] = { s, stamp };
    }
  }

  ros::NodeHandle nh_;
  ros::CallbackQueue client_queue_;  // the action clients' callbacks, called by the executor's thread
  ros::NodeHandle client_nh_;
  std::string team_, map_frame_;
  bool poses_from_topic_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher status_pub_, transfer_pub_, step_pub_;
  int last_step_ = -1;
  ros::Subscriber plan_sub_, transfer_sub_, mediator_sub_, operator_sub_, obstacles_sub_, poses_sub_;
  std::vector<ros::Subscriber> status_subs_;
  std::mutex mutex_;  // everything the callbacks write
  PlanData plan_;
  bool new_plan_ = false;
  MediatorStatus mediator_status_;
  std::deque<MediatorStatus> mediator_history_;  // every status since the last take, oldest first
  bool operator_paused_ = false;                 // /factory/operator (latched) says PAUSED
  std::string operator_reason_;
  std::vector<Arrival> arrivals_, departures_;
  ObstacleSnapshot obstacles_;
  bool new_obstacles_ = false;
  std::map<std::string, std::pair<PoseSample, ros::Time>> poses_;
  std::map<std::string, double> status_seen_;
  std::mutex clients_mutex_;
  std::map<std::string, std::unique_ptr<Client>> clients_;
  std::set<std::string> sent_;                         // robots that were sent a goal (the executor's thread only)
  std::unique_ptr<factory_geometry::RunStore> store_;  // the executor's thread only
  std::unique_ptr<factory_geometry::RunStore> events_store_;  // under mutex_
  std::vector<TransferNote> notes_;                           // under mutex_
  std::atomic<bool> stopping_{ false };
};

// Params -> settings; one error line if they are bad (nothing is advertised then).
class ParamReader
{
public:
  explicit ParamReader(ros::NodeHandle& pnh) : pnh_(pnh) {}

  double seconds(const std::string& name, double def)
  {
    double v;
    if (pnh_.getParam(name, v))
      return v;
    int i;
    if (pnh_.getParam(name, i))
      return i;
    defaults_.push_back(name + "=" + trimmed(def));
    return def;
  }
  std::string defaults() const
  {
    std::string s;
    for (const auto& d : defaults_)
      s += (s.empty() ? "" : ", ") + d;
    return s;
  }

private:
  static std::string trimmed(double v)
  {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
  }
  ros::NodeHandle& pnh_;
  std::vector<std::string> defaults_;
};

// What the team's floor file (generate_launch's workspace_<team>.yaml) adds: battery capacities
// of its robots and of the types it may borrow, and its pit stop.
struct TeamFloor
{
  std::map<std::string, int> capacities;           // ~batteries/<robot>
  std::map<std::string, int> borrowed_capacities;  // ~borrowed_batteries/<type>
  bool have_pit_stop = false;                      // ~pit_stop [x, y]
  Cell pit_stop;
  std::vector<Cell> line_cells;  // ~line_cells [[x, y], ...]
};

std::string readSettings(ros::NodeHandle& pnh, ExecutorSettings& s, WorkspaceGeometry& geometry, bool& have_geometry,
                         TeamFloor& floor, std::string& pose_source, std::string& map_frame, std::string& defaults)
{
  ParamReader p(pnh);
  std::string ns = ros::this_node::getNamespace();
  while (!ns.empty() && ns.front() == '/')
    ns.erase(0, 1);
  pnh.param<std::string>("team", s.team, ns);
  if (s.team.empty())
    return "~team is empty and the node runs in the root namespace; launch it in <group ns=\"TEAM\">";
  pnh.param<std::string>("start", s.start_mode, s.start_mode);
  if (s.start_mode != "mediator" && s.start_mode != "plan")
    return "~start: '" + s.start_mode + "' is not one of mediator, plan";
  s.settle_s = p.seconds("settle", s.settle_s);
  s.start_timeout_s = p.seconds("start_timeout", s.start_timeout_s);
  s.step_duration_s = p.seconds("step_duration", s.step_duration_s);
  s.step_timeout_s = p.seconds("step_timeout", s.step_timeout_s);
  s.arrival_timeout_s = p.seconds("arrival_timeout", s.arrival_timeout_s);
  s.server_timeout_s = p.seconds("server_timeout", s.server_timeout_s);
  s.server_lost_s = p.seconds("server_lost_timeout", s.server_lost_s);
  s.reconnect_timeout_s = p.seconds("reconnect_timeout", s.reconnect_timeout_s);
  s.cancel_timeout_s = p.seconds("cancel_timeout", s.cancel_timeout_s);
  s.retry_period_s = p.seconds("retry_period", s.retry_period_s);
  s.goal_timeout_s = p.seconds("goal_timeout", s.goal_timeout_s);
  s.pose_timeout_s = p.seconds("pose_timeout", s.pose_timeout_s);
  s.replan_wait_s = p.seconds("replan_wait", s.replan_wait_s);
  s.replan_timeout_s = p.seconds("replan_timeout", s.replan_timeout_s);
  s.recoord_timeout_s = p.seconds("recoordination_timeout", s.recoord_timeout_s);
  s.deviation_tolerance_cells = p.seconds("deviation_tolerance_cells", s.deviation_tolerance_cells);
  pnh.param("check_deviation", s.check_deviation, s.check_deviation);
  pnh.param("max_replans", s.max_replans, s.max_replans);
  if (pnh.hasParam("deviation_tolerance"))
    return "~deviation_tolerance [m] was replaced by ~deviation_tolerance_cells [cells], e.g. 0.5 (half a cell)";
  struct Positive
  {
    const char* name;
    double value;
  };
  for (const Positive& v :
       { Positive{ "start_timeout", s.start_timeout_s }, Positive{ "step_timeout", s.step_timeout_s },
         Positive{ "arrival_timeout", s.arrival_timeout_s }, Positive{ "server_timeout", s.server_timeout_s },
         Positive{ "server_lost_timeout", s.server_lost_s }, Positive{ "reconnect_timeout", s.reconnect_timeout_s },
         Positive{ "cancel_timeout", s.cancel_timeout_s }, Positive{ "retry_period", s.retry_period_s },
         Positive{ "pose_timeout", s.pose_timeout_s }, Positive{ "replan_timeout", s.replan_timeout_s },
         Positive{ "deviation_tolerance_cells", s.deviation_tolerance_cells } })
    if (!(v.value > 0) || !std::isfinite(v.value))
      return std::string("~") + v.name + " must be > 0 (found " + std::to_string(v.value) + ")";
  for (const Positive& v : { Positive{ "settle", s.settle_s }, Positive{ "step_duration", s.step_duration_s },
                             Positive{ "goal_timeout", s.goal_timeout_s }, Positive{ "replan_wait", s.replan_wait_s },
                             Positive{ "recoordination_timeout", s.recoord_timeout_s } })
    if (!(v.value >= 0) || !std::isfinite(v.value))
      return std::string("~") + v.name + " must be >= 0 (found " + std::to_string(v.value) + ")";
  if (s.max_replans < 0)
    return "~max_replans must be >= 0 (found " + std::to_string(s.max_replans) + ")";
  pnh.param<std::string>("pose_source", pose_source, "tf");
  if (pose_source != "tf" && pose_source != "robot_poses")
    return "~pose_source: '" + pose_source + "' is not one of tf, robot_poses";
  map_frame = pnh.param<std::string>("map_frame", "map");
  for (const auto& batteries : { std::make_pair("batteries", &floor.capacities),
                                 std::make_pair("borrowed_batteries", &floor.borrowed_capacities) })
    if (pnh.getParam(batteries.first, *batteries.second))
      for (const auto& kv : *batteries.second)
        if (kv.second <= 0)
          return std::string("~") + batteries.first + "/" + kv.first + " must be a capacity > 0 (found " +
                 std::to_string(kv.second) + ")";
  std::vector<int> pit_stop;
  if (pnh.getParam("pit_stop", pit_stop))
  {
    if (pit_stop.size() != 2 || pit_stop[0] < 1 || pit_stop[1] < 1)
      return "~pit_stop must be the pit stop's cell [x, y] (1-based)";
    floor.have_pit_stop = true;
    floor.pit_stop = Cell{ pit_stop[0], pit_stop[1] };
  }
  XmlRpc::XmlRpcValue lines;
  if (pnh.getParam("line_cells", lines))
  {
    const std::string form = "~line_cells must be a list of cells [[x, y], ...] (1-based)";
    if (lines.getType() != XmlRpc::XmlRpcValue::TypeArray)
      return form;
    for (int i = 0; i < lines.size(); ++i)
    {
      XmlRpc::XmlRpcValue& c = lines[i];
      if (c.getType() != XmlRpc::XmlRpcValue::TypeArray || c.size() != 2 ||
          c[0].getType() != XmlRpc::XmlRpcValue::TypeInt || c[1].getType() != XmlRpc::XmlRpcValue::TypeInt ||
          static_cast<int>(c[0]) < 1 || static_cast<int>(c[1]) < 1)
        return form;
      floor.line_cells.push_back(Cell{ static_cast<int>(c[0]), static_cast<int>(c[1]) });
    }
  }

  // The workspace: deviation checks, and cells of robots that have not moved (replans).
  XmlRpc::XmlRpcValue v;
  have_geometry = false;
  if (pnh.getParam("workspaces/" + s.team, v))
  {
    const std::string where = "~workspaces/" + s.team;
    try
    {
      geometry.cell_size = number(v["cell_size"]);
      XmlRpc::XmlRpcValue& o = v["origin"];
      if (o.getType() != XmlRpc::XmlRpcValue::TypeArray || o.size() != 3)
        return where + "/origin must be [x, y, yaw] (m, m, rad)";
      geometry.origin_x = number(o[0]);
      geometry.origin_y = number(o[1]);
      geometry.origin_yaw = number(o[2]);
      if (v.hasMember("size"))
      {
        XmlRpc::XmlRpcValue& z = v["size"];
        if (z.getType() != XmlRpc::XmlRpcValue::TypeArray || z.size() != 2)
          return where + "/size must be [W, H] (cells)";
        geometry.width = static_cast<int>(z[0]);
        geometry.height = static_cast<int>(z[1]);
      }
    }
    catch (const XmlRpc::XmlRpcException& e)
    {
      return where + " must be {cell_size: m, origin: [x, y, yaw], size: [W, H]}: " + e.getMessage();
    }
    if (!(geometry.cell_size > 0))
      return where + "/cell_size must be > 0 m";
    have_geometry = true;
  }
  defaults = p.defaults();
  return "";
}

}  // namespace factory_execution

int main(int argc, char** argv)
{
  using namespace factory_execution;
  ros::init(argc, argv, "executor");
  ros::NodeHandle nh, pnh("~");
  ExecutorSettings settings;
  WorkspaceGeometry geometry;
  bool have_geometry = false;
  TeamFloor floor;
  std::string pose_source, map_frame, defaults;
  const std::string error = readSettings(pnh, settings, geometry, have_geometry, floor, pose_source, map_frame,
                                         defaults);
  if (!error.empty())
  {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), error.c_str());
    return 2;
  }
  if (!defaults.empty())
    ROS_INFO("%s: executor defaults used: %s", settings.team.c_str(), defaults.c_str());
  if (!have_geometry)
    ROS_WARN("%s: no ~workspaces/%s (cell_size, origin): deviation and lost-robot checks are off, and replans need "
             "every robot to have moved",
             settings.team.c_str(), settings.team.c_str());
  ROS_INFO("%s: robot poses from %s", settings.team.c_str(),
           pose_source == "tf" ? ("tf " + map_frame + " -> <robot>/base_link").c_str() : "robot_poses");

  settings.run_id = nh.param<std::string>("/run_id", "");
  RosExecutorIo io(nh, settings.team, map_frame, pose_source == "robot_poses");
  try
  {
    const std::string root = factory_geometry::defaultRunStoreRoot();
    io.setStore(std::unique_ptr<factory_geometry::RunStore>(
        new factory_geometry::RunStore(root, settings.run_id, ros::this_node::getName())));
    io.setEventStore(std::unique_ptr<factory_geometry::RunStore>(
        new factory_geometry::RunStore(root, settings.run_id, ros::this_node::getName() + "_transfer_events")));
  }
  catch (const factory_geometry::RunStoreError& e)
  {
    ROS_WARN("%s: no progress kept for a restart (a restarted executor would start at step 0): %s",
             settings.team.c_str(), e.what());
  }
  Executor executor(settings, io);
  if (have_geometry)
    executor.setGeometry(geometry);
  for (const auto& kv : floor.capacities)
    executor.setBatteryCapacity(kv.first, kv.second);
  for (const auto& kv : floor.borrowed_capacities)
    executor.setBorrowedCapacity(kv.first, kv.second);
  if (floor.have_pit_stop)
    executor.setPitStop(floor.pit_stop);
  executor.setLineCells(floor.line_cells);
  io.advertise();

  ros::AsyncSpinner spinner(2);
  spinner.start();
  // The run ends by itself (done or failed); the node stays up so its latched status can be read.
  std::thread worker([&executor] { executor.run(); });
  ros::waitForShutdown();
  io.stop();
  worker.join();
  return 0;
}
