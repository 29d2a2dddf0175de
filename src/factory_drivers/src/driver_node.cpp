// driver_node: thin ROS adapter around a RobotDriver backend. Serves the
// RobotTask action on `execute`, publishes odometry/battery for backends that
// compute them, and talks the youBot topics for the youBot backend.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <brics_actuator/JointPositions.h>
#include <factory_msgs/RobotTaskAction.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_ros/transform_listener.h>

#include "factory_drivers/driver_factory.h"

namespace factory_drivers
{
namespace
{
// Reads private params, remembering which defaults were used (logged once).
class Params
{
public:
  explicit Params(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  template <typename T>
  T get(const std::string& name, const T& def)
  {
    T value;
    if (pnh_.getParam(name, value))
      return value;
    std::ostringstream os;
    os << name << "=" << def;
    defaults_.push_back(os.str());
    return def;
  }
  double getD(const std::string& name, double def) { return get<double>(name, def); }

  std::vector<double> getList(const std::string& name, const std::vector<double>& def, size_t size)
  {
    XmlRpc::XmlRpcValue v;
    if (!pnh_.getParam(name, v))
    {
      defaults_.push_back(name + "=[…]");
      return def;
    }
    std::vector<double> out = toDoubles(v, "~" + name);
    if (size && out.size() != size)
      throw DriverConfigError("~" + name + " must be a list of " + std::to_string(size) + " numbers, found " +
                              std::to_string(out.size()));
    return out;
  }

  static std::vector<double> toDoubles(XmlRpc::XmlRpcValue& v, const std::string& where)
  {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray)
      throw DriverConfigError(where + " must be a list of numbers, e.g. [0.0, 0.5], found " + v.toXml());
    std::vector<double> out;
    for (int i = 0; i < v.size(); ++i)
      out.push_back(toDouble(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
  }

  static double toDouble(XmlRpc::XmlRpcValue& v, const std::string& where)
  {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      return static_cast<double>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      return static_cast<int>(v);
    throw DriverConfigError(where + " must be a number, found " + v.toXml());
  }

  std::string defaultsUsed() const
  {
    std::string s;
    for (const auto& d : defaults_)
      s += (s.empty() ? "" : ", ") + d;
    return s;
  }

  const ros::NodeHandle& handle() const { return pnh_; }

private:
  ros::NodeHandle pnh_;
  std::vector<std::string> defaults_;
};

std::string stripSlash(std::string s)
{
  while (!s.empty() && s.front() == '/')
    s.erase(0, 1);
  return s;
}

// The youBot topics.
class RosYoubotIo : public YoubotIo
{
public:
  RosYoubotIo(ros::NodeHandle& nh, const YoubotSettings& s) : settings_(s)
  {
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    arm_ = nh.advertise<brics_actuator::JointPositions>("arm_1/arm_controller/position_command", 1);
    gripper_ = nh.advertise<brics_actuator::JointPositions>("arm_1/gripper_controller/position_command", 1);
    odom_sub_ = nh.subscribe("odom", 5, &RosYoubotIo::onOdom, this);
    joints_sub_ = nh.subscribe("joint_states", 5, &RosYoubotIo::onJoints, this);
    battery_sub_ = nh.subscribe("battery", 1, &RosYoubotIo::onBattery, this);
  }

  void sendBaseVelocity(const Twist2D& b) override
  {
    geometry_msgs::Twist t;
    t.linear.x = b.vx;
    t.linear.y = b.vy;
    t.angular.z = b.wz;
    cmd_vel_.publish(t);
  }

  void sendArmPositions(const std::vector<std::string>& joints, const std::vector<double>& rad) override
  {
    arm_.publish(positions(joints, rad, "rad"));
  }

  void sendGripperPositions(const std::vector<std::string>& joints, const std::vector<double>& m) override
  {
    gripper_.publish(positions(joints, m, "m"));
  }

  bool latestOdom(StampedPose& odom) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    odom = odom_;
    return has_odom_;
  }

  bool latestJoints(std::map<std::string, double>& q, double& stamp) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    q = joints_;
    stamp = joints_stamp_;
    return !joints_.empty();
  }

