// executor: thin ROS adapter around the execution core, one per team
// (<team>/executor). Takes the team's latched `plan`, waits for the start
// signal, sends every step's actions to /<robot>/execute (RobotTask), waits
// for all of them (step barrier), publishes lend actions as transfer_out and
// binds borrowed robots on robot_arrived, and reports on latched
// `execution/status`. When a task fails or a robot deviates it asks the team
// planner's `replan` with the tracked state and goes on with the new plan
// (at most ~max_replans times). See docs/execution.md.
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <factory_msgs/ExecutionStatus.h>
#include <factory_msgs/Plan.h>
#include <factory_msgs/Replan.h>
#include <factory_msgs/RobotTaskAction.h>
#include <factory_msgs/TransferEvent.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_listener.h>
#include <xmlrpcpp/XmlRpcException.h>

#include "factory_execution/execution_core.h"

namespace factory_execution
{
using Client = actionlib::SimpleActionClient<factory_msgs::RobotTaskAction>;

class ExecutorNode
{
public:
  ExecutorNode() : nh_(), pnh_("~"), tf_listener_(tf_buffer_) {}

  // Returns an error line; nothing is advertised before the params are good.
  std::string setUp()
  {
    std::vector<std::string> defaults;
    auto getD = [&](const std::string& name, double def) {
      double v;
      if (pnh_.getParam(name, v))
        return v;
      defaults.push_back(name + "=" + std::to_string(def));
      return def;
    };
    std::string ns = ros::this_node::getNamespace();
    while (!ns.empty() && ns.front() == '/')
      ns.erase(0, 1);
    pnh_.param<std::string>("team", settings_.team, ns);
    if (settings_.team.empty())
      return "~team is empty and the node runs in the root namespace; launch it in <group ns=\"TEAM\">";
    prefix_ = settings_.team;
    settings_.step_duration_s = getD("step_duration", settings_.step_duration_s);
    settings_.step_timeout_s = getD("step_timeout", settings_.step_timeout_s);
    settings_.arrival_timeout_s = getD("arrival_timeout", settings_.arrival_timeout_s);
    settings_.server_timeout_s = getD("server_timeout", settings_.server_timeout_s);
    settings_.goal_timeout_s = getD("goal_timeout", settings_.goal_timeout_s);
    settings_.deviation_tolerance_m = getD("deviation_tolerance", settings_.deviation_tolerance_m);
    pnh_.param("check_deviation", settings_.check_deviation, settings_.check_deviation);
    pnh_.param("max_replans", settings_.max_replans, settings_.max_replans);
    replan_wait_s_ = getD("replan_wait", replan_wait_s_);
    std::map<std::string, int> capacities;
    if (pnh_.getParam("batteries", capacities))
      for (const auto& kv : capacities)
        tracker_.setCapacity(kv.first, kv.second);
    pnh_.param<std::string>("start", start_mode_, "mediator");
    settle_s_ = getD("settle", 1.0);
    map_frame_ = pnh_.param<std::string>("map_frame", "map");
    if (start_mode_ != "mediator" && start_mode_ != "plan")
      return "~start: '" + start_mode_ + "' is not one of mediator, plan";
    if (!(settings_.step_duration_s >= 0) || !(settings_.step_timeout_s > 0))
      return "~step_duration must be >= 0 s and ~step_timeout > 0 s";
    if (settings_.max_replans < 0)
      return "~max_replans must be >= 0";
    {
      // The workspace also gives the cells of robots that have not moved yet (replans).
      const bool check = settings_.check_deviation;
      settings_.check_deviation = true;  // readWorkspace turns it off without a workspace
      const std::string err = readWorkspace();
      if (!err.empty())
        return err;
      have_frame_ = settings_.check_deviation;
      settings_.check_deviation = check && have_frame_;
    }
    if (!defaults.empty())
    {
      std::string s;
      for (const auto& d : defaults)
        s += (s.empty() ? "" : ", ") + d;
      ROS_INFO("%s: executor defaults used: %s", prefix_.c_str(), s.c_str());
    }
    status_pub_ = nh_.advertise<factory_msgs::ExecutionStatus>("execution/status", 1, true);
    transfer_pub_ = nh_.advertise<factory_msgs::TransferEvent>("transfer_events", 10);
    plan_sub_ = nh_.subscribe("plan", 1, &ExecutorNode::onPlan, this);
    transfer_sub_ = nh_.subscribe("transfer_events", 20, &ExecutorNode::onTransfer, this);
    replan_client_ = nh_.serviceClient<factory_msgs::Replan>("replan");
    if (start_mode_ == "mediator")
      mediator_sub_ = nh_.subscribe("mediator_status", 1, &ExecutorNode::onMediator, this);
    publish(factory_msgs::ExecutionStatus::IDLE, 0, {},
            start_mode_ == "mediator" ? "waiting for the plan and the mediator" : "waiting for the plan");
    return "";
  }

