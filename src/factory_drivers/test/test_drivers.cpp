// RobotDriver backends without ROS: NxtDriver against an in-process brick
// that decodes the real telegrams, YoubotDriver against a fake topic layer,
// MockDriver; all on a simulated clock, so the tests are fast and exact.
#include <cmath>
#include <deque>
#include <gtest/gtest.h>

#include "factory_drivers/driver_factory.h"

using namespace factory_drivers;
using namespace factory_drivers::nxt;
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;
using factory_geometry::WorkspaceGeometry;

namespace
{
struct SimClock
{
  double t = 1000.0;
};

// Speaks NXT direct commands; motors follow power * max_dps, no inertia.
class FakeBrick : public Transport
{
public:
  explicit FakeBrick(SimClock& clock) : clock_(clock) {}
  void open() override
  {
    if (!present)
      throw TransportError(TransportError::Kind::NOT_FOUND, "cannot open NXT device fake: no such file");
    open_ = true;
    last_ = clock_.t;
  }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  std::string describe() const override { return "serial fake"; }
  void flushInput() override { replies_.clear(); }

  void send(const Bytes& t) override
  {
    if (!open_)
      throw TransportError(TransportError::Kind::CLOSED, "fake not open");
    if (hang_up)
    {
      open_ = false;
      throw TransportError(TransportError::Kind::CLOSED, "NXT link fake lost: end of file");
    }
    simulate();
    const bool reply = t[0] == DIRECT_REPLY;
    Bytes r{ REPLY, t[1], STATUS_SUCCESS };
    switch (t[1])
    {
      case SET_OUTPUT_STATE:
        if (t[2] == PORT_ALL)
          power_[0] = power_[1] = power_[2] = static_cast<int8_t>(t[3]);
        else
          power_[t[2]] = static_cast<int8_t>(t[3]);
        break;
      case GET_OUTPUT_STATE: {
        r.push_back(t[2]);
        r.push_back(static_cast<uint8_t>(power_[t[2]]));
        r.insert(r.end(), { 0x07, 0x01, 0x00, 0x20 });
        putU32(r, 0);
        const int32_t pos = static_cast<int32_t>(std::lround(pos_[t[2]]));
        putU32(r, static_cast<uint32_t>(pos));
        putU32(r, static_cast<uint32_t>(pos));
        putU32(r, static_cast<uint32_t>(pos));
        break;
      }
      case GET_BATTERY_LEVEL: putU16(r, battery_mv); break;
      case KEEP_ALIVE: putU32(r, 600000); break;
      case PLAY_TONE: ++tones; break;
      case RESET_MOTOR_POSITION: break;
      default: r[2] = STATUS_UNKNOWN_OPCODE;
    }
    if (reply)
      replies_.push_back(r);
  }

  Bytes receive(double timeout_s) override
  {
    if (!open_)
      throw TransportError(TransportError::Kind::CLOSED, "fake not open");
    if (replies_.empty())
    {
      clock_.t += timeout_s;
      throw TransportError(TransportError::Kind::TIMEOUT, "no reply from NXT on fake in time");
    }
    Bytes r = replies_.front();
    replies_.pop_front();
    if (garbage)
      return { 0x55, 0xAA, 0x13, 0x37 };
    if (truncate && r.size() > 5)
      r.resize(5);
    return r;
  }

  void simulate()
  {
    const double dt = clock_.t - last_;
    last_ = clock_.t;
    if (stall)
      return;
    for (int i = 0; i < 3; ++i)
      pos_[i] += power_[i] / 100.0 * 800.0 * slow * dt;
  }

