// driver_node: thin ROS adapter around a RobotDriver backend. Hands the private
// parameters to the core, serves the RobotTask action on `execute`, publishes
// odometry/battery for backends that measure them, and talks the youBot topics
// for the youBot backend.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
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
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <tf2/utils.h>
#include <tf2_ros/transform_listener.h>

#include "factory_drivers/driver_factory.h"

namespace factory_drivers
{
using factory_geometry::Cell;
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;
using factory_geometry::WorkspaceGeometry;

namespace
{
// The parameter server's value as a YAML tree, for the ROS-free Params reader.
YAML::Node toYaml(XmlRpc::XmlRpcValue& v)
{
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i)
        list.push_back(toYaml(v[i]));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto it = v.begin(); it != v.end(); ++it)
        map[it->first] = toYaml(it->second);
      return map;
    }
    default: return YAML::Node(v.toXml());  // dates and binary: text, which no setting accepts
  }
}

// Every parameter under the node's private namespace.
YAML::Node privateParams(const ros::NodeHandle& pnh)
{
  XmlRpc::XmlRpcValue all;
  if (!pnh.getParam(pnh.getNamespace(), all) || all.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    return YAML::Node(YAML::NodeType::Map);
  return toYaml(all);
}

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
  // Advertises and subscribes; called once the driver is configured, so a bad configuration
  // exits before anything is advertised.
  void connect(ros::NodeHandle& nh)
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
    if (cmd_vel_)  // not before connect()
      cmd_vel_.publish(t);
  }

  void sendArmPositions(const std::vector<std::string>& joints, const std::vector<double>& rad) override
  {
    if (arm_)
      arm_.publish(positions(joints, rad, "rad"));
  }

  void sendGripperPositions(const std::vector<std::string>& joints, const std::vector<double>& m) override
  {
    if (gripper_)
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

}  // namespace

class DriverNode
{
public:
  DriverNode() : nh_(), pnh_("~"), tf_listener_(tf_buffer_) {}

  // Throws DriverConfigError; nothing is advertised before it succeeds.
  void setUp()
  {
    // The node reads the common settings; the backend reads its own ~<backend>/… in initialize().
    Params params(privateParams(pnh_), "~");
    hardware_ = params.getString("hardware", "mock");
    const DriverSettings ds = readDriverSettings(params, stripSlash(ros::this_node::getNamespace()));
    robot_ = ds.robot;
    if (robot_.empty())
      throw DriverConfigError("~robot is empty and the node runs in the root namespace; launch it as "
                              "<group ns=\"ROBOT\"><node name=\"driver\" …/></group> or set ~robot");
    prefix_ = robot_ + "/driver";
    map_frame_ = params.getString("map_frame", "map");
    base_frame_ = params.getString("base_frame", robot_ + "/base_link");
    odom_frame_ = params.getString("odom_frame", robot_ + "/odom");
    use_localisation_ = params.getBool("use_localisation", true);
    workspaces_ = readWorkspaces(params);
    default_cell_size_ = params.getDouble("default_cell_size", 0.5);
    const double publish_rate = params.getDouble("publish_rate", 10.0);
    if (!(publish_rate > 0))
      throw DriverConfigError("~publish_rate must be > 0 Hz, found " + std::to_string(publish_rate));

    BackendSettings backend;
    if (hardware_ == "youbot")  // the youBot backend talks through the youBot's topics
    {
      youbot_io_.reset(new RosYoubotIo());
      backend.youbot_io = youbot_io_.get();
    }
    driver_ = makeDriver(hardware_, backend);

    DriverIo io;
    io.now = [] { return ros::Time::now().toSec(); };
    io.sleep = [](double dt) { ros::Duration(dt).sleep(); };
    io.workspace = [this](const std::string& team, WorkspaceGeometry& ws) { return workspace(team, ws); };
    io.pit_stop = [this](const std::string& team, Cell& cell) { return pitStop(team, cell); };
    if (use_localisation_)
      io.localisation = [this](StampedPose& p) { return localisation(p); };
    driver_->initialize(ds, io, params);

    const std::string defaults = params.defaultsUsed();
    if (!defaults.empty())
      ROS_INFO("%s: defaults used: %s", prefix_.c_str(), defaults.c_str());
    for (const std::string& w : params.warnings())
      ROS_WARN("%s: %s", prefix_.c_str(), w.c_str());

    if (youbot_io_)
      youbot_io_->connect(nh_);
    status_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticStatus>("status", 1, true);
    server_.reset(new actionlib::SimpleActionServer<factory_msgs::RobotTaskAction>(
        nh_, "execute", [this](const factory_msgs::RobotTaskGoalConstPtr& g) { onGoal(g); }, false));
    server_->start();
    update_timer_ = nh_.createTimer(ros::Duration(0.05), &DriverNode::onUpdate, this);
    publish_timer_ = nh_.createTimer(ros::Duration(1.0 / publish_rate), &DriverNode::onPublish, this);
    ROS_INFO("%s: %s backend ready, serving %s", prefix_.c_str(), driver_->backendName().c_str(),
             nh_.resolveName("execute").c_str());
  }

