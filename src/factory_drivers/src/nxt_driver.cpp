#include "factory_drivers/nxt_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace factory_drivers
{
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;
using nxt::NxtBrick;
using nxt::ProtocolError;
using nxt::TransportError;

namespace
{
void readSettings(const Params& p, NxtSettings& s)
{
  s.device = p.getString("device", s.device);
  s.reply_timeout = p.getDouble("reply_timeout", s.reply_timeout);
  const std::vector<double> ports = p.getDoubles("ports",
                                                 { double(s.ports[0]), double(s.ports[1]), double(s.ports[2]) }, 3);
  for (size_t i = 0; i < 3; ++i)
  {
    if (ports[i] < 0 || ports[i] > 255 || ports[i] != std::floor(ports[i]))
      throw DriverConfigError(p.name("ports") + "[" + std::to_string(i) +
                              "] must be a motor port 0 (A), 1 (B) or 2 (C)");
    s.ports[i] = static_cast<uint8_t>(ports[i]);
  }
  OmniSettings& k = s.kinematics;
  k.wheel_radius = p.getDouble("wheel_radius", k.wheel_radius);
  k.base_radius = p.getDouble("base_radius", k.base_radius);
  k.gear_ratio = p.getDouble("gear_ratio", k.gear_ratio);
  std::vector<double> angles_deg;
  for (double a : k.wheel_angles)
    angles_deg.push_back(a * 180.0 / M_PI);
  angles_deg = p.getDoubles("wheel_angles_deg", angles_deg, 3);
  const std::vector<double> signs =
      p.getDoubles("motor_signs", { double(k.motor_signs[0]), double(k.motor_signs[1]), double(k.motor_signs[2]) }, 3);
  for (size_t i = 0; i < 3; ++i)
  {
    k.wheel_angles[i] = angles_deg[i] * M_PI / 180.0;
    k.motor_signs[i] = static_cast<int>(signs[i]);
  }
  s.max_motor_speed_dps = p.getDouble("max_motor_speed_dps", s.max_motor_speed_dps);
  s.regulated = p.getBool("regulated", s.regulated);
  s.min_battery_v = p.getDouble("min_battery_v", s.min_battery_v);
  s.battery_empty_v = p.getDouble("battery_empty_v", s.battery_empty_v);
  s.battery_full_v = p.getDouble("battery_full_v", s.battery_full_v);
  s.battery_period = p.getDouble("battery_period", s.battery_period);
  s.keepalive_period = p.getDouble("keepalive_period", s.keepalive_period);
  s.reconnect_period = p.getDouble("reconnect_period", s.reconnect_period);
  s.idle_odometry_period = p.getDouble("idle_odometry_period", s.idle_odometry_period);
  s.max_protocol_errors = p.getInt("max_protocol_errors", s.max_protocol_errors);
  s.max_timeouts = p.getInt("max_timeouts", s.max_timeouts);
  s.tone_hz = static_cast<uint16_t>(p.getInt("tone_hz", s.tone_hz));
  s.tone_ms = static_cast<uint16_t>(p.getInt("tone_ms", s.tone_ms));
  s.charge_duration = p.getDouble("charge_duration", s.charge_duration);
  s.can_manipulate = p.getBool("can_manipulate", s.can_manipulate);
  s.manipulate_duration = p.getDouble("manipulate_duration", s.manipulate_duration);
}
}  // namespace

NxtDriver::NxtDriver(const NxtSettings& settings, TransportFactory factory)
  : nxt_(settings), factory_(std::move(factory)), kinematics_(settings.kinematics), odometry_(kinematics_)
{
  checkSettings();
}

void NxtDriver::checkSettings() const
{
  if (!(nxt_.max_motor_speed_dps > 0))
    throw DriverConfigError("nxt/max_motor_speed_dps must be > 0, got " + std::to_string(nxt_.max_motor_speed_dps));
  if (!(nxt_.reply_timeout > 0))
    throw DriverConfigError("nxt/reply_timeout must be > 0 s, got " + std::to_string(nxt_.reply_timeout));
  if (!(nxt_.battery_full_v > nxt_.battery_empty_v))
    throw DriverConfigError("nxt/battery_full_v (" + std::to_string(nxt_.battery_full_v) +
                            " V) must be above nxt/battery_empty_v (" + std::to_string(nxt_.battery_empty_v) + " V)");
  for (size_t i = 0; i < 3; ++i)
  {
    if (nxt_.ports[i] > nxt::PORT_C)
      throw DriverConfigError("nxt/ports[" + std::to_string(i) + "] is " + std::to_string(nxt_.ports[i]) +
                              "; motor ports are 0 (A), 1 (B), 2 (C)");
    for (size_t j = 0; j < i; ++j)
      if (nxt_.ports[i] == nxt_.ports[j])
        throw DriverConfigError("nxt/ports lists port " + std::to_string(nxt_.ports[i]) +
                                " twice; each wheel needs its own motor");
  }
}

NxtDriver::~NxtDriver()
{
  stopMotion();
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (brick_)
    brick_->disconnect();
}

void NxtDriver::onInitialize(const Params& own)
{
  readSettings(own, nxt_);
  checkSettings();
  try
  {
    kinematics_ = OmniKinematics(nxt_.kinematics);
  }
  catch (const std::invalid_argument& e)
  {
    throw DriverConfigError(own.name("") + "…: " + e.what());
  }
  odometry_ = OmniOdometry(kinematics_);
  try
  {
    brick_.reset(new NxtBrick(factory_(nxt_.device), nxt_.reply_timeout));
  }
  catch (const std::invalid_argument& e)
  {
    throw DriverConfigError(e.what());
  }
  link_error_ = "not connected yet to " + brick_->describe();
  std::lock_guard<std::mutex> lock(io_mutex_);
  tryConnect();
}

bool NxtDriver::connected() const
{
  std::lock_guard<std::mutex> lock(io_mutex_);
  return connected_;
}

bool NxtDriver::battery(BatteryReading& reading) const
{
  const bool link_up = connected();
  std::lock_guard<std::mutex> lock(data_mutex_);
  if (!have_battery_)
    return false;
  reading.voltage = battery_v_;
  reading.percentage =
      std::max(0.0, std::min(1.0, (battery_v_ - nxt_.battery_empty_v) / (nxt_.battery_full_v - nxt_.battery_empty_v)));
  reading.low = battery_v_ < nxt_.min_battery_v;
  reading.present = link_up;
  return true;
}

bool NxtDriver::odometry(Pose2D& pose, Twist2D& twist) const
{
  std::lock_guard<std::mutex> lock(data_mutex_);
  pose = odometry_.pose();
  twist = twist_;
  return last_odom_ > -1e8;
}

Health NxtDriver::health() const
{
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (!connected_)
    return { ResultCode::LINK_LOST, "NXT link lost: " + link_error_ };
  {
    std::lock_guard<std::mutex> dlock(data_mutex_);
    if (have_battery_ && battery_v_ < nxt_.min_battery_v)
    {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "NXT battery low: %.2f V < %.2f V", battery_v_, nxt_.min_battery_v);
      return { ResultCode::LOW_BATTERY, buf };
    }
  }
  if (protocol_errors_ > 0)
    return { ResultCode::HARDWARE_ERROR, "NXT replies malformed: " + protocol_error_ };
  return {};
}