  bool present = true, hang_up = false, stall = false, garbage = false, truncate = false;
  double slow = 1.0;
  uint16_t battery_mv = 8200;
  int tones = 0;

private:
  SimClock& clock_;
  bool open_ = false;
  double last_ = 0.0;
  int8_t power_[3] = { 0, 0, 0 };
  double pos_[3] = { 0, 0, 0 };
  std::deque<Bytes> replies_;
};

DriverIo simIo(SimClock& clock)
{
  DriverIo io;
  io.now = [&clock] { return clock.t; };
  io.sleep = [&clock](double dt) { clock.t += dt; };
  io.workspace = [](const std::string& team, WorkspaceGeometry& ws) {
    if (team != "team1")
      return false;
    ws = WorkspaceGeometry();
    ws.cell_size = 0.5;
    ws.width = 5;
    ws.height = 3;
    return true;
  };
  return io;
}

DriverSettings driverSettings()
{
  DriverSettings s;
  s.robot = "c1";
  s.team = "team1";
  s.has_initial_pose = true;
  s.initial_pose = { 0.25, 0.25, 0.0 };  // centre of (1,1)
  return s;
}

Task moveTask(int x, int y, double timeout = 0.0)
{
  Task t;
  t.kind = Task::Kind::MOVE;
  t.cell.x = x;
  t.cell.y = y;
  t.timeout_s = timeout;
  return t;
}

struct NxtFixture : public ::testing::Test
{
  void SetUp() override
  {
    NxtSettings s;
    s.device = "fake";
    driver.reset(new NxtDriver(s, [this](const std::string&) {
      std::unique_ptr<Transport> t(new FakeBrick(clock));
      brick = static_cast<FakeBrick*>(t.get());
      return t;
    }));
    driver->initialize(driverSettings(), simIo(clock));
  }
  TaskResult run(const Task& t) { return driver->execute(t, nullptr, nullptr); }

  SimClock clock;
  FakeBrick* brick = nullptr;
  std::unique_ptr<NxtDriver> driver;
};
}  // namespace

TEST_F(NxtFixture, MovesToCellCentre)
{
  ASSERT_TRUE(driver->connected());
  const TaskResult r = run(moveTask(3, 2));
  ASSERT_TRUE(r.success()) << r.reason;
  Pose2D p;
  ASSERT_TRUE(driver->pose(p));
  EXPECT_NEAR(p.x, 1.25, 0.03);
  EXPECT_NEAR(p.y, 0.75, 0.03);
  BatteryReading battery;
  ASSERT_TRUE(driver->battery(battery));
  EXPECT_NEAR(battery.voltage, 8.2, 1e-9);
  EXPECT_FALSE(battery.low);  // above the default nxt/min_battery_v 6.5 V
  EXPECT_TRUE(battery.present);
  EXPECT_TRUE(driver->health().ok()) << driver->health().reason;
}

// A restarted executor re-issues the move in flight (docs/reliability.md): when the robot got there
// before the restart, the move to the cell it stands on must succeed at once.
TEST_F(NxtFixture, AMoveToTheCellItStandsOnSucceeds)
{
  ASSERT_TRUE(run(moveTask(3, 2)).success());
  const double before = clock.t;
  const TaskResult again = run(moveTask(3, 2));
  EXPECT_TRUE(again.success()) << again.reason;
  EXPECT_LT(clock.t - before, 1.0) << "it drove about instead of succeeding where it is";
}

TEST_F(NxtFixture, StallAborts)
{
  brick->stall = true;
  const TaskResult r = run(moveTask(3, 2));
  EXPECT_EQ(r.code, ResultCode::STALLED) << r.reason;
  EXPECT_NE(r.reason.find("no progress"), std::string::npos) << r.reason;
}

TEST_F(NxtFixture, SlowTimesOut)
{
  brick->slow = 0.05;
  const TaskResult r = run(moveTask(5, 3, 4.0));
  EXPECT_EQ(r.code, ResultCode::TIMEOUT) << r.reason;
  EXPECT_NE(r.reason.find("4.0 s"), std::string::npos) << r.reason;
}

TEST_F(NxtFixture, LowBatteryAborts)
{
  brick->battery_mv = 6000;
  clock.t += 5.0;
  const TaskResult r = run(moveTask(2, 1));
  EXPECT_EQ(r.code, ResultCode::LOW_BATTERY) << r.reason;
  EXPECT_NE(r.reason.find("6.00 V"), std::string::npos) << r.reason;
}

TEST_F(NxtFixture, GarbageAborts)
{
  brick->garbage = true;
  const TaskResult r = run(moveTask(2, 1));
  EXPECT_EQ(r.code, ResultCode::HARDWARE_ERROR) << r.reason;
  EXPECT_NE(r.reason.find("malformed"), std::string::npos) << r.reason;
}

