// MockDriver: an in-process simulated robot (no hardware, no mock node).
// A holonomic point with the motion limits of MotionSettings; tool changes,
// processing and charging take a fixed time. For fast whole-factory runs;
// the hardware-level mocks (mock_youbot, mock_nxt_brick) test the real
// backends instead.
#ifndef FACTORY_DRIVERS_MOCK_DRIVER_H
#define FACTORY_DRIVERS_MOCK_DRIVER_H

#include <mutex>

#include "factory_drivers/robot_driver.h"

namespace factory_drivers
{
struct MockSettings
{
  double speed_factor = 1.0;     // actual / commanded speed (fault: < 1 slow, 0 stall)
  double action_duration = 0.5;  // [s] change_tool / process / charge
  bool link_down = false;        // fault: every task fails with LINK_LOST
  bool low_battery = false;      // fault: every task fails with LOW_BATTERY
  bool can_charge = true;
  bool can_manipulate = true;
};

class MockDriver : public RobotDriver
{
public:
  explicit MockDriver(const MockSettings& settings = MockSettings()) : mock_(settings) {}

  Health health() const override;
  std::string backendName() const override { return "mock"; }
  bool odometry(factory_geometry::Pose2D& pose, factory_geometry::Twist2D& twist) const override;

protected:
  // Reads ~mock/… (speed factor, action duration, injected faults, capabilities).
  void onInitialize(const Params& own) override;
  void checkHardware() override;
  void refreshOdometry() override;
  void commandVelocity(const factory_geometry::Twist2D& body) override;
  void stopMotion() override;
  void changeTool(TaskContext& ctx) override;
  void process(TaskContext& ctx) override;
  void charge(TaskContext& ctx) override;

private:
  void integrate();
  void wait(TaskContext& ctx, const std::string& doing);

  MockSettings mock_;
  mutable std::mutex sim_mutex_;
  factory_geometry::Pose2D odom_;
  factory_geometry::Twist2D command_;
  double last_ = 0.0;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_MOCK_DRIVER_H
