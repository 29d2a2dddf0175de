// NxtDriver: LEGO NXT three-omniwheel robot (chargers) over the direct-
// command protocol. Odometry from motor rotation counts, battery from
// GETBATTERYLEVEL, link kept with KEEPALIVE and re-opened after a drop.
#ifndef FACTORY_DRIVERS_NXT_DRIVER_H
#define FACTORY_DRIVERS_NXT_DRIVER_H

#include <array>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "factory_drivers/nxt_brick.h"
#include "factory_drivers/omni_kinematics.h"
#include "factory_drivers/robot_driver.h"

namespace factory_drivers
{
struct NxtSettings
{
  std::string device = "/dev/rfcomm0";                                        // tty / pty path, or usb / usb:N
  double reply_timeout = 0.3;                                                 // [s]
  std::array<uint8_t, 3> ports{ { nxt::PORT_A, nxt::PORT_B, nxt::PORT_C } };  // motor of wheel 0, 1, 2
  OmniSettings kinematics;
  double max_motor_speed_dps = 800.0;  // [deg/s] motor speed at power 100 (speed regulation)
  bool regulated = true;               // use the brick's speed regulation
  double min_battery_v = 6.5;          // [V] below: LOW_BATTERY
  double battery_empty_v = 6.0;        // [V] 0 % in BatteryReading::percentage
  double battery_full_v = 9.0;         // [V] 100 %
  double battery_period = 1.0;         // [s] battery polling
  double keepalive_period = 30.0;      // [s]
  double reconnect_period = 1.0;       // [s]
  double idle_odometry_period = 0.2;   // [s] odometry polling while idle
  int max_protocol_errors = 3;         // malformed replies in a row before HARDWARE_ERROR
  int max_timeouts = 2;                // reply timeouts in a row before the link counts as lost
  uint16_t tone_hz = 880;              // [Hz] charge / process signal
  uint16_t tone_ms = 200;              // [ms]
  double charge_duration = 2.0;        // [s]
  bool can_manipulate = false;         // accept change_tool / process as timed dwell primitives
  double manipulate_duration = 1.0;    // [s]
};

class NxtDriver : public RobotDriver
{
public:
  using TransportFactory = std::function<std::unique_ptr<nxt::Transport>(const std::string&)>;

  // DriverConfigError (or std::invalid_argument for the kinematics) on bad settings.
  explicit NxtDriver(const NxtSettings& settings = NxtSettings(), TransportFactory factory = nxt::makeTransport);
  ~NxtDriver() override;

  Health health() const override;
  void update() override;
  std::string backendName() const override { return "nxt"; }
  bool odometry(factory_geometry::Pose2D& pose, factory_geometry::Twist2D& twist) const override;
  // The last GETBATTERYLEVEL; low below nxt/min_battery_v.
  bool battery(BatteryReading& reading) const override;

  const NxtSettings& settings() const { return nxt_; }
  bool connected() const;
  // Number of successful (re)connections.
  int connections() const { return connections_; }

protected:
  // Reads ~nxt/…, checks it, opens the device and connects.
  void onInitialize(const Params& own) override;
  void checkHardware() override;
  void refreshOdometry() override;
  void commandVelocity(const factory_geometry::Twist2D& body) override;
  void stopMotion() override;
  void charge(TaskContext& ctx) override;
  void changeTool(TaskContext& ctx) override;
  void process(TaskContext& ctx) override;

private:
  // Runs fn on the brick under the I/O mutex, sorting errors: transport
  // errors close the link (LINK_LOST), repeated malformed replies give
  // HARDWARE_ERROR. Returns false on a tolerated (first few) error. Only
  // calls that got a reply clear the error counters.
  bool withBrick(const std::function<void(nxt::NxtBrick&)>& fn, const char* what, bool expects_reply = true);
  void tryConnect();
  void readBattery();
  void readOdometry();
  void dwell(TaskContext& ctx, double duration, const std::string& doing);
  void markLost(const std::string& why);
  void checkSettings() const;

  NxtSettings nxt_;
  TransportFactory factory_;
  OmniKinematics kinematics_;
  std::unique_ptr<nxt::NxtBrick> brick_;
  mutable std::mutex io_mutex_;  // brick access + the fields below
  bool connected_ = false;
  std::string link_error_;
  std::string protocol_error_;
  int protocol_errors_ = 0, timeouts_ = 0;
  int connections_ = 0;
  double last_reply_ = -1e9, last_attempt_ = -1e9, last_battery_ = -1e9, last_keepalive_ = -1e9, last_odom_ = -1e9;
  mutable std::mutex data_mutex_;  // battery and odometry below
  bool have_battery_ = false;
  double battery_v_ = 0.0;
  OmniOdometry odometry_;
  factory_geometry::Twist2D twist_;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_NXT_DRIVER_H