  bool latestBattery(double& v) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    v = battery_v_;
    return has_battery_;
  }

  bool lastMalformed(std::string& reason, double& stamp) override
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reason = malformed_;
    stamp = malformed_stamp_;
    return !malformed_.empty();
  }

private:
  brics_actuator::JointPositions positions(const std::vector<std::string>& joints, const std::vector<double>& v,
                                           const std::string& unit)
  {
    brics_actuator::JointPositions msg;
    msg.poisonStamp.originator = ros::this_node::getName();
    msg.poisonStamp.qos = 1.0;
    const ros::Time now = ros::Time::now();
    for (size_t i = 0; i < joints.size() && i < v.size(); ++i)
    {
      brics_actuator::JointValue jv;
      jv.timeStamp = now;
      jv.joint_uri = joints[i];
      jv.unit = unit;
      jv.value = v[i];
      msg.positions.push_back(jv);
    }
    return msg;
  }

  void malformed(const std::string& what)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    malformed_ = what;
    malformed_stamp_ = ros::Time::now().toSec();
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& msg)
  {
    const auto& p = msg->pose.pose;
    const double yaw = tf2::getYaw(p.orientation);
    const std::string err = validateOdometry(p.position.x, p.position.y, yaw);
    if (!err.empty())
    {
      ROS_WARN_THROTTLE(5.0, "%s: dropping odom: %s", ros::this_node::getName().c_str(), err.c_str());
      malformed(err);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    odom_.pose.x = p.position.x;
    odom_.pose.y = p.position.y;
    odom_.pose.yaw = yaw;
    // Stamp with arrival time: the link check is about arrival, not clocks.
    odom_.stamp = ros::Time::now().toSec();
    has_odom_ = true;
  }

  void onJoints(const sensor_msgs::JointState::ConstPtr& msg)
  {
    const std::string err = validateJointState(msg->name, msg->position.size());
    if (!err.empty())
    {
      ROS_WARN_THROTTLE(5.0, "%s: dropping joint_states: %s", ros::this_node::getName().c_str(), err.c_str());
      malformed(err);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < msg->name.size(); ++i)
      joints_[msg->name[i]] = msg->position[i];
    joints_stamp_ = ros::Time::now().toSec();
  }

  void onBattery(const sensor_msgs::BatteryState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    battery_v_ = msg->voltage;
    has_battery_ = std::isfinite(msg->voltage);
  }

  YoubotSettings settings_;
  ros::Publisher cmd_vel_, arm_, gripper_;
  ros::Subscriber odom_sub_, joints_sub_, battery_sub_;
  std::mutex mutex_;
  StampedPose odom_;
  bool has_odom_ = false;
  std::map<std::string, double> joints_;
  double joints_stamp_ = 0.0;
  double battery_v_ = 0.0;
  bool has_battery_ = false;
  std::string malformed_;
  double malformed_stamp_ = 0.0;
};

ArmPrimitive parsePrimitive(XmlRpc::XmlRpcValue& v, const std::string& where)
{
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw DriverConfigError(where + " must be a list of waypoints like {arm: [5 × rad], gripper: [l, r], dwell: s}");
  ArmPrimitive p;
  for (int i = 0; i < v.size(); ++i)
  {
    const std::string w = where + "[" + std::to_string(i) + "]";
    XmlRpc::XmlRpcValue& e = v[i];
    if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw DriverConfigError(w + " must be a map {arm: [...], gripper: [...], dwell: s}, found " + e.toXml());
    ArmWaypoint wp;
    for (auto it = e.begin(); it != e.end(); ++it)
    {
      if (it->first == "arm")
        wp.arm = Params::toDoubles(it->second, w + ".arm");
      else if (it->first == "gripper")
        wp.gripper = Params::toDoubles(it->second, w + ".gripper");
      else if (it->first == "dwell")
        wp.dwell = Params::toDouble(it->second, w + ".dwell");
      else
        throw DriverConfigError(w + ": unknown key '" + it->first + "'; keys are arm, gripper, dwell");
    }
    p.push_back(wp);
  }
  return p;
}

}  // namespace