TEST_F(NxtFixture, TruncatedAborts)
{
  brick->truncate = true;
  const TaskResult r = run(moveTask(2, 1));
  EXPECT_EQ(r.code, ResultCode::HARDWARE_ERROR) << r.reason;
  EXPECT_NE(r.reason.find("expected 25"), std::string::npos) << r.reason;
}

TEST_F(NxtFixture, LinkDropAbortsThenReconnects)
{
  brick->hang_up = true;
  TaskResult r = run(moveTask(2, 1));
  EXPECT_EQ(r.code, ResultCode::LINK_LOST) << r.reason;
  EXPECT_FALSE(driver->connected());
  EXPECT_EQ(driver->health().code, ResultCode::LINK_LOST);
  EXPECT_NE(driver->health().reason.find("link lost"), std::string::npos);
  brick->hang_up = false;
  clock.t += 2.0;
  driver->update();
  EXPECT_TRUE(driver->connected());
  EXPECT_EQ(driver->connections(), 2);
  r = run(moveTask(2, 1));
  EXPECT_TRUE(r.success()) << r.reason;
}

TEST_F(NxtFixture, PreemptionStops)
{
  const double t0 = clock.t;
  const TaskResult r = driver->execute(moveTask(5, 3), nullptr, [&] { return clock.t - t0 > 1.0; });
  EXPECT_EQ(r.code, ResultCode::PREEMPTED) << r.reason;
}

TEST_F(NxtFixture, InvalidGoals)
{
  Task t = moveTask(9, 1);
  EXPECT_EQ(run(t).code, ResultCode::INVALID_GOAL);
  t = moveTask(1, 1);
  t.team = "team7";
  const TaskResult r = run(t);
  EXPECT_EQ(r.code, ResultCode::INVALID_GOAL);
  EXPECT_NE(r.reason.find("~workspaces/team7"), std::string::npos) << r.reason;
  t.kind = Task::Kind::CHANGE_TOOL;
  t.tool = "cut";
  EXPECT_EQ(run(t).code, ResultCode::INVALID_GOAL);
}

TEST_F(NxtFixture, ChargesWithTone)
{
  Task t;
  t.kind = Task::Kind::CHARGE;
  t.target = "w1";
  const TaskResult r = run(t);
  EXPECT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(brick->tones, 2);
}

TEST(NxtDriver, MissingDeviceThenAppears)
{
  SimClock clock;
  bool present = false;
  NxtSettings s;
  s.device = "fake";
  NxtDriver driver(s, [&](const std::string&) {
    FakeBrick* b = new FakeBrick(clock);
    b->present = present;
    return std::unique_ptr<Transport>(b);
  });
  driver.initialize(driverSettings(), simIo(clock));
  EXPECT_FALSE(driver.connected());
  const TaskResult r = driver.execute(moveTask(2, 1), nullptr, nullptr);
  EXPECT_EQ(r.code, ResultCode::LINK_LOST);
  EXPECT_NE(r.reason.find("cannot open NXT device fake"), std::string::npos) << r.reason;
}

TEST(NxtDriver, RejectsBadConfig)
{
  NxtSettings s;
  s.ports = { { 0, 0, 2 } };
  EXPECT_THROW(NxtDriver{ s }, DriverConfigError);
  s = NxtSettings();
  s.kinematics.base_radius = -1;
  EXPECT_THROW(NxtDriver{ s }, std::invalid_argument);
}