void NxtDriver::markLost(const std::string& why)
{
  // io_mutex_ held
  if (brick_)
    brick_->disconnect();
  connected_ = false;
  link_error_ = why;
  last_attempt_ = io_.now();
}

void NxtDriver::tryConnect()
{
  // io_mutex_ held
  const double now = io_.now();
  if (now - last_attempt_ < nxt_.reconnect_period)
    return;
  last_attempt_ = now;
  try
  {
    brick_->connect();
  }
  catch (const TransportError& e)
  {
    link_error_ = e.what();
    return;
  }
  try
  {
    brick_->keepAlive();
    const uint16_t mv = brick_->getBatteryLevel();
    for (uint8_t port : nxt_.ports)
    {
      nxt::OutputCommand c;
      c.port = port;
      c.power = 0;
      brick_->setOutputState(c, true);
    }
    {
      std::lock_guard<std::mutex> dlock(data_mutex_);
      battery_v_ = mv / 1000.0;
      have_battery_ = true;
      odometry_.resetBaseline();
    }
  }
  catch (const std::exception& e)
  {
    brick_->disconnect();
    link_error_ = brick_->describe() + " opened, but no NXT answers correctly: " + e.what() +
                  " (wrong device, or the brick is busy?)";
    return;
  }
  connected_ = true;
  protocol_errors_ = 0;
  timeouts_ = 0;
  protocol_error_.clear();
  link_error_.clear();
  ++connections_;
  last_reply_ = last_battery_ = last_keepalive_ = io_.now();
}

