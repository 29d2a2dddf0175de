// YoubotDriver: KUKA youBot through its standard ROS interface. The node
// implements YoubotIo with cmd_vel, odom, joint_states and the brics_actuator
// arm/gripper position commands; this class stays ROS-free.
#ifndef FACTORY_DRIVERS_YOUBOT_DRIVER_H
#define FACTORY_DRIVERS_YOUBOT_DRIVER_H

#include <map>
#include <string>
#include <vector>

#include "factory_drivers/robot_driver.h"

namespace factory_drivers
{
// One waypoint of an arm primitive: joint targets and/or gripper targets.
struct ArmWaypoint
{
  std::vector<double> arm;      // [rad] arm_joint_1..5; empty = keep
  std::vector<double> gripper;  // [m] left, right finger; empty = keep
  double dwell = 0.0;           // [s] wait after reaching it
};
using ArmPrimitive = std::vector<ArmWaypoint>;

struct YoubotSettings
{
  std::vector<std::string> arm_joints{ "arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5" };
  std::vector<std::string> gripper_joints{ "gripper_finger_joint_l", "gripper_finger_joint_r" };
  double joint_tolerance = 0.05;     // [rad]
  double gripper_tolerance = 0.002;  // [m]
  double waypoint_timeout = 8.0;     // [s] a waypoint not reached by then: STALLED
  double odom_timeout = 1.0;         // [s] no odom for longer: LINK_LOST
  double min_battery_v = 0.0;        // [V] 0 = no battery check
  // Primitives by name: "change_tool/<tool>", "change_tool/default" (or
  // "change_tool"), "process/<stage>", "process/default" (or "process");
  // the most specific one wins.
  std::map<std::string, ArmPrimitive> primitives;
};

// Validation of incoming messages, shared by the node and tests: empty if
// fine, else what is wrong.
std::string validateOdometry(double x, double y, double yaw);
std::string validateJointState(const std::vector<std::string>& names, size_t positions);

class YoubotIo
{
public:
  virtual ~YoubotIo() = default;
  virtual void sendBaseVelocity(const factory_geometry::Twist2D& body) = 0;
  virtual void sendArmPositions(const std::vector<std::string>& joints, const std::vector<double>& rad) = 0;
  virtual void sendGripperPositions(const std::vector<std::string>& joints, const std::vector<double>& m) = 0;
  // Latest odometry (odom frame); false if none yet.
  virtual bool latestOdom(StampedPose& odom) = 0;
  // Latest joint positions by name and the stamp of the newest joint_states.
  virtual bool latestJoints(std::map<std::string, double>& positions, double& stamp) = 0;
  // Latest battery voltage; false if unknown.
  virtual bool latestBattery(double& /*volts*/) { return false; }
  // Reason of the latest malformed message and when it came; false if none.
  virtual bool lastMalformed(std::string& /*reason*/, double& /*stamp*/) { return false; }
};

class YoubotDriver : public RobotDriver
{
public:
  // DriverConfigError for a primitive with the wrong number of joints.
  YoubotDriver(const YoubotSettings& settings, YoubotIo& io);

  Health health() const override;
  std::string backendName() const override { return "youbot"; }

protected:
  // Reads ~youbot/… (tolerances, timeouts, the arm primitives) and checks the primitives.
  void onInitialize(const Params& own) override;
  void checkHardware() override;
  void refreshOdometry() override;
  void commandVelocity(const factory_geometry::Twist2D& body) override;
  void stopMotion() override;
  void changeTool(TaskContext& ctx) override;
  void process(TaskContext& ctx) override;

private:
  void checkSettings() const;
  const ArmPrimitive* findPrimitive(const std::string& kind, const std::string& detail) const;
  void runPrimitive(TaskContext& ctx, const ArmPrimitive& primitive, const std::string& name);

  YoubotSettings yb_;
  YoubotIo& yio_;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_YOUBOT_DRIVER_H