// ---------------------------------------------------------------- youBot
namespace
{
class FakeYoubot : public YoubotIo
{
public:
  explicit FakeYoubot(SimClock& c) : clock_(c) {}
  void sendBaseVelocity(const Twist2D& b) override
  {
    step();
    cmd_ = b;
  }
  void sendArmPositions(const std::vector<std::string>& j, const std::vector<double>& v) override
  {
    for (size_t i = 0; i < j.size(); ++i)
      if (!arm_stuck)
        q_[j[i]] = v[i];
    ++arm_commands;
  }
  void sendGripperPositions(const std::vector<std::string>& j, const std::vector<double>& v) override
  {
    for (size_t i = 0; i < j.size(); ++i)
      q_[j[i]] = v[i];
  }
  bool latestOdom(StampedPose& o) override
  {
    step();
    o.pose = odom_;
    o.stamp = link_drop ? clock_.t - 5.0 : clock_.t;
    return true;
  }
  bool latestJoints(std::map<std::string, double>& q, double& stamp) override
  {
    q = q_;
    stamp = clock_.t;
    return true;
  }
  bool lastMalformed(std::string& reason, double& stamp) override
  {
    reason = malformed;
    stamp = clock_.t;
    return !malformed.empty();
  }
  void step()
  {
    const double dt = clock_.t - last_;
    last_ = clock_.t;
    if (stall)
      return;
    const double c = std::cos(odom_.yaw), s = std::sin(odom_.yaw);
    odom_.x += (c * cmd_.vx - s * cmd_.vy) * dt;
    odom_.y += (s * cmd_.vx + c * cmd_.vy) * dt;
    odom_.yaw += cmd_.wz * dt;
  }
  bool stall = false, link_drop = false, arm_stuck = false;
  std::string malformed;
  int arm_commands = 0;

private:
  SimClock& clock_;
  double last_ = 1000.0;
  Twist2D cmd_;
  Pose2D odom_;
  std::map<std::string, double> q_;
};

struct YoubotFixture : public ::testing::Test
{
  YoubotFixture() : io(clock)
  {
    BackendSettings b;
    b.youbot.primitives["change_tool"] = { { { 0, 1, -1, 0.5, 0 }, { 0.0, 0.0 }, 0.2 },
                                           { { 2.9, 1.1, -2.5, 1.7, 2.9 }, { 0.011, 0.011 }, 0.0 } };
    b.youbot.primitives["process/cut"] = { { { 1, 1, -1, 1, 1 }, {}, 0.5 } };
    b.youbot_io = &io;
    driver = makeDriver("youbot", b);
    DriverSettings s = driverSettings();
    s.robot = "w1";
    driver->initialize(s, simIo(clock));
  }
  SimClock clock;
  FakeYoubot io;
  std::unique_ptr<RobotDriver> driver;
};
}  // namespace

TEST_F(YoubotFixture, MovesAndRunsPrimitives)
{
  TaskResult r = driver->execute(moveTask(4, 3), nullptr, nullptr);
  ASSERT_TRUE(r.success()) << r.reason;
  Pose2D p;
  driver->pose(p);
  EXPECT_NEAR(p.x, 1.75, 0.03);
  EXPECT_NEAR(p.y, 1.25, 0.03);
  Task t;
  t.kind = Task::Kind::CHANGE_TOOL;
  t.tool = "cut";
  r = driver->execute(t, nullptr, nullptr);
  EXPECT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(io.arm_commands, 2);
  t.kind = Task::Kind::PROCESS;
  t.stage = "cut";
  EXPECT_TRUE(driver->execute(t, nullptr, nullptr).success());
  t.stage = "paint";  // no primitive process/paint nor process
  EXPECT_EQ(driver->execute(t, nullptr, nullptr).code, ResultCode::INVALID_GOAL);
}

TEST_F(YoubotFixture, AMoveToTheCellItStandsOnSucceeds)
{
  ASSERT_TRUE(driver->execute(moveTask(4, 3), nullptr, nullptr).success());
  const TaskResult again = driver->execute(moveTask(4, 3), nullptr, nullptr);
  EXPECT_TRUE(again.success()) << again.reason;
  Pose2D p;
  driver->pose(p);
  EXPECT_NEAR(p.x, 1.75, 0.03);
  EXPECT_NEAR(p.y, 1.25, 0.03);
}

TEST_F(YoubotFixture, Faults)
{
  io.stall = true;
  EXPECT_EQ(driver->execute(moveTask(4, 3), nullptr, nullptr).code, ResultCode::STALLED);
  io.stall = false;
  io.link_drop = true;
  TaskResult r = driver->execute(moveTask(4, 3), nullptr, nullptr);
  EXPECT_EQ(r.code, ResultCode::LINK_LOST);
  EXPECT_NE(r.reason.find("no odom"), std::string::npos) << r.reason;
  io.link_drop = false;
  io.malformed = "joint_states has 7 names but 3 positions (truncated message)";
  r = driver->execute(moveTask(4, 3), nullptr, nullptr);
  EXPECT_EQ(r.code, ResultCode::HARDWARE_ERROR);
  EXPECT_NE(r.reason.find("truncated"), std::string::npos) << r.reason;
  io.malformed.clear();
  io.arm_stuck = true;
  Task t;
  t.kind = Task::Kind::CHANGE_TOOL;
  t.tool = "carve";
  r = driver->execute(t, nullptr, nullptr);
  EXPECT_EQ(r.code, ResultCode::STALLED);
  EXPECT_NE(r.reason.find("arm_joint"), std::string::npos) << r.reason;
}

