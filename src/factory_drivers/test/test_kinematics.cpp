// Three-omniwheel kinematics and odometry (the workspace geometry is tested in factory_geometry).
#include <cmath>
#include <gtest/gtest.h>

#include "factory_drivers/omni_kinematics.h"

using namespace factory_drivers;
using factory_geometry::Pose2D;
using factory_geometry::Twist2D;

TEST(OmniKinematics, RoundTrip)
{
  OmniSettings s;
  s.motor_signs = { { 1, -1, 1 } };
  s.gear_ratio = 2.0;
  OmniKinematics k(s);
  for (const Twist2D& t :
       { Twist2D{ 0.1, 0.0, 0.0 }, Twist2D{ 0.0, -0.2, 0.0 }, Twist2D{ 0.0, 0.0, 1.0 }, Twist2D{ 0.13, -0.07, 0.4 } })
  {
    const Twist2D r = k.bodyTwist(k.motorSpeeds(t));
    EXPECT_NEAR(r.vx, t.vx, 1e-9);
    EXPECT_NEAR(r.vy, t.vy, 1e-9);
    EXPECT_NEAR(r.wz, t.wz, 1e-9);
  }
  const std::array<double, 3> w{ { 3.0, -1.0, 0.5 } };
  const std::array<double, 3> w2 = k.motorSpeeds(k.bodyTwist(w));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(w2[i], w[i], 1e-9);
}

TEST(OmniKinematics, KnownValues)
{
  OmniSettings s;  // angles 0, 120, 240 deg
  s.wheel_radius = 0.025;
  s.base_radius = 0.1;
  OmniKinematics k(s);
  // Pure rotation: every wheel rim moves at base_radius * wz.
  auto w = k.motorSpeeds({ 0.0, 0.0, 1.0 });
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(w[i], 0.1 / 0.025, 1e-9);
  // Forward: the wheel at 0 deg rolls along y, so it does not turn.
  w = k.motorSpeeds({ 0.1, 0.0, 0.0 });
  EXPECT_NEAR(w[0], 0.0, 1e-9);
  EXPECT_NEAR(w[1], -std::sin(2.0943951) * 0.1 / 0.025, 1e-6);
  EXPECT_NEAR(w[2], -std::sin(4.1887902) * 0.1 / 0.025, 1e-6);
  // Sideways: the wheel at 0 deg carries it all.
  w = k.motorSpeeds({ 0.0, 0.1, 0.0 });
  EXPECT_NEAR(w[0], 0.1 / 0.025, 1e-9);
}

TEST(OmniKinematics, RejectsBadLayouts)
{
  OmniSettings s;
  s.wheel_angles = { { 0.0, 0.0, 1.0 } };
  EXPECT_THROW(OmniKinematics{ s }, std::invalid_argument);
  s = OmniSettings();
  s.wheel_radius = 0.0;
  EXPECT_THROW(OmniKinematics{ s }, std::invalid_argument);
  s = OmniSettings();
  s.motor_signs = { { 1, 0, 1 } };
  EXPECT_THROW(OmniKinematics{ s }, std::invalid_argument);
}

// Feeds tacho counts for a constant body twist and checks the integrated pose.
TEST(OmniOdometry, IntegratesConstantTwist)
{
  OmniKinematics k;
  OmniOdometry odo(k);
  const Twist2D t{ 0.1, 0.05, 0.2 };
  const auto w = k.motorSpeeds(t);  // rad/s
  const double dt = 0.01;
  std::array<double, 3> angle{ { 0, 0, 0 } };
  odo.update({ { 0, 0, 0 } }, 0.0);
  // Exact arc for a constant twist over T = 2 s.
  for (int i = 1; i <= 200; ++i)
  {
    std::array<int32_t, 3> counts;
    for (int j = 0; j < 3; ++j)
    {
      angle[j] = w[j] * dt * i * 180.0 / M_PI;
      counts[j] = static_cast<int32_t>(std::lround(angle[j]));
    }
    odo.update(counts, dt);
  }
  const double T = 2.0, th = t.wz * T;
  // Closed form of the arc in the start frame.
  const double x = (t.vx * std::sin(th) + t.vy * (std::cos(th) - 1.0)) / t.wz;
  const double y = (t.vx * (1.0 - std::cos(th)) + t.vy * std::sin(th)) / t.wz;
  EXPECT_NEAR(odo.pose().x, x, 0.005);  // 1 deg tacho resolution
  EXPECT_NEAR(odo.pose().y, y, 0.005);
  EXPECT_NEAR(odo.pose().yaw, th, 0.01);
}

TEST(OmniOdometry, WrapsAndRebaselines)
{
  OmniKinematics k;
  OmniOdometry odo(k);
  odo.update({ { INT32_MAX - 5, 0, 0 } }, 0.0);
  odo.update({ { INT32_MIN + 4, 0, 0 } }, 0.1);  // +10 deg through the wrap
  const double moved = std::hypot(odo.pose().x, odo.pose().y);
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 0.01);
  const Pose2D before = odo.pose();
  odo.resetBaseline();
  odo.update({ { 123456, -999, 42 } }, 0.1);  // a brick that rebooted: no jump
  EXPECT_DOUBLE_EQ(odo.pose().x, before.x);
  EXPECT_DOUBLE_EQ(odo.pose().y, before.y);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
