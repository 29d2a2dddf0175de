// The ROS-free parameter reader and the settings read through it (no roscore).
#include <gtest/gtest.h>

#include "factory_drivers/driver_settings.h"
#include "factory_drivers/params.h"

using namespace factory_drivers;

namespace
{
Params load(const std::string& yaml)
{
  return Params(YAML::Load(yaml), "~");
}

// The message of the DriverConfigError `fn` throws ("" if it throws none).
template <typename Fn>
std::string configError(Fn fn)
{
  try
  {
    fn();
  }
  catch (const DriverConfigError& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, ReadsValuesAndNotesEachDefault)
{
  const Params p = load("motion: {max_speed: 0.3, control_rate: 10}\nhardware: nxt\nuse_localisation: false");
  EXPECT_DOUBLE_EQ(p.getDouble("motion/max_speed", 0.2), 0.3);
  EXPECT_DOUBLE_EQ(p.getDouble("motion/control_rate", 20.0), 10.0);  // an integer is a number too
  EXPECT_EQ(p.getString("hardware", "mock"), "nxt");
  EXPECT_FALSE(p.getBool("use_localisation", true));
  EXPECT_EQ(p.defaultsUsed(), "");
  EXPECT_DOUBLE_EQ(p.getDouble("motion/max_accel", 0.4), 0.4);
  EXPECT_EQ(p.getInt("publish_rate", 10), 10);
  EXPECT_EQ(p.defaultsUsed(), "motion/max_accel=0.4, publish_rate=10");
}

TEST(Params, ScopedReadsShareTheDefaultsAndNameTheFullParameter)
{
  const Params root = load("nxt: {device: /dev/rfcomm1}");
  const Params nxt = root.scoped("nxt");
  EXPECT_EQ(nxt.getString("device", "/dev/rfcomm0"), "/dev/rfcomm1");
  EXPECT_TRUE(nxt.getBool("regulated", true));
  EXPECT_EQ(nxt.name("device"), "~nxt/device");
  EXPECT_EQ(root.defaultsUsed(), "nxt/regulated=true");
  // A backend without parameters reads every fallback.
  const Params mock = root.scoped("mock");
  EXPECT_DOUBLE_EQ(mock.getDouble("speed_factor", 1.0), 1.0);
  EXPECT_EQ(root.defaultsUsed(), "nxt/regulated=true, mock/speed_factor=1");
}

TEST(Params, WrongKindsNameTheParameterAndWhatWasFound)
{
  const Params p = load("nxt: {reply_timeout: soon, max_timeouts: 2.5, ports: [0, 1], regulated: maybe}");
  const Params nxt = p.scoped("nxt");
  EXPECT_EQ(configError([&] { nxt.getDouble("reply_timeout", 0.3); }),
            "~nxt/reply_timeout must be a number, found soon");
  EXPECT_EQ(configError([&] { nxt.getInt("max_timeouts", 2); }), "~nxt/max_timeouts must be an integer, found 2.5");
  EXPECT_EQ(configError([&] { nxt.getBool("regulated", true); }), "~nxt/regulated must be true or false, found maybe");
  EXPECT_EQ(configError([&] {
              nxt.getDoubles("ports", { 0, 1, 2 }, 3);
            }),
            "~nxt/ports must be a list of 3 numbers, found 2");
  EXPECT_EQ(configError([&] { p.getDouble("nxt", 1.0); }), "~nxt must be a number, found {reply_timeout: soon, "
                                                           "max_timeouts: 2.5, ports: [0, 1], regulated: maybe}");
}

TEST(Params, ReadingAMissingKeyLeavesTheTreeAlone)
{
  const YAML::Node tree = YAML::Load("motion: {max_speed: 0.3}");
  const Params p(tree);
  EXPECT_FALSE(p.has("motion/kp_xy"));
  p.getDouble("motion/kp_xy", 1.5);
  p.scoped("youbot").getDouble("odom_timeout", 1.0);
  EXPECT_EQ(YAML::Dump(tree), "motion: {max_speed: 0.3}");
}

TEST(DriverSettings, ReadsTheCommonSettings)
{
  Params p = load("team: team2\nmotion: {control_rate: 10}\ntimeouts: {move: 12}\ninitial_pose: [0.25, 0.75, 1.5]");
  const DriverSettings s = readDriverSettings(p, "w1");
  EXPECT_EQ(s.robot, "w1");
  EXPECT_EQ(s.team, "team2");
  EXPECT_DOUBLE_EQ(s.motion.control_period, 0.1);
  EXPECT_DOUBLE_EQ(s.timeouts.move, 12.0);
  EXPECT_DOUBLE_EQ(s.timeouts.charge, 20.0);
  ASSERT_TRUE(s.has_initial_pose);
  EXPECT_DOUBLE_EQ(s.initial_pose.y, 0.75);
  EXPECT_DOUBLE_EQ(s.initial_pose.yaw, 1.5);
  Params bad = load("initial_pose: [0.25, 0.75]");
  EXPECT_EQ(configError([&] { readDriverSettings(bad, "w1"); }), "~initial_pose must be a list of 3 numbers, found 2");
}

TEST(DriverSettings, ReadsWorkspacesAndRejectsBadOnes)
{
  const auto ws = readWorkspaces(load("workspaces: {team1: {cell_size: 0.4, origin: [3, 0, 0.5], size: [5, 3]}}"));
  ASSERT_EQ(ws.count("team1"), 1u);
  const factory_geometry::WorkspaceGeometry& w = ws.at("team1");
  EXPECT_DOUBLE_EQ(w.cell_size, 0.4);
  EXPECT_DOUBLE_EQ(w.origin_x, 3.0);
  EXPECT_DOUBLE_EQ(w.origin_yaw, 0.5);
  EXPECT_EQ(w.width, 5);
  EXPECT_EQ(w.height, 3);
  EXPECT_TRUE(readWorkspaces(load("{}")).empty());
  EXPECT_EQ(configError([] { readWorkspaces(load("workspaces: {team1: {cell_size: 0}}")); }),
            "~workspaces/team1/cell_size must be > 0 m");
  EXPECT_EQ(configError([] { readWorkspaces(load("workspaces: {team1: {origin: [1, 2]}}")); }),
            "~workspaces/team1/origin must be [x, y, yaw] in metres and radians, found 2 values");
  EXPECT_EQ(configError([] { readWorkspaces(load("workspaces: {team1: {cells: 3}}")); }),
            "~workspaces/team1: unknown key 'cells'; keys are cell_size, origin, size");
  EXPECT_EQ(configError([] { readWorkspaces(load("workspaces: [team1]")); }),
            "~workspaces must map team names to {cell_size: m, origin: [x, y, yaw], size: [W, H]}");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