TEST(YoubotValidation, Messages)
{
  EXPECT_TRUE(validateOdometry(1, 2, 0.3).empty());
  EXPECT_FALSE(validateOdometry(NAN, 2, 0.3).empty());
  EXPECT_TRUE(validateJointState({ "a", "b" }, 2).empty());
  EXPECT_NE(validateJointState({ "a", "b" }, 1).find("2 names but 1"), std::string::npos);
}

// ------------------------------------------------------------------ mock
TEST(MockDriver, MovesAndFails)
{
  SimClock clock;
  BackendSettings b;
  auto d = makeDriver("mock", b);
  d->initialize(driverSettings(), simIo(clock));
  EXPECT_TRUE(d->execute(moveTask(5, 3), nullptr, nullptr).success());
  Task t;
  t.kind = Task::Kind::PROCESS;
  EXPECT_TRUE(d->execute(t, nullptr, nullptr).success());
  b.mock.speed_factor = 0.0;
  auto stuck = makeDriver("mock", b);
  stuck->initialize(driverSettings(), simIo(clock));
  EXPECT_EQ(stuck->execute(moveTask(5, 3), nullptr, nullptr).code, ResultCode::STALLED);
}

TEST(MockDriver, AMoveToTheCellItStandsOnSucceeds)
{
  SimClock clock;
  BackendSettings b;
  auto d = makeDriver("mock", b);
  d->initialize(driverSettings(), simIo(clock));
  ASSERT_TRUE(d->execute(moveTask(5, 3), nullptr, nullptr).success());
  const TaskResult again = d->execute(moveTask(5, 3), nullptr, nullptr);
  EXPECT_TRUE(again.success()) << again.reason;
}

TEST(MockDriver, ParksOnItsOwnSpotOfThePitStop)
{
  SimClock clock;
  BackendSettings b;
  DriverSettings s = driverSettings();
  s.pit_stop_slot = { 0.11, -0.11 };  // [m]
  DriverIo io = simIo(clock);
  io.pit_stop = [](const std::string& team, factory_geometry::Cell& c) {
    c = factory_geometry::Cell{ 1, 1 };
    return team == "team1";
  };
  auto d = makeDriver("mock", b);
  d->initialize(s, io);
  ASSERT_TRUE(d->execute(moveTask(2, 1), nullptr, nullptr).success());
  Pose2D p;
  ASSERT_TRUE(d->pose(p));
  EXPECT_NEAR(p.x, 0.75, 0.03);  // any other cell: its centre
  EXPECT_NEAR(p.y, 0.25, 0.03);
  ASSERT_TRUE(d->execute(moveTask(1, 1), nullptr, nullptr).success());
  ASSERT_TRUE(d->pose(p));
  EXPECT_NEAR(p.x, 0.25 + 0.11, 0.03);
  EXPECT_NEAR(p.y, 0.25 - 0.11, 0.03);
  s.pit_stop_slot = { 0.3, 0.0 };  // outside a 0.5 m cell
  auto far = makeDriver("mock", b);
  far->initialize(s, io);
  const TaskResult r = far->execute(moveTask(1, 1), nullptr, nullptr);
  EXPECT_EQ(r.code, ResultCode::INVALID_GOAL);
  EXPECT_NE(r.reason.find("~pit_stop_slot"), std::string::npos) << r.reason;
}

