// Camera poses, depth -> cloud, and reading a team's workspace (no roscore).
#include <factory_perception/camera_pose.h>
#include <factory_perception/depth_cloud.h>
#include <factory_perception/team_workspace.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace factory_perception;

TEST(CameraPose, FollowsDesignConventionRzRyRx)
{
  // yaw 90 deg: x goes to y
  auto p = toTransform(CameraPose{ 1, 2, 3, 0, 0, M_PI / 2 }).apply({ 1, 0, 0 });
  EXPECT_NEAR(p[0], 1.0, 1e-12);
  EXPECT_NEAR(p[1], 3.0, 1e-12);
  EXPECT_NEAR(p[2], 3.0, 1e-12);
  // roll first, then pitch, then yaw: z -(roll 90)-> -y -(pitch 90)-> -y -(yaw 90)-> x
  p = toTransform(CameraPose{ 0, 0, 0, M_PI / 2, M_PI / 2, M_PI / 2 }).apply({ 0, 0, 1 });
  EXPECT_NEAR(p[0], 1.0, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  EXPECT_NEAR(p[2], 0.0, 1e-12);
}

TEST(CameraPose, RoundTripsAndQuaternions)
{
  const CameraPose a{ 0.5, -1.0, 2.0, 0.1, -0.7, 2.5 };
  const CameraPose b = toPose(toTransform(a));
  EXPECT_NEAR(translationBetween(a, b), 0.0, 1e-12);
  EXPECT_NEAR(rotationBetween(a, b), 0.0, 1e-9);
  EXPECT_NEAR(b.roll, a.roll, 1e-12);
  EXPECT_NEAR(b.pitch, a.pitch, 1e-12);
  EXPECT_NEAR(b.yaw, a.yaw, 1e-12);
  // a quaternion of yaw 0.3 about z
  const CameraPose q = poseFromQuaternion(1, 2, 3, 0, 0, std::sin(0.15), std::cos(0.15));
  EXPECT_NEAR(q.yaw, 0.3, 1e-12);
  EXPECT_NEAR(q.roll, 0.0, 1e-12);
  EXPECT_NEAR(rotationBetween(CameraPose{}, q), 0.3, 1e-9);
}

TEST(CameraPose, OpticalFrameLooksAlongTheBodysX)
{
  const CameraPose body{ 0, 0, 1, 0, 0.5, 0.0 };  // pitched down 0.5 rad
  const RigidTransform optical = toTransform(opticalFromBody(body));
  const RigidTransform b = toTransform(body);
  auto forward = optical.apply({ 0, 0, 1 }), body_x = b.apply({ 1, 0, 0 });
  auto right = optical.apply({ 1, 0, 0 }), body_minus_y = b.apply({ 0, -1, 0 });
  auto down = optical.apply({ 0, 1, 0 }), body_minus_z = b.apply({ 0, 0, -1 });
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(forward[i], body_x[i], 1e-12);
    EXPECT_NEAR(right[i], body_minus_y[i], 1e-12);
    EXPECT_NEAR(down[i], body_minus_z[i], 1e-12);
  }
}

TEST(DepthCloud, APlaneFacingTheCameraAtKnownDistance)
{
  PinholeIntrinsics k;
  k.width = 64;
  k.height = 48;
  k.fx = k.fy = 52.5;
  k.cx = 31.5;
  k.cy = 23.5;
  std::vector<std::uint16_t> depth(64 * 48, 2000);  // a wall 2 m ahead
  depth[0] = 0;                                     // no return
  depth[1] = 300;                                   // closer than the sensor's range
  const XyzCloud c = depthToCloud(depth.data(), k, "team1/kinect_optical_frame");
  ASSERT_EQ(c.width, 64u);
  ASSERT_EQ(c.height, 48u);
  EXPECT_EQ(c.frame_id, "team1/kinect_optical_frame");
  EXPECT_TRUE(std::isnan(c.xyz[0]));
  EXPECT_TRUE(std::isnan(c.xyz[3]));
  for (std::uint32_t v = 0; v < 48; ++v)
    for (std::uint32_t u = (v == 0 ? 2 : 0); u < 64; ++u)
    {
      const float* p = &c.xyz[(v * 64 + u) * 3];
      ASSERT_NEAR(p[2], 2.0, 1e-6);
      ASSERT_NEAR(p[0], (u - 31.5) * 2.0 / 52.5, 1e-5);  // x right
      ASSERT_NEAR(p[1], (v - 23.5) * 2.0 / 52.5, 1e-5);  // y down
    }
}