bool NxtDriver::withBrick(const std::function<void(NxtBrick&)>& fn, const char* what, bool expects_reply)
{
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (!connected_)
    throw DriverFault(ResultCode::LINK_LOST, "NXT link " + brick_->describe() + " is down (" + link_error_ +
                                                 "); reconnecting every " +
                                                 std::to_string(nxt_.reconnect_period).substr(0, 4) + " s");
  try
  {
    fn(*brick_);
    if (expects_reply)
    {
      protocol_errors_ = 0;
      timeouts_ = 0;
      last_reply_ = io_.now();
    }
    return true;
  }
  catch (const TransportError& e)
  {
    if (e.kind() == TransportError::Kind::TIMEOUT)
    {
      if (++timeouts_ >= nxt_.max_timeouts)
      {
        markLost(std::string(e.what()) + " (" + std::to_string(timeouts_) + " times in a row)");
        throw DriverFault(ResultCode::LINK_LOST, std::string("NXT link lost while ") + what + ": " + link_error_);
      }
      brick_->transport().flushInput();
      return false;
    }
    if (e.kind() != TransportError::Kind::FRAMING)
    {
      markLost(e.what());
      throw DriverFault(ResultCode::LINK_LOST, std::string("NXT link lost while ") + what + ": " + e.what());
    }
    protocol_error_ = e.what();
  }
  catch (const ProtocolError& e)
  {
    protocol_error_ = e.what();
  }
  if (brick_->connected())
    brick_->transport().flushInput();
  if (++protocol_errors_ >= nxt_.max_protocol_errors)
    throw DriverFault(ResultCode::HARDWARE_ERROR, std::to_string(protocol_errors_) +
                                                      " malformed NXT replies in a row while " + what + " on " +
                                                      brick_->describe() + "; last: " + protocol_error_);
  return false;
}

void NxtDriver::readBattery()
{
  uint16_t mv = 0;
  if (withBrick([&](NxtBrick& b) { mv = b.getBatteryLevel(); }, "reading the battery"))
  {
    std::lock_guard<std::mutex> dlock(data_mutex_);
    battery_v_ = mv / 1000.0;
    have_battery_ = true;
  }
  last_battery_ = io_.now();
}

void NxtDriver::readOdometry()
{
  std::array<int32_t, 3> counts{ { 0, 0, 0 } };
  if (!withBrick(
          [&](NxtBrick& b) {
            for (size_t i = 0; i < 3; ++i)
              counts[i] = b.getOutputState(nxt_.ports[i]).rotation_count;
          },
          "reading the motor tachos"))
    return;
  const double now = io_.now();
  Pose2D pose;
  {
    std::lock_guard<std::mutex> dlock(data_mutex_);
    twist_ = odometry_.update(counts, last_odom_ > -1e8 ? now - last_odom_ : 0.0);
    pose = odometry_.pose();
    last_odom_ = now;
  }
  std::lock_guard<std::mutex> lock(estimator_mutex_);
  estimator_.updateOdom(pose, now);
}

void NxtDriver::checkHardware()
{
  {
    std::lock_guard<std::mutex> lock(io_mutex_);
    if (!connected_)
      throw DriverFault(ResultCode::LINK_LOST, "NXT link " + brick_->describe() + " is down (" + link_error_ +
                                                   "); the driver reconnects by itself, retry the task");
  }
  if (io_.now() - last_battery_ >= nxt_.battery_period)
    readBattery();
  std::lock_guard<std::mutex> dlock(data_mutex_);
  if (have_battery_ && battery_v_ < nxt_.min_battery_v)
  {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "NXT battery at %.2f V, below ~nxt/min_battery_v %.2f V; replace or recharge "
                  "the batteries",
                  battery_v_, nxt_.min_battery_v);
    throw DriverFault(ResultCode::LOW_BATTERY, buf);
  }
}

void NxtDriver::refreshOdometry()
{
  readOdometry();
}