TEST(MockDriver, ALateCameraFixDoesNotCarryTheRobotPastItsCell)
{
  // The robot truly starts 0.1 m left of its initial pose; the camera sees where it truly is,
  // 0.8 s late (a loaded 2-core box: render, detection, tf). Within 2 s of odometry kept.
  SimClock clock;
  BackendSettings b;
  DriverSettings s = driverSettings();
  DriverIo io = simIo(clock);
  std::shared_ptr<RobotDriver> d;
  std::deque<StampedPose> seen;  // the truth as the camera took it, oldest first
  const double latency = 0.8;    // [s]
  auto truth = [&d] {
    Pose2D odom;
    Twist2D twist;
    d->odometry(odom, twist);
    return factory_geometry::compose({ 0.15, 0.25, 0.0 }, odom);
  };
  io.localisation = [&](StampedPose& out) {
    seen.push_back({ truth(), clock.t });
    while (seen.size() > 1 && seen[1].stamp <= clock.t - latency)
      seen.pop_front();
    if (seen.front().stamp > clock.t - latency)
      return false;  // nothing old enough yet: the first frame is still on its way
    out = seen.front();
    return true;
  };
  d = makeDriver("mock", b);
  d->initialize(s, io);
  for (const auto& cell : { std::make_pair(3, 1), std::make_pair(3, 3), std::make_pair(1, 2) })
  {
    ASSERT_TRUE(d->execute(moveTask(cell.first, cell.second), nullptr, nullptr).success());
    const Pose2D t = truth();
    EXPECT_NEAR(t.x, 0.5 * (cell.first - 0.5), 0.04) << "cell (" << cell.first << "," << cell.second << ")";
    EXPECT_NEAR(t.y, 0.5 * (cell.second - 0.5), 0.04) << "cell (" << cell.first << "," << cell.second << ")";
  }
}

TEST(DriverSettings, PitStopSlotIsRead)
{
  Params p(YAML::Load("{pit_stop_slot: [0.11, 0.0]}"));
  EXPECT_DOUBLE_EQ(readDriverSettings(p, "w1").pit_stop_slot.x, 0.11);
  Params bad(YAML::Load("{pit_stop_slot: [1.5, 0.0]}"));
  EXPECT_THROW(readDriverSettings(bad, "w1"), DriverConfigError);
}

TEST(DriverFactory, RejectsUnknownHardware)
{
  try
  {
    makeDriver("roomba", BackendSettings());
    FAIL();
  }
  catch (const DriverConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("mock, youbot, nxt"), std::string::npos);
  }
  EXPECT_THROW(makeDriver("youbot", BackendSettings()), DriverConfigError);
}

// ---------------------------------------------------------- backend parameters
// Each backend reads its own ~<backend>/… in onInitialize, and only that.
TEST(BackendParams, NxtReadsItsOwnSettingsAndJudgesItsBatteryByThem)
{
  SimClock clock;
  std::string opened;
  NxtDriver driver(NxtSettings(), [&](const std::string& device) {
    opened = device;
    return std::unique_ptr<Transport>(new FakeBrick(clock));
  });
  const Params params(YAML::Load("nxt: {device: /dev/rfcomm7, min_battery_v: 8.5, battery_empty_v: 7.0}\n"
                                 "mock: {link_down: true}\nyoubot: {odom_timeout: 3.0}"));
  driver.initialize(driverSettings(), simIo(clock), params);
  EXPECT_EQ(opened, "/dev/rfcomm7");
  BatteryReading battery;
  ASSERT_TRUE(driver.battery(battery));
  EXPECT_NEAR(battery.voltage, 8.2, 1e-9);
  EXPECT_TRUE(battery.low);                    // 8.2 V is below ~nxt/min_battery_v 8.5 V
  EXPECT_NEAR(battery.percentage, 0.6, 1e-9);  // (8.2 - 7.0) / (9.0 - 7.0)
  EXPECT_EQ(driver.execute(moveTask(3, 2), nullptr, nullptr).code, ResultCode::LOW_BATTERY);
  const std::string defaults = params.defaultsUsed();
  EXPECT_NE(defaults.find("nxt/reply_timeout=0.3"), std::string::npos) << defaults;
  EXPECT_EQ(defaults.find("mock/"), std::string::npos) << defaults;
  EXPECT_EQ(defaults.find("youbot/"), std::string::npos) << defaults;
}