TEST(DepthCloud, AFloorSeenFromAboveComesBackFlat)
{
  // camera 1.5 m above a floor, looking straight down: depth of pixel v is 1.5 m everywhere
  // for a level camera, and the cloud's points in the workspace lie at z = 0
  PinholeIntrinsics k;
  std::vector<std::uint16_t> depth(640 * 480);
  const CameraPose optical{ 1.0, 1.0, 1.5, M_PI, 0.0, -M_PI / 2 };  // z down, x east-ish
  const RigidTransform pose = toTransform(optical);
  // the optical axis must point down
  EXPECT_NEAR(pose.r[8], -1.0, 1e-12);
  for (auto& d : depth)
    d = 1500;
  const XyzCloud c = depthToCloud(depth.data(), k, "f");
  for (std::size_t i = 0; i < 640 * 480; i += 997)
  {
    const auto w = pose.apply({ c.xyz[i * 3], c.xyz[i * 3 + 1], c.xyz[i * 3 + 2] });
    ASSERT_NEAR(w[2], 0.0, 1e-5);
  }
}

namespace
{
const char* kShare = R"(factory: {name: toy_factory, max_makespan: 28}
robot_types:
  wet_worker: {exchangeable: true, can: [cut], radius: 0.2}
  charger: {exchangeable: false, can: [charge]}
teams:
- name: team1
  stages: [cut]
  workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[3, 2], [3, 2], [1, 3]], cell_size: 0.4, origin: [1.0, 2.0, 0.5]}
  robots:
  - {name: w1, type: wet_worker, start: [1, 2]}
  - {name: c1, type: charger, start: [5, 1]}
)";

std::string errorOf(const std::string& text, const std::string& team)
{
  try
  {
    parseTeamWorkspace(text, "s.yaml", team);
  }
  catch (const WorkspaceError& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TeamWorkspace, ReadsATeamsShare)
{
  const TeamWorkspace ws = parseTeamWorkspace(kShare, "~scenario_yaml", "");
  EXPECT_EQ(ws.team, "team1");
  EXPECT_EQ(ws.geometry.width, 5);
  EXPECT_EQ(ws.geometry.height, 3);
  EXPECT_DOUBLE_EQ(ws.geometry.cell_size, 0.4);
  EXPECT_DOUBLE_EQ(ws.geometry.origin_yaw, 0.5);
  ASSERT_EQ(ws.obstacles.size(), 2u);  // duplicates merged
  ASSERT_EQ(ws.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(ws.robots[0].radius, 0.2);
  EXPECT_DOUBLE_EQ(ws.robots[1].radius, 0.15);  // scenario default
  EXPECT_DOUBLE_EQ(ws.max_robot_radius, 0.2);
  EXPECT_DOUBLE_EQ(ws.widthM(), 2.0);
}

TEST(TeamWorkspace, BadInputNamesTheFilePathAndRule)
{
  EXPECT_EQ(errorOf(kShare, "team9"), "s.yaml: teams: no team 'team9'; the teams are: team1");
  EXPECT_NE(errorOf("[1, 2", "").find("s.yaml: not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("factory: {}", "").find("teams: missing"), std::string::npos);
  std::string text = kShare;
  text.replace(text.find("size: [5, 3]"), 12, "size: [5]");
  EXPECT_NE(errorOf(text, "team1").find("teams[0].workspace.size"), std::string::npos) << errorOf(text, "team1");
  text = kShare;
  text.replace(text.find("[1, 3]]"), 7, "[6, 3]]");
  EXPECT_NE(errorOf(text, "team1").find("teams[0].workspace.obstacles[2]: [6, 3] lies outside the 5x3 grid"),
            std::string::npos)
      << errorOf(text, "team1");
  text = kShare;
  text.replace(text.find("cell_size: 0.4"), 14, "cell_size: -1");
  EXPECT_NE(errorOf(text, "team1").find("cell_size"), std::string::npos);
  text = kShare;
  text.replace(text.find("type: charger,"), 14, "type: flyer,");
  EXPECT_NE(errorOf(text, "team1").find("teams[0].robots[1].type: 'flyer'"), std::string::npos)
      << errorOf(text, "team1");
}

TEST(TeamWorkspace, AMissingFileIsNamed)
{
  try
  {
    loadTeamWorkspace("/nonexistent/scenario.yaml", "team1");
    FAIL();
  }
  catch (const WorkspaceError& e)
  {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot read"), std::string::npos);
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