class DriverNode
{
public:
  DriverNode() : nh_(), pnh_("~"), params_(pnh_), tf_listener_(tf_buffer_) {}

  // Throws DriverConfigError; nothing is advertised before it succeeds.
  void setUp()
  {
    hardware_ = params_.get<std::string>("hardware", "mock");
    robot_ = params_.get<std::string>("robot", stripSlash(ros::this_node::getNamespace()));
    if (robot_.empty())
      throw DriverConfigError("~robot is empty and the node runs in the root namespace; launch it as "
                              "<group ns=\"ROBOT\"><node name=\"driver\" …/></group> or set ~robot");
    prefix_ = robot_ + "/driver";
    map_frame_ = params_.get<std::string>("map_frame", "map");
    base_frame_ = params_.get<std::string>("base_frame", robot_ + "/base_link");
    odom_frame_ = params_.get<std::string>("odom_frame", robot_ + "/odom");
    use_localisation_ = params_.get<bool>("use_localisation", true);

    DriverSettings ds;
    ds.robot = robot_;
    ds.team = params_.get<std::string>("team", "");
    MotionSettings& m = ds.motion;
    m.xy_tolerance = params_.getD("motion/xy_tolerance", m.xy_tolerance);
    m.yaw_tolerance = params_.getD("motion/yaw_tolerance", m.yaw_tolerance);
    m.max_speed = params_.getD("motion/max_speed", m.max_speed);
    m.max_accel = params_.getD("motion/max_accel", m.max_accel);
    m.max_yaw_rate = params_.getD("motion/max_yaw_rate", m.max_yaw_rate);
    m.kp_xy = params_.getD("motion/kp_xy", m.kp_xy);
    m.kp_yaw = params_.getD("motion/kp_yaw", m.kp_yaw);
    m.control_period = 1.0 / params_.getD("motion/control_rate", 1.0 / m.control_period);
    m.stall_timeout = params_.getD("motion/stall_timeout", m.stall_timeout);
    m.stall_min_progress = params_.getD("motion/stall_min_progress", m.stall_min_progress);
    m.pose_timeout = params_.getD("motion/pose_timeout", m.pose_timeout);
    TaskTimeouts& t = ds.timeouts;
    t.move = params_.getD("timeouts/move", t.move);
    t.change_tool = params_.getD("timeouts/change_tool", t.change_tool);
    t.process = params_.getD("timeouts/process", t.process);
    t.charge = params_.getD("timeouts/charge", t.charge);
    t.stop = params_.getD("timeouts/stop", t.stop);
    if (pnh_.hasParam("initial_pose"))
    {
      const std::vector<double> ip = params_.getList("initial_pose", {}, 3);
      ds.has_initial_pose = true;
      ds.initial_pose.x = ip[0];
      ds.initial_pose.y = ip[1];
      ds.initial_pose.yaw = ip[2];
    }
    readWorkspaces();
    default_cell_size_ = params_.getD("default_cell_size", 0.5);

    BackendSettings bs;
    readMock(bs.mock);
    readYoubot(bs.youbot);
    readNxt(bs.nxt);
    if (hardware_ == "youbot")
    {
      youbot_io_.reset(new RosYoubotIo(nh_, bs.youbot));
      bs.youbot_io = youbot_io_.get();
    }
    driver_ = makeDriver(hardware_, bs);

    DriverIo io;
    io.now = [] { return ros::Time::now().toSec(); };
    io.sleep = [](double dt) { ros::Duration(dt).sleep(); };
    io.workspace = [this](const std::string& team, WorkspaceGeometry& ws) { return workspace(team, ws); };
    if (use_localisation_)
      io.localisation = [this](StampedPose& p) { return localisation(p); };
    driver_->initialize(ds, io);

    const std::string unused = params_.defaultsUsed();
    if (!unused.empty())
      ROS_INFO("%s: defaults used: %s", prefix_.c_str(), unused.c_str());

    if (hardware_ != "youbot")
      odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    if (hardware_ == "nxt")
      battery_pub_ = nh_.advertise<sensor_msgs::BatteryState>("battery", 1, true);
    status_pub_ = pnh_.advertise<std_msgs::String>("status", 1, true);
    server_.reset(new actionlib::SimpleActionServer<factory_msgs::RobotTaskAction>(
        nh_, "execute", [this](const factory_msgs::RobotTaskGoalConstPtr& g) { onGoal(g); }, false));
    server_->start();
    update_timer_ = nh_.createTimer(ros::Duration(0.05), &DriverNode::onUpdate, this);
    publish_timer_ = nh_.createTimer(ros::Duration(1.0 / params_.getD("publish_rate", 10.0)),
                                     &DriverNode::onPublish, this);
    ROS_INFO("%s: %s backend ready, serving %s", prefix_.c_str(), driver_->backendName().c_str(),
             nh_.resolveName("execute").c_str());
  }