TEST(BackendParams, NxtRejectsBadSettingsByName)
{
  SimClock clock;
  NxtDriver driver(NxtSettings(), [&](const std::string&) { return std::unique_ptr<Transport>(new FakeBrick(clock)); });
  try
  {
    driver.initialize(driverSettings(), simIo(clock), Params(YAML::Load("nxt: {battery_full_v: 5.0}")));
    FAIL() << "battery_full_v below battery_empty_v accepted";
  }
  catch (const DriverConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("nxt/battery_full_v"), std::string::npos) << e.what();
  }
}

TEST(BackendParams, MockReadsItsFaultsFromItsOwnNamespace)
{
  SimClock clock;
  auto d = makeDriver("mock", BackendSettings());
  const Params params(YAML::Load("mock: {link_down: true}\nnxt: {min_battery_v: 99}"));
  d->initialize(driverSettings(), simIo(clock), params);
  EXPECT_EQ(d->execute(moveTask(2, 1), nullptr, nullptr).code, ResultCode::LINK_LOST);
  BatteryReading battery;
  EXPECT_FALSE(d->battery(battery));  // the mock measures no battery
  const std::string defaults = params.defaultsUsed();
  EXPECT_NE(defaults.find("mock/speed_factor=1"), std::string::npos) << defaults;
  EXPECT_EQ(defaults.find("nxt/"), std::string::npos) << defaults;
}

TEST(BackendParams, YoubotReadsItsPrimitives)
{
  SimClock clock;
  FakeYoubot io(clock);
  BackendSettings b;
  b.youbot_io = &io;
  auto d = makeDriver("youbot", b);
  const Params params(YAML::Load("youbot:\n  primitives:\n    change_tool:\n      default:\n"
                                 "        - {arm: [0, 1, -1, 0.5, 0], gripper: [0.0, 0.0], dwell: 0.2}\n"
                                 "mock: {link_down: true}"));
  DriverSettings s = driverSettings();
  s.robot = "w1";
  d->initialize(s, simIo(clock), params);
  Task t;
  t.kind = Task::Kind::CHANGE_TOOL;
  t.tool = "cut";
  const TaskResult r = d->execute(t, nullptr, nullptr);
  EXPECT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(io.arm_commands, 1);
  EXPECT_TRUE(params.warnings().empty());
  EXPECT_EQ(params.defaultsUsed().find("mock/"), std::string::npos) << params.defaultsUsed();

  auto bare = makeDriver("youbot", b);
  const Params none;
  bare->initialize(s, simIo(clock), none);
  ASSERT_EQ(none.warnings().size(), 1u);
  EXPECT_EQ(none.warnings()[0], "~youbot/primitives not set: change_tool and process will be rejected");
}

TEST(BackendParams, YoubotRejectsABadPrimitiveByName)
{
  SimClock clock;
  FakeYoubot io(clock);
  BackendSettings b;
  b.youbot_io = &io;
  auto d = makeDriver("youbot", b);
  try
  {
    d->initialize(driverSettings(), simIo(clock),
                  Params(YAML::Load("youbot: {primitives: {process: {cut: [{arm: [1, 2], hand: 3}]}}}")));
    FAIL() << "a waypoint with an unknown key was accepted";
  }
  catch (const DriverConfigError& e)
  {
    EXPECT_STREQ(e.what(), "~youbot/primitives/process/cut[0]: unknown key 'hand'; keys are arm, gripper, dwell");
  }
}

TEST(PoseEstimator, ChainsOdometryToTheInitialPoseAndThenToAFix)
{
  PoseEstimator e;
  Pose2D p;
  EXPECT_FALSE(e.estimate(p));
  e.setInitialPose({ 1.0, 2.0, 0.0 });
  e.updateOdom({ 0.0, 0.0, 0.0 }, 0.0);
  e.updateOdom({ 0.5, 0.0, 0.0 }, 1.0);
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 1.5, 1e-9);
  EXPECT_TRUE(e.updateLocalisation({ 3.0, 3.0, 0.0 }, 1.0));
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 3.0, 1e-9);
  e.updateOdom({ 1.0, 0.0, 0.0 }, 2.0);
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 3.5, 1e-9);
  EXPECT_NEAR(p.y, 3.0, 1e-9);
}