  void shutdown()
  {
    if (driver_)
      driver_->cancel();
  }

private:
  // The pit stop of a team: the tf frame <team>/pit_stop its workspace_publisher publishes (the
  // one place of a workspace the floor shares, docs/security.md), as a cell of its workspace.
  bool pitStop(const std::string& team, Cell& cell)
  {
    WorkspaceGeometry ws;
    if (!workspace(team, ws))
      return false;
    try
    {
      const auto t = tf_buffer_.lookupTransform(team + "/workspace", team + "/pit_stop", ros::Time(0),
                                                ros::Duration(0.2));
      cell = ws.cellAtLocal(t.transform.translation.x, t.transform.translation.y);
      return true;
    }
    catch (const tf2::TransformException&)
    {
      return false;
    }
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
    task.cell.x = goal->to.x;
    task.cell.y = goal->to.y;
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
    Health h = driver_->health();
    Pose2D p;
    if (h.ok() && !driver_->pose(p))
      h = { ResultCode::HARDWARE_ERROR,
            "no pose yet: no tf " + map_frame_ + " -> " + base_frame_ + " and no odometry anchor (~initial_pose)" };
    const std::string summary = h.ok() ? std::string("ok") : h.reason;
    if (summary != last_health_)
    {
      if (h.ok())
        ROS_INFO("%s: healthy (%s backend)", prefix_.c_str(), driver_->backendName().c_str());
      else
        ROS_WARN("%s: %s", prefix_.c_str(), h.reason.c_str());
      last_health_ = summary;
      // diagnostic_msgs/DiagnosticStatus: the level for tools (rqt_robot_monitor), the result
      // code a task would fail with now as a value for programs, the reason for people.
      diagnostic_msgs::DiagnosticStatus s;
      s.level = h.ok() ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::ERROR;
      s.name = prefix_;
      s.message = summary;
      s.hardware_id = robot_ + " (" + driver_->backendName() + ")";
      diagnostic_msgs::KeyValue code;
      code.key = "code";
      code.value = resultCodeName(h.code);
      s.values.push_back(code);
      status_pub_.publish(s);
    }
  }

  // odom and battery are advertised once the backend has them: a youBot's come from the
  // youBot's own driver on the same topics.
  void onPublish(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    Pose2D p;
    Twist2D t;
    if (driver_->odometry(p, t))
    {
      if (!odom_pub_)
        odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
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
    BatteryReading reading;
    if (driver_->battery(reading))
    {
      if (!battery_pub_)
        battery_pub_ = nh_.advertise<sensor_msgs::BatteryState>("battery", 1, true);
      sensor_msgs::BatteryState b;
      b.header.stamp = now;
      b.header.frame_id = base_frame_;
      b.voltage = static_cast<float>(reading.voltage);
      b.current = b.charge = b.capacity = b.design_capacity = std::nanf("");
      b.percentage = static_cast<float>(reading.percentage);
      b.power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_DISCHARGING;
      b.power_supply_health = reading.low ? sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_DEAD
                                          : sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_GOOD;
      b.power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_UNKNOWN;
      b.present = reading.present;
      battery_pub_.publish(b);
    }
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::string hardware_, robot_, prefix_, map_frame_, base_frame_, odom_frame_;
  bool use_localisation_ = true;
  double default_cell_size_ = 0.5;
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