  void shutdown()
  {
    if (driver_)
      driver_->cancel();
  }

private:
  void readWorkspaces()
  {
    XmlRpc::XmlRpcValue v;
    if (!pnh_.getParam("workspaces", v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw DriverConfigError("~workspaces must map team names to {cell_size: m, origin: [x, y, yaw], size: [W, H]}");
    for (auto it = v.begin(); it != v.end(); ++it)
    {
      const std::string w = "~workspaces/" + it->first;
      if (it->second.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw DriverConfigError(w + " must be a map {cell_size: m, origin: [x, y, yaw], size: [W, H]}");
      WorkspaceGeometry ws;
      for (auto f = it->second.begin(); f != it->second.end(); ++f)
      {
        if (f->first == "cell_size")
          ws.cell_size = Params::toDouble(f->second, w + "/cell_size");
        else if (f->first == "origin")
        {
          std::vector<double> o = Params::toDoubles(f->second, w + "/origin");
          if (o.size() != 3)
            throw DriverConfigError(w + "/origin must be [x, y, yaw] in metres and radians, found " +
                                    std::to_string(o.size()) + " values");
          ws.origin_x = o[0];
          ws.origin_y = o[1];
          ws.origin_yaw = o[2];
        }
        else if (f->first == "size")
        {
          std::vector<double> s = Params::toDoubles(f->second, w + "/size");
          if (s.size() != 2)
            throw DriverConfigError(w + "/size must be [W, H]");
          ws.width = static_cast<int>(s[0]);
          ws.height = static_cast<int>(s[1]);
        }
        else
          throw DriverConfigError(w + ": unknown key '" + f->first + "'; keys are cell_size, origin, size");
      }
      if (!(ws.cell_size > 0))
        throw DriverConfigError(w + "/cell_size must be > 0 m");
      workspaces_[it->first] = ws;
    }
  }

  void readMock(MockSettings& s)
  {
    s.speed_factor = params_.getD("mock/speed_factor", s.speed_factor);
    s.action_duration = params_.getD("mock/action_duration", s.action_duration);
    s.link_down = params_.get<bool>("mock/link_down", s.link_down);
    s.low_battery = params_.get<bool>("mock/low_battery", s.low_battery);
    s.can_charge = params_.get<bool>("mock/can_charge", s.can_charge);
    s.can_manipulate = params_.get<bool>("mock/can_manipulate", s.can_manipulate);
  }

  void readYoubot(YoubotSettings& s)
  {
    if (hardware_ != "youbot")
      return;
    s.joint_tolerance = params_.getD("youbot/joint_tolerance", s.joint_tolerance);
    s.gripper_tolerance = params_.getD("youbot/gripper_tolerance", s.gripper_tolerance);
    s.waypoint_timeout = params_.getD("youbot/waypoint_timeout", s.waypoint_timeout);
    s.odom_timeout = params_.getD("youbot/odom_timeout", s.odom_timeout);
    s.min_battery_v = params_.getD("youbot/min_battery_v", s.min_battery_v);
    XmlRpc::XmlRpcValue v;
    if (pnh_.getParam("youbot/primitives", v))
    {
      if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw DriverConfigError("~youbot/primitives must map names (change_tool, process/cut, …) to waypoint lists");
      for (auto it = v.begin(); it != v.end(); ++it)
      {
        if (it->second.getType() == XmlRpc::XmlRpcValue::TypeStruct)  // nested: process: {cut: [...]}
        {
          for (auto jt = it->second.begin(); jt != it->second.end(); ++jt)
            s.primitives[it->first + "/" + jt->first] =
                parsePrimitive(jt->second, "~youbot/primitives/" + it->first + "/" + jt->first);
        }
        else
          s.primitives[it->first] = parsePrimitive(it->second, "~youbot/primitives/" + it->first);
      }
    }
    else
      ROS_WARN("%s: ~youbot/primitives not set: change_tool and process will be rejected", prefix_.c_str());
  }

  void readNxt(NxtSettings& s)
  {
    if (hardware_ != "nxt")
      return;
    s.device = params_.get<std::string>("nxt/device", s.device);
    s.reply_timeout = params_.getD("nxt/reply_timeout", s.reply_timeout);
    const std::vector<double> ports = params_.getList("nxt/ports", { 0, 1, 2 }, 3);
    for (size_t i = 0; i < 3; ++i)
      s.ports[i] = static_cast<uint8_t>(ports[i]);
    s.kinematics.wheel_radius = params_.getD("nxt/wheel_radius", s.kinematics.wheel_radius);
    s.kinematics.base_radius = params_.getD("nxt/base_radius", s.kinematics.base_radius);
    s.kinematics.gear_ratio = params_.getD("nxt/gear_ratio", s.kinematics.gear_ratio);
    const std::vector<double> angles = params_.getList("nxt/wheel_angles_deg", { 0, 120, 240 }, 3);
    const std::vector<double> signs = params_.getList("nxt/motor_signs", { 1, 1, 1 }, 3);
    for (size_t i = 0; i < 3; ++i)
    {
      s.kinematics.wheel_angles[i] = angles[i] * M_PI / 180.0;
      s.kinematics.motor_signs[i] = static_cast<int>(signs[i]);
    }
    s.max_motor_speed_dps = params_.getD("nxt/max_motor_speed_dps", s.max_motor_speed_dps);
    s.regulated = params_.get<bool>("nxt/regulated", s.regulated);
    s.min_battery_v = params_.getD("nxt/min_battery_v", s.min_battery_v);
    s.battery_period = params_.getD("nxt/battery_period", s.battery_period);
    s.keepalive_period = params_.getD("nxt/keepalive_period", s.keepalive_period);
    s.reconnect_period = params_.getD("nxt/reconnect_period", s.reconnect_period);
    s.idle_odometry_period = params_.getD("nxt/idle_odometry_period", s.idle_odometry_period);
    s.max_protocol_errors = params_.get<int>("nxt/max_protocol_errors", s.max_protocol_errors);
    s.max_timeouts = params_.get<int>("nxt/max_timeouts", s.max_timeouts);
    s.tone_hz = static_cast<uint16_t>(params_.get<int>("nxt/tone_hz", s.tone_hz));
    s.tone_ms = static_cast<uint16_t>(params_.get<int>("nxt/tone_ms", s.tone_ms));
    s.charge_duration = params_.getD("nxt/charge_duration", s.charge_duration);
    s.can_manipulate = params_.get<bool>("nxt/can_manipulate", s.can_manipulate);
    s.manipulate_duration = params_.getD("nxt/manipulate_duration", s.manipulate_duration);
    battery_empty_v_ = params_.getD("nxt/battery_empty_v", 6.0);
    battery_full_v_ = params_.getD("nxt/battery_full_v", 9.0);
  }

  bool workspace(const std::string& team, WorkspaceGeometry& ws)
  {
    auto it = workspaces_.find(team);
    if (it != workspaces_.end())
    {
      ws = it->second;
      return true;
    }
    // Fallback: the static tf map -> <team>/workspace and ~default_cell_size.
    try
    {
      const auto t = tf_buffer_.lookupTransform(map_frame_, team + "/workspace", ros::Time(0), ros::Duration(0.2));
      ws = WorkspaceGeometry();
      ws.cell_size = default_cell_size_;
      ws.origin_x = t.transform.translation.x;
      ws.origin_y = t.transform.translation.y;
      ws.origin_yaw = tf2::getYaw(t.transform.rotation);
      return true;
    }
    catch (const tf2::TransformException&)
    {
      return false;
    }
  }

  bool localisation(StampedPose& out)
  {
    try
    {
      const auto t = tf_buffer_.lookupTransform(map_frame_, base_frame_, ros::Time(0));
      out.pose.x = t.transform.translation.x;
      out.pose.y = t.transform.translation.y;
      out.pose.yaw = tf2::getYaw(t.transform.rotation);
      out.stamp = t.header.stamp.toSec();
      return true;
    }
    catch (const tf2::TransformException& e)
    {
      ROS_DEBUG_THROTTLE(5.0, "%s: no localisation (%s); using odometry", prefix_.c_str(), e.what());
      return false;
    }
  }

  void onGoal(const factory_msgs::RobotTaskGoalConstPtr& goal)
  {
    factory_msgs::RobotTaskResult result;
    Task task;
    if (!parseTaskKind(goal->action, task.kind))
    {
      result.success = false;
      result.code = factory_msgs::RobotTaskResult::INVALID_GOAL;
      result.reason = robot_ + ": unknown action '" + goal->action + "'; use move, change_tool, process, charge, stop";
      ROS_WARN("%s: %s", prefix_.c_str(), result.reason.c_str());
      server_->setAborted(result, result.reason);
      return;
    }
    task.cell_x = goal->to.x;
    task.cell_y = goal->to.y;
    task.team = goal->team;
    task.tool = goal->tool;
    task.toy = goal->toy;
    task.stage = goal->stage;
    task.target = goal->target;
    task.step = goal->step;
    task.timeout_s = goal->timeout;
    ROS_INFO("%s: step %d: %s", prefix_.c_str(), task.step, describeTask(task).c_str());
    const TaskResult r = driver_->execute(
        task,
        [this](const TaskFeedback& f) {
          factory_msgs::RobotTaskFeedback fb;
          fb.progress = static_cast<float>(f.progress);
          fb.state = f.state;
          fb.pose.x = f.pose.x;
          fb.pose.y = f.pose.y;
          fb.pose.theta = f.pose.yaw;
          server_->publishFeedback(fb);
        },
        [this] { return server_->isPreemptRequested() || !ros::ok(); });
    publishHealth();  // before the result, so clients see the state it left
    result.success = r.success();
    result.code = static_cast<uint8_t>(r.code);
    result.reason = r.reason;
    if (r.success())
    {
      ROS_INFO("%s: step %d: %s", prefix_.c_str(), task.step, r.reason.c_str());
      server_->setSucceeded(result, r.reason);
    }
    else if (r.code == ResultCode::PREEMPTED)
    {
      ROS_INFO("%s: step %d: %s", prefix_.c_str(), task.step, r.reason.c_str());
      server_->setPreempted(result, r.reason);
    }
    else
    {
      ROS_WARN("%s: step %d: %s: %s", prefix_.c_str(), task.step, resultCodeName(r.code), r.reason.c_str());
      server_->setAborted(result, r.reason);
    }
  }

  void onUpdate(const ros::TimerEvent&)
  {
    driver_->update();
    driver_->updateLocalisation();
    publishHealth();
  }

  void publishHealth()
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    std::string h = driver_->health();
    Pose2D p;
    if (h.empty() && !driver_->pose(p))
      h = "no pose yet: no tf " + map_frame_ + " -> " + base_frame_ + " and no odometry anchor (~initial_pose)";
    if (h != last_health_)
    {
      if (h.empty())
        ROS_INFO("%s: healthy (%s backend)", prefix_.c_str(), driver_->backendName().c_str());
      else
        ROS_WARN("%s: %s", prefix_.c_str(), h.c_str());
      last_health_ = h;
      std_msgs::String s;
      s.data = h.empty() ? "ok" : h;
      status_pub_.publish(s);
    }
  }

  void onPublish(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    Pose2D p;
    Twist2D t;
    if (odom_pub_ && driver_->odometry(p, t))
    {
      nav_msgs::Odometry o;
      o.header.stamp = now;
      o.header.frame_id = odom_frame_;
      o.child_frame_id = base_frame_;
      o.pose.pose.position.x = p.x;
      o.pose.pose.position.y = p.y;
      o.pose.pose.orientation.z = std::sin(p.yaw / 2);
      o.pose.pose.orientation.w = std::cos(p.yaw / 2);
      o.twist.twist.linear.x = t.vx;
      o.twist.twist.linear.y = t.vy;
      o.twist.twist.angular.z = t.wz;
      odom_pub_.publish(o);
    }
    auto* nxt = dynamic_cast<NxtDriver*>(driver_.get());
    double v = 0;
    if (battery_pub_ && nxt && nxt->batteryVoltage(v))
    {
      sensor_msgs::BatteryState b;
      b.header.stamp = now;
      b.header.frame_id = base_frame_;
      b.voltage = static_cast<float>(v);
      b.current = b.charge = b.capacity = b.design_capacity = std::nanf("");
      b.percentage = static_cast<float>(
          std::max(0.0, std::min(1.0, (v - battery_empty_v_) / (battery_full_v_ - battery_empty_v_))));
      b.power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_DISCHARGING;
      b.power_supply_health = v < 6.5 ? sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_DEAD
                                      : sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_GOOD;
      b.power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_UNKNOWN;
      b.present = nxt->connected();
      battery_pub_.publish(b);
    }
  }

  ros::NodeHandle nh_, pnh_;
  Params params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::string hardware_, robot_, prefix_, map_frame_, base_frame_, odom_frame_;
  bool use_localisation_ = true;
  double default_cell_size_ = 0.5, battery_empty_v_ = 6.0, battery_full_v_ = 9.0;
  std::map<std::string, WorkspaceGeometry> workspaces_;
  std::unique_ptr<RosYoubotIo> youbot_io_;
  std::unique_ptr<RobotDriver> driver_;
  std::unique_ptr<actionlib::SimpleActionServer<factory_msgs::RobotTaskAction>> server_;
  ros::Publisher odom_pub_, battery_pub_, status_pub_;
  ros::Timer update_timer_, publish_timer_;
  std::string last_health_ = "(unset)";
  std::mutex health_mutex_;
};

}  // namespace factory_drivers

int main(int argc, char** argv)
{
  ros::init(argc, argv, "driver");
  factory_drivers::DriverNode node;
  try
  {
    node.setUp();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 2;
  }
  ros::AsyncSpinner spinner(3);
  spinner.start();
  ros::waitForShutdown();
  node.shutdown();
  return 0;
}