TEST(PoseEstimator, WithoutOdometryTheLastFixIsThePose)
{
  PoseEstimator e;
  EXPECT_TRUE(e.updateLocalisation({ 2.0, 1.0, 0.5 }, 3.0));
  Pose2D p;
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 2.0, 1e-9);
  EXPECT_NEAR(p.yaw, 0.5, 1e-9);
}

TEST(PoseEstimator, ARepeatedOldFixDoesNotPullTheRobotBack)
{
  PoseEstimator e;
  e.updateOdom({ 0.0, 0.0, 0.0 }, 0.0);
  e.updateLocalisation({ 2.0, 1.0, 0.0 }, 0.0);
  // The tag is hidden: the last tf (stamp 0) is handed in again while the robot drives on.
  for (int i = 1; i <= 10; ++i)
  {
    e.updateOdom({ 0.05 * i, 0.0, 0.0 }, 0.1 * i);
    EXPECT_FALSE(e.updateLocalisation({ 2.0, 1.0, 0.0 }, 0.0));
  }
  Pose2D p;
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 2.5, 1e-9);  // odometry chained to the last fix, not stuck at it
}

TEST(PoseEstimator, ALateFixIsMatchedWithTheOdometryOfItsStamp)
{
  // Driving along x at 0.2 m/s; odometry reads 10 % short (wheel slip). A camera frame taken
  // at t = 1.0 s, when the robot was at x = 1.2 in the map, arrives 0.8 s late.
  PoseEstimator e;
  e.setInitialPose({ 1.0, 0.0, 0.0 });
  for (int i = 0; i <= 18; ++i)
    e.updateOdom({ 0.9 * 0.2 * 0.1 * i, 0.0, 0.0 }, 0.1 * i);
  EXPECT_TRUE(e.updateLocalisation({ 1.2, 0.0, 0.0 }, 1.0));
  Pose2D p;
  ASSERT_TRUE(e.estimate(p));
  // At t = 1.8 s: the fix plus the odometry driven since (0.8 s at 0.18 m/s), not the fix
  // itself (1.2, 0.16 m behind) and not the odometry of arrival (what anchoring at t = 1.8 gave).
  EXPECT_NEAR(p.x, 1.2 + 0.8 * 0.18, 1e-9);
  // Between two odometry readings: interpolated (t = 1.05 s: odometry 0.189).
  EXPECT_TRUE(e.updateLocalisation({ 1.25, 0.1, 0.0 }, 1.05));
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 1.25 + (0.324 - 0.189), 1e-9);
  EXPECT_NEAR(p.y, 0.1, 1e-9);
}

TEST(PoseEstimator, AFixOlderThanTheOdometryKeptIsDropped)
{
  PoseEstimator e(0.5);
  e.updateOdom({ 0.0, 0.0, 0.0 }, 0.0);
  EXPECT_TRUE(e.updateLocalisation({ 1.0, 0.0, 0.0 }, 0.0));
  for (int i = 1; i <= 20; ++i)
    e.updateOdom({ 0.02 * i, 0.0, 0.0 }, 0.1 * i);
  // Stamped t = 1.0 s, 1 s before the newest odometry, with 0.5 s kept: where was the robot then?
  EXPECT_FALSE(e.updateLocalisation({ 5.0, 0.0, 0.0 }, 1.0));
  Pose2D p;
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 1.4, 1e-9);
  EXPECT_TRUE(e.updateLocalisation({ 1.38, 0.0, 0.0 }, 1.9));  // inside the window
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 1.38 + 0.02, 1e-9);
}

TEST(PoseEstimator, TheYawOfAFixRotatesTheOdometryDrivenSince)
{
  PoseEstimator e;
  e.updateOdom({ 0.0, 0.0, 0.0 }, 0.0);
  e.updateOdom({ 0.1, 0.0, 0.0 }, 1.0);
  // At t = 0 the robot stood at (2, 2) facing +y: its 0.1 m forward since went along +y.
  EXPECT_TRUE(e.updateLocalisation({ 2.0, 2.0, M_PI / 2 }, 0.0));
  Pose2D p;
  ASSERT_TRUE(e.estimate(p));
  EXPECT_NEAR(p.x, 2.0, 1e-9);
  EXPECT_NEAR(p.y, 2.1, 1e-9);
  EXPECT_NEAR(p.yaw, M_PI / 2, 1e-9);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