void NxtDriver::commandVelocity(const Twist2D& body)
{
  const std::array<double, 3> w = kinematics_.motorSpeeds(body);
  std::array<double, 3> p;
  double peak = 0.0;
  for (size_t i = 0; i < 3; ++i)
  {
    p[i] = 100.0 * (w[i] * 180.0 / M_PI) / nxt_.max_motor_speed_dps;
    peak = std::max(peak, std::fabs(p[i]));
  }
  const double scale = peak > 100.0 ? 100.0 / peak : 1.0;  // keep the direction when saturating
  withBrick(
      [&](NxtBrick& b) {
        for (size_t i = 0; i < 3; ++i)
        {
          nxt::OutputCommand c;
          c.port = nxt_.ports[i];
          c.power = static_cast<int8_t>(std::lround(p[i] * scale));
          c.mode = nxt::MODE_MOTOR_ON | nxt::MODE_BRAKE | (nxt_.regulated ? nxt::MODE_REGULATED : 0);
          c.regulation = nxt_.regulated ? nxt::REGULATION_MOTOR_SPEED : nxt::REGULATION_IDLE;
          c.run_state = nxt::RUN_STATE_RUNNING;
          b.setOutputState(c, false);  // no reply: keeps the control loop fast
        }
      },
      "commanding the motors", false);
}

void NxtDriver::stopMotion()
{
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (!connected_ || !brick_)
    return;
  try
  {
    for (uint8_t port : nxt_.ports)
    {
      nxt::OutputCommand c;
      c.port = port;
      c.power = 0;
      brick_->setOutputState(c, false);
    }
  }
  catch (const TransportError& e)
  {
    if (e.kind() != TransportError::Kind::TIMEOUT && e.kind() != TransportError::Kind::FRAMING)
      markLost(e.what());
  }
  catch (const std::exception&)
  {
  }
}

void NxtDriver::update()
{
  if (busy_)
    return;  // the running task does the I/O
  try
  {
    {
      std::lock_guard<std::mutex> lock(io_mutex_);
      if (!connected_)
      {
        tryConnect();
        return;
      }
    }
    const double now = io_.now();
    if (now - last_keepalive_ >= nxt_.keepalive_period)
    {
      withBrick([](NxtBrick& b) { b.keepAlive(); }, "sending KEEPALIVE");
      last_keepalive_ = now;
    }
    if (now - last_battery_ >= nxt_.battery_period)
      readBattery();
    if (now - last_odom_ >= nxt_.idle_odometry_period)
      readOdometry();
  }
  catch (const DriverFault&)
  {
    // Reported through health(); the next update() reconnects if needed.
  }
}

void NxtDriver::dwell(TaskContext& ctx, double duration, const std::string& doing)
{
  const double t0 = ctx.now();
  for (;;)
  {
    ctx.check(doing);
    checkHardware();
    readOdometry();  // also proves the link is alive
    const double elapsed = ctx.now() - t0;
    ctx.feedback(duration > 0 ? elapsed / duration : 1.0, doing);
    if (elapsed >= duration)
      return;
    ctx.sleep(std::min(settings_.motion.control_period * 2.0, std::max(0.0, duration - elapsed)));
  }
}

void NxtDriver::charge(TaskContext& ctx)
{
  const std::string doing = "charging " + ctx.task().target;
  if (ctx.task().target.empty())
    throw DriverFault(ResultCode::INVALID_GOAL, "charge needs a target worker");
  withBrick([&](NxtBrick& b) { b.playTone(nxt_.tone_hz, nxt_.tone_ms); }, "playing the charge tone");
  dwell(ctx, nxt_.charge_duration, doing);
  withBrick([&](NxtBrick& b) { b.playTone(nxt_.tone_hz * 2, nxt_.tone_ms); }, "playing the done tone");
}

void NxtDriver::changeTool(TaskContext& ctx)
{
  if (!nxt_.can_manipulate)
    RobotDriver::changeTool(ctx);
  dwell(ctx, nxt_.manipulate_duration, "changing tool to " + ctx.task().tool);
}

void NxtDriver::process(TaskContext& ctx)
{
  if (!nxt_.can_manipulate)
    RobotDriver::process(ctx);
  withBrick([&](NxtBrick& b) { b.playTone(nxt_.tone_hz, nxt_.tone_ms); }, "playing the process tone");
  dwell(ctx, nxt_.manipulate_duration, "processing " + ctx.task().toy + "/" + ctx.task().stage);
}

}  // namespace factory_drivers