  void start()
  {
    worker_ = std::thread([this] { run(); });
  }

  void stop()
  {
    stopping_ = true;
    if (worker_.joinable())
      worker_.join();
  }

private:
  std::string readWorkspace()
  {
    XmlRpc::XmlRpcValue v;
    if (!pnh_.getParam("workspaces/" + settings_.team, v))
    {
      ROS_WARN("%s: no ~workspaces/%s (cell_size, origin): deviation checks are off, and replans need "
               "every robot to have moved",
               prefix_.c_str(), settings_.team.c_str());
      settings_.check_deviation = false;
      return "";
    }
    try
    {
      frame_.cell_size = number(v["cell_size"]);
      XmlRpc::XmlRpcValue& o = v["origin"];
      if (o.getType() != XmlRpc::XmlRpcValue::TypeArray || o.size() != 3)
        return "~workspaces/" + settings_.team + "/origin must be [x, y, yaw] (m, m, rad)";
      frame_.origin_x = number(o[0]);
      frame_.origin_y = number(o[1]);
      frame_.origin_yaw = number(o[2]);
    }
    catch (const XmlRpc::XmlRpcException& e)
    {
      return "~workspaces/" + settings_.team + " must be {cell_size: m, origin: [x, y, yaw]}: " + e.getMessage();
    }
    if (!(frame_.cell_size > 0))
      return "~workspaces/" + settings_.team + "/cell_size must be > 0 m";
    return "";
  }

  static double number(XmlRpc::XmlRpcValue& v)
  {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      return static_cast<int>(v);
    return static_cast<double>(v);
  }

  void onPlan(const factory_msgs::Plan::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ && replanning_)
      return;  // the planner also latches the plan it answers a replan with
    if (running_)
    {
      ROS_WARN("%s: a new plan (makespan %d) arrived while executing; it is ignored", prefix_.c_str(), msg->makespan);
      return;
    }
    plan_ = msg;
  }

  void onMediator(const std_msgs::String::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    mediator_status_ = msg->data;
  }

  void onTransfer(const factory_msgs::TransferEvent::ConstPtr& msg)
  {
    if (msg->event != factory_msgs::TransferEvent::ROBOT_ARRIVED || msg->to_team != settings_.team)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    arrivals_.push_back(*msg);
  }

  void publish(const std::string& state, int step, const std::vector<std::string>& busy, const std::string& detail)
  {
    factory_msgs::ExecutionStatus s;
    s.header.stamp = ros::Time::now();
    s.team = settings_.team;
    s.state = state;
    s.step = step;
    s.makespan = schedule_.makespan();
    s.busy_robots = busy;
    s.detail = detail;
    status_pub_.publish(s);
    if (state != last_state_ || detail != last_detail_)
    {
      if (state == factory_msgs::ExecutionStatus::FAILED)
        ROS_ERROR("%s: execution failed: %s", prefix_.c_str(), detail.c_str());
      else if (state != factory_msgs::ExecutionStatus::RUNNING || step == 0)
        ROS_INFO("%s: %s: %s", prefix_.c_str(), state.c_str(), detail.c_str());
      else
        ROS_DEBUG("%s: %s: %s", prefix_.c_str(), state.c_str(), detail.c_str());
    }
    last_state_ = state;
    last_detail_ = detail;
  }

  bool alive() const { return ros::ok() && !stopping_; }

  // Sleeps in small slices; false if the node is shutting down.
  bool pause(double s)
  {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(std::max(0.0, s));
    while (alive() && ros::WallTime::now() < until)
      ros::WallDuration(std::min(0.05, std::max(0.0, (until - ros::WallTime::now()).toSec()))).sleep();
    return alive();
  }

  Client* client(const std::string& robot)
  {
    auto it = clients_.find(robot);
    if (it != clients_.end())
      return it->second.get();
    clients_[robot].reset(new Client(nh_, "/" + robot + "/execute", false));
    return clients_[robot].get();
  }

  bool waitForServer(const std::string& robot, int step)
  {
    Client* c = client(robot);
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(settings_.server_timeout_s);
    while (alive() && !c->isServerConnected())
    {
      if (ros::WallTime::now() > until)
      {
        fail(step, robot + ": action server /" + robot + "/execute not available after " +
                       std::to_string(static_cast<int>(settings_.server_timeout_s)) + " s; is its driver running?");
        return false;
      }
      ros::WallDuration(0.1).sleep();
    }
    return alive();
  }

  void cancelAll()
  {
    for (auto& kv : clients_)
      if (kv.second->isServerConnected() && !kv.second->getState().isDone())
        kv.second->cancelGoal();
  }

  void fail(int step, const std::string& detail)
  {
    cancelAll();
    publish(factory_msgs::ExecutionStatus::FAILED, step, {}, "step " + std::to_string(step) + ": " + detail);
  }

  // Binds the arrivals received so far; false (status failed) on a bad arrival.
  bool processArrivals(int step)
  {
    std::vector<factory_msgs::TransferEvent> arrived;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      arrived.swap(arrivals_);
    }
    const std::vector<std::string> expected = schedule_.borrowedRobots();
    for (const auto& e : arrived)
    {
      std::string error;
      const std::string name = bindings_.bind(expected, e.borrowed_as, e.robot_type, e.robot, error);
      if (name.empty())
      {
        fail(step, error);
        return false;
      }
      ROS_INFO("%s: %s arrived from %s, bound as %s", prefix_.c_str(), e.robot.c_str(), e.from_team.c_str(),
               name.c_str());
    }
    return true;
  }

  bool waitForStart()
  {
    ros::WallTime ready;
    bool have = false;
    while (alive())
    {
      bool ok;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ok = plan_ && (start_mode_ == "plan" || mediator_status_.compare(0, 4, "done") == 0);
        if (mediator_status_.compare(0, 5, "error") == 0)
        {
          const std::string why = mediator_status_;
          publish(factory_msgs::ExecutionStatus::FAILED, 0, {}, "not started: mediator reports " + why);
          return false;
        }
      }
      if (ok && !have)
      {
        have = true;
        ready = ros::WallTime::now();
      }
      // The team's plan is published before the mediator's status; settle so
      // the assigned plan (not an earlier one) is the one taken.
      if (have && (ros::WallTime::now() - ready).toSec() >= settle_s_)
        break;
      ros::WallDuration(0.05).sleep();
    }
    if (!alive())
      return false;
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = true;
    schedule_ = toSchedule(*plan_);
    return true;
  }

  static StepSchedule toSchedule(const factory_msgs::Plan& plan)
  {
    std::vector<PlanAction> actions;
    for (const auto& m : plan.actions)
    {
      PlanAction a;
      a.t = m.t;
      a.robot = m.robot;
      a.action = m.action;
      a.to.x = m.to.x;
      a.to.y = m.to.y;
      a.tool = m.tool;
      a.toy = m.toy;
      a.stage = m.stage;
      a.target = m.target;
      a.team = m.team;
      actions.push_back(a);
    }
    return StepSchedule(actions, plan.makespan);
  }

  void run()
  {
    if (!waitForStart())
      return;
    const std::string invalid = schedule_.validate();
    if (!invalid.empty())
    {
      fail(0, "plan rejected: " + invalid);
      return;
    }
    ROS_INFO("%s: executing plan: makespan %d, %zu robot(s), step %.2f s, up to %d replan(s)", prefix_.c_str(),
             schedule_.makespan(), schedule_.robots().size(), settings_.step_duration_s, settings_.max_replans);
    for (const auto& r : schedule_.robots())
      if (!isBorrowedName(r))
      {
        if (!waitForServer(r, 0))
          return;
        tracker_.addRobot(r);
      }
    DeviationDetector deviations(frame_, settings_.deviation_tolerance_m);
    const ros::WallTime started = ros::WallTime::now();
    std::string history;  // "; replanned at step 1 (fw1: …)"
    for (int t = 0; t < schedule_.makespan() && alive(); ++t)
    {
      const ros::WallTime step_start = ros::WallTime::now();
      pending_.clear();
      if (!runStep(t, deviations))
      {
        if (pending_.empty() || !alive())
          return;  // not a task failure (status already failed), or shutting down
        const std::string why = pending_;
        std::string error;
        if (!replan(t, why, deviations, error))
        {
          fail(t, why + "; " + error);
          return;
        }
        history += "; replanned at step " + std::to_string(t) + " (" + why + ")";
        --t;  // the new plan's actions start at t
        continue;
      }
      if (!pause(settings_.step_duration_s - (ros::WallTime::now() - step_start).toSec()))
        return;
    }
    if (!alive())
      return;
    char detail[160];
    snprintf(detail, sizeof(detail), "all %d step(s) executed in %.1f s", schedule_.makespan(),
             (ros::WallTime::now() - started).toSec());
    publish(factory_msgs::ExecutionStatus::DONE, schedule_.makespan(), {},
            detail + (replans_ ? ", after " + std::to_string(replans_) + " replan(s)" + history : std::string()));
  }

  // A task of step t failed (`why`): asks the team planner for a plan from t with the tracked
  // state and takes it. False with `error` set if there is none (no replans left, no service,
  // the planner's reason, a bad plan).
  bool replan(int t, const std::string& why, DeviationDetector& deviations, std::string& error)
  {
    if (replans_ >= settings_.max_replans)
    {
      error = settings_.max_replans == 0
                  ? "replanning is off (~max_replans 0)"
                  : "no replan left (~max_replans " + std::to_string(settings_.max_replans) + ")";
      return false;
    }
    factory_msgs::Replan srv;
    srv.request.from_step = t;
    for (const auto& kv : bindings_.bindings())
      if (!tracker_.present(kv.first))
        tracker_.addRobot(kv.first);  // an arrived borrowed robot that has not acted yet
    for (const auto& snap : tracker_.robots())
    {
      factory_msgs::RobotState r;
      r.robot = snap.robot;
      Cell c = snap.cell;
      if (!snap.cell_known && !localisedCell(bindings_.resolve(snap.robot), c))
      {
        error = "cannot replan: the cell of " + snap.robot + " is unknown (no executed move, no localisation)";
        return false;
      }
      r.cell.x = c.x;
      r.cell.y = c.y;
      r.tool = snap.tool;
      r.battery = snap.battery;
      srv.request.robots.push_back(r);
    }
    srv.request.done = tracker_.done();
    for (const auto& c : blocked_)
    {
      factory_msgs::Cell m;
      m.x = c.x;
      m.y = c.y;
      srv.request.extra_obstacles.push_back(m);
    }
    publish(factory_msgs::ExecutionStatus::REPLANNING, t, {},
            "step " + std::to_string(t) + ": replanning (" + std::to_string(replans_ + 1) + "/" +
                std::to_string(settings_.max_replans) + ") after " + why);
    ROS_WARN("%s: step %d: asking %s for a new plan (%zu robot(s), %zu stage(s) done, %zu blocked cell(s))",
             prefix_.c_str(), t, replan_client_.getService().c_str(), srv.request.robots.size(),
             srv.request.done.size(), blocked_.size());
    if (!replan_client_.waitForExistence(ros::Duration(replan_wait_s_)))
    {
      error = "no replan: service " + replan_client_.getService() + " not available";
      return false;
    }
    replanning_ = true;
    const bool called = replan_client_.call(srv);
    if (!called || !srv.response.ok)
    {
      replanning_ = false;
      error = "replan failed: " +
              (called ? srv.response.error : "the call to " + replan_client_.getService() + " failed");
      return false;
    }
    StepSchedule next = toSchedule(srv.response.plan);
    const std::string invalid = validateReplan(next, t);
    if (!invalid.empty())
    {
      replanning_ = false;
      error = "replanned plan rejected: " + invalid;
      return false;
    }
    ++replans_;
    schedule_ = next;
    for (const auto& r : schedule_.robots())
      if (!isBorrowedName(r) && !waitForServer(r, t))
      {
        error = "new plan: no action server /" + r + "/execute";
        return false;
      }
    for (const auto& snap : srv.request.robots)
    {
      Cell c;
      c.x = snap.cell.x;
      c.y = snap.cell.y;
      tracker_.setCell(snap.robot, c);
      deviations.setExpected(bindings_.resolve(snap.robot), c);
    }
    ROS_WARN("%s: step %d: replanned (%d/%d): new makespan %d", prefix_.c_str(), t, replans_, settings_.max_replans,
             schedule_.makespan());
    return true;
  }

  // The workspace cell a robot's localisation puts it in.
  bool localisedCell(const std::string& robot, Cell& c)
  {
    if (!have_frame_)
      return false;
    try
    {
      const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(map_frame_, robot + "/base_link",
                                                                            ros::Time(0), ros::Duration(0.5));
      c = frame_.cellAt(tf.transform.translation.x, tf.transform.translation.y);
      return true;
    }
    catch (const tf2::TransformException&)
    {
      return false;
    }
  }

  // A task failure: the state keeps what succeeded, failed moves' targets count as blocked.
  void taskFailed(int t, const std::vector<PlanAction>& planned, const std::set<std::string>& ok,
                  const std::string& why)
  {
    cancelAll();
    std::set<std::string> ok_plan;  // plan names
    for (const auto& a : planned)
      if (ok.count(bindings_.resolve(a.robot)))
        ok_plan.insert(a.robot);
    const StepFailure f = classifyFailedStep(t, planned, ok_plan);
    tracker_.apply(f.succeeded);
    for (const auto& c : f.blocked)
    {
      bool known = false;
      for (const auto& b : blocked_)
        known = known || (b.x == c.x && b.y == c.y);
      if (!known)
        blocked_.push_back(c);
    }
    pending_ = why;
  }

  bool runStep(int t, DeviationDetector& deviations)
  {
    const std::vector<PlanAction>& planned = schedule_.actionsAt(t);
    // Borrowed robots must have arrived before their first action.
    for (const auto& a : planned)
    {
      if (!isBorrowedName(a.robot))
        continue;
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(settings_.arrival_timeout_s);
      bool announced = false;
      while (alive())
      {
        if (!processArrivals(t))
          return false;
        if (bindings_.isBound(a.robot))
          break;
        if (!announced)
        {
          publish(factory_msgs::ExecutionStatus::WAITING, t, {}, "waiting for " + a.robot + " to arrive");
          announced = true;
        }
        if (ros::WallTime::now() > until)
        {
          fail(t, a.robot + " did not arrive within " + std::to_string(static_cast<int>(settings_.arrival_timeout_s)) +
                      " s (no robot_arrived for team " + settings_.team + ")");
          return false;
        }
        ros::WallDuration(0.05).sleep();
      }
      if (!alive() || !waitForServer(bindings_.resolve(a.robot), t))
        return false;
    }
    if (!processArrivals(t))
      return false;
    // Resolve names, publish lends, send the goals.
    std::vector<PlanAction> actions;
    std::vector<std::string> busy;
    for (PlanAction a : planned)
    {
      a.robot = bindings_.resolve(a.robot);
      a.target = bindings_.resolve(a.target);
      actions.push_back(a);
      if (a.action == "lend")
      {
        factory_msgs::TransferEvent e;
        e.header.stamp = ros::Time::now();
        e.event = factory_msgs::TransferEvent::TRANSFER_OUT;
        e.robot = a.robot;
        e.from_team = settings_.team;
        e.to_team = a.team;  // empty in a team's own plan: the mediator fills it in
        e.step = t;
        transfer_pub_.publish(e);
        ROS_INFO("%s: step %d: %s lent (transfer_out)", prefix_.c_str(), t, a.robot.c_str());
        continue;
      }
      factory_msgs::RobotTaskGoal g;
      g.action = a.action;
      g.to.x = a.to.x;
      g.to.y = a.to.y;
      g.team = settings_.team;
      g.tool = a.tool;
      g.toy = a.toy;
      g.stage = a.stage;
      g.target = a.target;
      g.step = t;
      g.timeout = settings_.goal_timeout_s;
      client(a.robot)->sendGoal(g);
      busy.push_back(a.robot);
    }
    StepBarrier barrier;
    barrier.start(t, busy);
    std::set<std::string> ok_robots;
    publish(factory_msgs::ExecutionStatus::RUNNING, t, busy,
            "step " + std::to_string(t) + ": " + std::to_string(busy.size()) + " task(s)");
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(settings_.step_timeout_s);
    while (alive() && !barrier.complete())
    {
      for (const auto& r : barrier.busy())
      {
        Client* c = client(r);
        const actionlib::SimpleClientGoalState st = c->getState();
        if (!st.isDone())
          continue;
        const auto result = c->getResult();
        const bool ok = st == actionlib::SimpleClientGoalState::SUCCEEDED && result && result->success;
        std::string reason = result && !result->reason.empty() ? result->reason : st.getText();
        if (reason.empty())
          reason = st.toString();
        barrier.finish(r, ok, reason);
        if (ok)
          ok_robots.insert(r);
      }
      if (barrier.failed())
      {
        taskFailed(t, planned, ok_robots, barrier.failure());
        return false;
      }
      if (ros::WallTime::now() > until)
      {
        std::string names;
        for (const auto& r : barrier.busy())
          names += (names.empty() ? "" : ", ") + r;
        taskFailed(t, planned, ok_robots,
                   "step barrier: " + names + " not done within " +
                       std::to_string(static_cast<int>(settings_.step_timeout_s)) + " s (~step_timeout)");
        return false;
      }
      ros::WallDuration(0.02).sleep();
    }
    if (!alive())
      return false;
    deviations.apply(actions);
    tracker_.apply(planned);
    if (settings_.check_deviation)
      return checkDeviations(planned, actions, deviations);
    return true;
  }

  bool checkDeviations(const std::vector<PlanAction>& planned, const std::vector<PlanAction>& actions,
                       const DeviationDetector& deviations)
  {
    for (size_t i = 0; i < actions.size(); ++i)
    {
      const PlanAction& a = actions[i];
      if (a.action != "move")
        continue;
      geometry_msgs::TransformStamped tf;
      try
      {
        tf = tf_buffer_.lookupTransform(map_frame_, a.robot + "/base_link", ros::Time(0), ros::Duration(0.1));
      }
      catch (const tf2::TransformException& e)
      {
        ROS_WARN_THROTTLE(10.0, "%s: no localisation of %s (%s); deviation not checked", prefix_.c_str(),
                          a.robot.c_str(), e.what());
        continue;
      }
      Deviation d;
      if (deviations.check(a.robot, tf.transform.translation.x, tf.transform.translation.y, d))
      {
        char buf[200];
        snprintf(buf, sizeof(buf), "deviation: %s is %.2f m from the centre of %s after its move (tolerance %.2f m)",
                 d.robot.c_str(), d.distance_m, formatCell(d.expected).c_str(), settings_.deviation_tolerance_m);
        // Replan from where the robot really is.
        tracker_.setCell(planned[i].robot, frame_.cellAt(tf.transform.translation.x, tf.transform.translation.y));
        cancelAll();
        pending_ = buf;
        return false;
      }
    }
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ExecutorSettings settings_;
  WorkspaceFrame frame_;
  std::string prefix_, start_mode_, map_frame_;
  double settle_s_ = 1.0;
  ros::Publisher status_pub_, transfer_pub_;
  ros::Subscriber plan_sub_, transfer_sub_, mediator_sub_;
  std::mutex mutex_;
  factory_msgs::Plan::ConstPtr plan_;
  std::string mediator_status_;
  std::vector<factory_msgs::TransferEvent> arrivals_;
  bool running_ = false;
  std::atomic<bool> replanning_{ false };
  StepSchedule schedule_;
  StateTracker tracker_;
  std::vector<Cell> blocked_;  // cells found blocked at run time (extra_obstacles)
  std::string pending_;        // a replannable failure of the current step
  int replans_ = 0;
  double replan_wait_s_ = 5.0;
  bool have_frame_ = false;
  ros::ServiceClient replan_client_;
  BindingTable bindings_;
  std::map<std::string, std::unique_ptr<Client>> clients_;
  std::string last_state_, last_detail_;
  std::thread worker_;
  std::atomic<bool> stopping_{ false };
};

}  // namespace factory_execution

int main(int argc, char** argv)
{
  ros::init(argc, argv, "executor");
  factory_execution::ExecutorNode node;
  const std::string error = node.setUp();
  if (!error.empty())
  {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), error.c_str());
    return 2;
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  node.start();
  ros::waitForShutdown();
  node.stop();
  return 0;
}
