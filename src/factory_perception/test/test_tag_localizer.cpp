// Tag and robot poses from rendered images at the mock camera's geometry: position error
// < 1 cm and yaw error < 1 deg for every family, mounting offsets, lens distortion, the planar
// ambiguity, bad calibrations rejected, and the extrinsic calibration.
#include <gtest/gtest.h>

#include <random>

#include "factory_perception/synthetic_camera.h"
#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_judge.h"
#include "factory_perception/tag_localizer.h"
#include "tag_test_scene.h"

using namespace factory_perception;
using namespace factory_perception::testing;
namespace fg = factory_geometry;

namespace
{
constexpr double kMaxPositionError = 0.01;           // [m]
constexpr double kMaxYawError = 1.0 * M_PI / 180.0;  // [rad]

struct Errors
{
  int localised = 0;
  double worst_position = 0.0, worst_yaw = 0.0;
};

Errors localiseAll(SyntheticCamera& cam, const TagLocalizer& loc, const TagDetector& det, const Scene& s,
                   const std::vector<TagMount>& mounts, double t)
{
  Errors e;
  for (const auto& d : det.detect(gray(cam.render(s.boxes, s.tags, t))))
  {
    std::size_t i = 0;
    while (i < s.robots.size() && s.robots[i].id != d.id)
      ++i;
    EXPECT_LT(i, s.robots.size()) << "phantom tag " << d.id;
    if (i == s.robots.size())
      continue;
    const RobotPoseEstimate r = loc.robotPose(d, mounts[i]);
    EXPECT_TRUE(r.ok) << r.rejected;
    if (!r.ok)
      continue;
    ++e.localised;
    e.worst_position = std::max(e.worst_position, std::hypot(r.pose.x - s.robots[i].x, r.pose.y - s.robots[i].y));
    e.worst_yaw = std::max(e.worst_yaw, std::abs(fg::normalizeAngle(r.pose.yaw - s.robots[i].yaw)));
    EXPECT_GT(r.quality, 0.0);
    EXPECT_LE(r.quality, 1.0);
  }
  return e;
}
}  // namespace

TEST(Frames, CameraLooksDownWithNorthUp)
{
  // Hand-worked: the camera 2.5 m above (1.25, 0.75); east of it is image right, north is up.
  const TagLocalizer loc(mockCamera(), mockOptical());
  const auto px = loc.project({ { 1.25, 0.75, 0.0 }, { 1.75, 0.75, 0.0 }, { 1.25, 1.25, 0.0 } });
  EXPECT_NEAR(px[0].x, 319.5, 1e-6);
  EXPECT_NEAR(px[0].y, 239.5, 1e-6);
  EXPECT_NEAR(px[1].x, 319.5 + 500 * 0.5 / 2.5, 1e-6);  // east -> right
  EXPECT_NEAR(px[1].y, 239.5, 1e-6);
  EXPECT_NEAR(px[2].x, 319.5, 1e-6);
  EXPECT_NEAR(px[2].y, 239.5 - 500 * 0.5 / 2.5, 1e-6);  // north -> up
  // The body frame's x axis is the optical axis (REP 103): straight down here.
  const cv::Vec3d forward = mockCameraBody().rotation() * cv::Vec3d(1, 0, 0);
  EXPECT_NEAR(forward[2], -1.0, 1e-12);
  cv::Point3d floor;
  ASSERT_TRUE(loc.pixelToPlane(px[1], 0.0, floor));
  EXPECT_NEAR(floor.x, 1.75, 1e-9);
  EXPECT_NEAR(floor.y, 0.75, 1e-9);
  EXPECT_FALSE(loc.pixelToPlane(px[1], 3.0, floor));  // a plane above the camera
}

TEST(Frames, RollPitchYawRoundTrip)
{
  const cv::Affine3d p = poseFromXyzRpy(1, 2, 3, 0.1, -0.4, 2.5);
  const auto v = xyzRpy(p);
  EXPECT_NEAR(v[3], 0.1, 1e-12);
  EXPECT_NEAR(v[4], -0.4, 1e-12);
  EXPECT_NEAR(v[5], 2.5, 1e-12);
  const auto down = xyzRpy(mockCameraBody());
  EXPECT_NEAR(down[4], M_PI / 2, 1e-9);
  const cv::Affine3d again = poseFromXyzRpy(down[0], down[1], down[2], down[3], down[4], down[5]);
  EXPECT_LT(cv::norm(cv::Mat(again.matrix), cv::Mat(mockCameraBody().matrix)), 1e-9);
}

class EveryFamily : public ::testing::TestWithParam<std::string>
{
};

TEST_P(EveryFamily, RobotsWithinOneCentimetreAndOneDegree)
{
  SyntheticCameraSettings ss;
  ss.family = GetParam();
  ss.seed = 21;
  SyntheticCamera cam(mockCamera(), mockOptical(), ss);
  TagDetectorSettings ds;  // the node's defaults
  ds.family = GetParam();
  ds.max_hamming = 0;
  const TagDetector det(ds);
  const TagLocalizer loc(mockCamera(), mockOptical());
  std::mt19937 rng(17);
  int localised = 0;
  for (int frame = 0; frame < 4; ++frame)
  {
    const Scene s = randomScene(rng, 10);
    std::vector<TagMount> mounts;
    for (const auto& r : s.robots)
      mounts.push_back(centredMount(r.id));
    const Errors e = localiseAll(cam, loc, det, s, mounts, 2.5 * frame);
    localised += e.localised;
    EXPECT_LT(e.worst_position, kMaxPositionError) << GetParam() << " frame " << frame;
    EXPECT_LT(e.worst_yaw, kMaxYawError) << GetParam() << " frame " << frame;
  }
  EXPECT_EQ(localised, 40) << GetParam();
}

INSTANTIATE_TEST_CASE_P(Families, EveryFamily, ::testing::ValuesIn(supportedFamilies()));

TEST(TagJudge, EveryDetectionIsLocalisedOrRefusedForOneNamedReason)
{
  // Five robots in view: w1 localised; w2 outside the team's workspace (x > 1.5 m here); w3's
  // tag missing from the tag list; tag 9 on no robot of this camera; tag 4 twice (two robots
  // carry the same id); tag 6 with the wrong size in the list (the pose is not believable).
  SyntheticCamera cam(mockCamera(), mockOptical());
  const TagDetector det(TagDetectorSettings{});
  const TagLocalizer loc(mockCamera(), mockOptical());
  Scene s;
  addRobot(s, Robot{ 1, 0.5, 0.5, 0.3 }, centredMount(1));
  addRobot(s, Robot{ 2, 2.0, 0.5, 0.0 }, centredMount(2));
  addRobot(s, Robot{ 3, 0.5, 1.0, 0.0 }, centredMount(3));
  addRobot(s, Robot{ 9, 1.0, 1.2, 0.0 }, centredMount(9));
  addRobot(s, Robot{ 4, 0.9, 0.3, 0.0 }, centredMount(4));
  addRobot(s, Robot{ 4, 1.3, 0.9, 0.0 }, centredMount(4));
  addRobot(s, Robot{ 6, 0.2, 1.3, 0.0 }, centredMount(6));
  TagList list;
  for (int id : { 1, 2, 4, 9 })
    list.tags.push_back(centredMount(id));
  list.tags.push_back(centredMount(6, 2.0 * kTagSize));
  const std::map<int, std::string> ours{ { 1, "w1" }, { 2, "w2" }, { 3, "w3" }, { 4, "w4" }, { 6, "w6" } };
  const auto found = det.detect(gray(cam.render(s.boxes, s.tags, 0.0)));
  ASSERT_EQ(found.size(), 7u);
  const auto inside = [](const fg::Pose2D& p) { return p.x < 1.5; };
  std::map<int, std::vector<JudgedTag>> by_id;
  for (const JudgedTag& j : judgeTags(found, ours, list, loc, "team1", inside))
    by_id[j.detection->id].push_back(j);
  ASSERT_EQ(by_id[1].size(), 1u);
  EXPECT_EQ(by_id[1][0].verdict, TagVerdict::LOCALISED);
  EXPECT_NEAR(by_id[1][0].estimate.pose.x, 0.5, kMaxPositionError);
  EXPECT_TRUE(by_id[1][0].reason.empty());
  EXPECT_EQ(by_id[2][0].verdict, TagVerdict::OUTSIDE_WORKSPACE);
  EXPECT_EQ(by_id[2][0].reason, "w2 is outside team1's workspace (localised by that camera)");
  EXPECT_EQ(by_id[3][0].verdict, TagVerdict::NO_MOUNT);
  EXPECT_EQ(by_id[3][0].reason, "tag 3 of w3 has no entry in the tag list");
  EXPECT_EQ(by_id[9][0].verdict, TagVerdict::NOT_OURS);
  EXPECT_TRUE(by_id[9][0].robot.empty());
  ASSERT_EQ(by_id[4].size(), 2u);
  for (const auto& j : by_id[4])
  {
    EXPECT_EQ(j.verdict, TagVerdict::DUPLICATE);
    EXPECT_EQ(j.reason, "tag 4 seen 2 times in one image; which is w4?");
  }
  EXPECT_EQ(by_id[6][0].verdict, TagVerdict::UNUSABLE);
  EXPECT_FALSE(by_id[6][0].reason.empty());
  // the operator hears of the team's robots without a pose, not of the others
  EXPECT_TRUE(warnsOfMissingPose(TagVerdict::DUPLICATE));
  EXPECT_TRUE(warnsOfMissingPose(TagVerdict::NO_MOUNT));
  EXPECT_TRUE(warnsOfMissingPose(TagVerdict::UNUSABLE));
  EXPECT_FALSE(warnsOfMissingPose(TagVerdict::OUTSIDE_WORKSPACE));
  EXPECT_FALSE(warnsOfMissingPose(TagVerdict::NOT_OURS));
  EXPECT_FALSE(warnsOfMissingPose(TagVerdict::LOCALISED));
}

TEST(TagLocalizer, MountingOffsetIsUndone)
{
  SyntheticCamera cam(mockCamera(), mockOptical());
  const TagDetector det(TagDetectorSettings{});
  const TagLocalizer loc(mockCamera(), mockOptical());
  Scene s;
  TagMount m = centredMount(4);
  m.x = 0.08;  // towards the robot's front
  m.y = -0.04;
  m.z = 0.15;
  m.yaw = M_PI / 2;  // tag's x axis along the robot's y
  std::vector<TagMount> mounts;
  for (int i = 0; i < 4; ++i)
  {
    m.id = 4 + i;
    addRobot(s, Robot{ m.id, 0.4 + 0.5 * i, 0.3 + 0.3 * i, -2.0 + 1.3 * i }, m);
    mounts.push_back(m);
  }
  const Errors e = localiseAll(cam, loc, det, s, mounts, 0.0);
  EXPECT_EQ(e.localised, 4);
  EXPECT_LT(e.worst_position, kMaxPositionError);
  EXPECT_LT(e.worst_yaw, kMaxYawError);
  // Ignoring the offset would put the robot 9 cm off and a quarter turn wrong.
  TagMount wrong = mounts[0];
  wrong.x = wrong.y = wrong.yaw = 0.0;
  const auto found = det.detect(gray(cam.render(s.boxes, s.tags, 0.0)));
  ASSERT_FALSE(found.empty());
  const RobotPoseEstimate r = loc.robotPose(found[0], wrong);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(std::hypot(r.pose.x - s.robots[0].x, r.pose.y - s.robots[0].y), 0.08);
}

TEST(TagLocalizer, LensDistortionIsModelled)
{
  CameraModel cam = mockCamera();
  cam.D = { -0.25, 0.08, 0.001, -0.0005, 0.0 };
  SyntheticCameraSettings ss;
  ss.seed = 5;
  SyntheticCamera render(cam, mockOptical(), ss);
  const TagDetector det(TagDetectorSettings{});
  const TagLocalizer loc(cam, mockOptical());
  std::mt19937 rng(23);
  const Scene s = randomScene(rng, 10);
  std::vector<TagMount> mounts;
  for (const auto& r : s.robots)
    mounts.push_back(centredMount(r.id));
  const Errors e = localiseAll(render, loc, det, s, mounts, 0.0);
  EXPECT_GE(e.localised, 9);
  EXPECT_LT(e.worst_position, kMaxPositionError);
  EXPECT_LT(e.worst_yaw, kMaxYawError);
  // The same image read as a pinhole camera is centimetres off at the edges.
  const TagLocalizer pinhole(mockCamera(), mockOptical());
  const Errors wrong = localiseAll(render, pinhole, det, s, mounts, 0.0);
  EXPECT_GT(wrong.worst_position, 0.02);
}

TEST(TagLocalizer, BothPlanarSolutionsAndTheUprightOneIsTaken)
{
  SyntheticCameraSettings ss;
  ss.noise_sigma = 4.0;
  SyntheticCamera cam(mockCamera(), mockOptical(), ss);
  const TagDetector det(TagDetectorSettings{});
  const TagLocalizer loc(mockCamera(), mockOptical());
  std::mt19937 rng(31);
  int lower_error_was_wrong = 0, checked = 0;
  for (int frame = 0; frame < 4; ++frame)
  {
    const Scene s = randomScene(rng, 10);
    for (const auto& d : det.detect(gray(cam.render(s.boxes, s.tags, frame))))
    {
      const auto solutions = loc.solvePnp(d, kTagSize);
      ASSERT_EQ(solutions.size(), 2u);
      EXPECT_LE(solutions[0].reprojection_error, solutions[1].reprojection_error);
      const TagPoseEstimate e = loc.tagPose(d, kTagSize, kTagHeight);
      ASSERT_TRUE(e.ok) << e.rejected;
      EXPECT_LT(e.tilt, 8.0 * M_PI / 180.0);
      const double tilt0 = std::acos((loc.opticalInMap() * solutions[0].tag_in_optical).rotation()(2, 2));
      if (tilt0 > e.tilt + 1e-9)
        ++lower_error_was_wrong;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 40);
  // Small tags seen straight on: the lower reprojection error alone picks the mirrored pose
  // often enough that it cannot be the rule.
  EXPECT_GT(lower_error_was_wrong, 0);
}

TEST(TagLocalizer, WrongTagSizeOrExtrinsicsAreRejectedNotBelieved)
{
  SyntheticCamera cam(mockCamera(), mockOptical());
  const TagDetector det(TagDetectorSettings{});
  std::mt19937 rng(41);
  const Scene s = randomScene(rng, 3);
  const auto found = det.detect(gray(cam.render(s.boxes, s.tags, 0.0)));
  ASSERT_EQ(found.size(), 3u);
  const TagLocalizer loc(mockCamera(), mockOptical());
  // Half the real size: PnP puts the tag twice as far, about 1.1 m under the floor.
  const RobotPoseEstimate small = loc.robotPose(found[0], centredMount(found[0].id, 0.06));
  EXPECT_FALSE(small.ok);
  EXPECT_NE(small.rejected.find("wrong size in the tag list"), std::string::npos) << small.rejected;
  // Extrinsics off by 30 degrees of pitch: the tags look tilted.
  const cv::Affine3d tilted = mockCameraBody() * poseFromXyzRpy(0, 0, 0, 0, 0.5, 0) * opticalInBody();
  const TagLocalizer bad(mockCamera(), tilted);
  const RobotPoseEstimate r = bad.robotPose(found[0], centredMount(found[0].id));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.rejected.find("tilted"), std::string::npos) << r.rejected;
}

TEST(TagLocalizer, BadCameraModelsAreNamed)
{
  CameraModel c = mockCamera();
  c.K = cv::Matx33d::zeros();
  EXPECT_NE(checkCameraModel(c).find("uncalibrated"), std::string::npos);
  EXPECT_THROW(TagLocalizer(c, mockOptical()), TagError);
  c = mockCamera();
  c.K(0, 2) = 900;
  EXPECT_NE(checkCameraModel(c).find("outside the 640x480 image"), std::string::npos);
  c = mockCamera();
  c.D = { 0.1, 0.2 };
  EXPECT_NE(checkCameraModel(c).find("plumb_bob needs 5"), std::string::npos);
  EXPECT_EQ(checkCameraModel(mockCamera()), "");
}

TEST(Calibration, RecoversTheCameraFromFloorTags)
{
  // The camera is slightly off its nominal pose; six tags lie at known cells.
  const cv::Affine3d truth = poseFromXyzRpy(1.31, 0.69, 2.37, 0.03, M_PI / 2 - 0.05, M_PI / 2 + 0.04);
  SyntheticCameraSettings ss;
  ss.seed = 2;
  SyntheticCamera cam(mockCamera(), truth * opticalInBody(), ss);
  std::vector<KnownTag> known;
  std::vector<SceneTag> tags;
  const int cells[6][2] = { { 1, 1 }, { 3, 1 }, { 5, 1 }, { 1, 3 }, { 3, 3 }, { 5, 3 } };
  for (int i = 0; i < 6; ++i)
  {
    KnownTag k;
    k.id = 10 + i;
    k.size = 0.16;
    k.tag_in_map = poseFromXyzRpy((cells[i][0] - 0.5) * 0.5, (cells[i][1] - 0.5) * 0.5, 0.0, 0, 0, 0.3 * i);
    known.push_back(k);
    tags.push_back(SceneTag{ k.id, k.size, k.tag_in_map });
  }
  TagDetectorSettings ds;
  ds.quad_decimate = 1.0;
  const auto found = TagDetector(ds).detect(gray(cam.render({}, tags, 0.0)));
  ASSERT_EQ(found.size(), 6u);
  const CalibrationResult r = calibrateExtrinsics(mockCamera(), found, known);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(cv::norm(r.body_in_map.translation() - truth.translation()), 0.01);
  const cv::Matx33d dR = r.body_in_map.rotation().t() * truth.rotation();
  EXPECT_LT(std::acos(std::min(1.0, (dR(0, 0) + dR(1, 1) + dR(2, 2) - 1) / 2)), 0.2 * M_PI / 180);
  EXPECT_LT(r.rms_error, 0.3);
  ASSERT_EQ(r.residuals.size(), 6u);
  for (const auto& res : r.residuals)
  {
    EXPECT_LT(res.position_error, 0.005) << res.id;
    EXPECT_LT(res.reprojection_error, 0.5) << res.id;
  }
  // Three tags are not enough; a detection of an unknown tag is reported, not used.
  std::vector<TagDetection> three(found.begin(), found.begin() + 3);
  TagDetection stranger = found[0];
  stranger.id = 99;
  three.push_back(stranger);
  const CalibrationResult few = calibrateExtrinsics(mockCamera(), three, known);
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.error.find("found 3 of the known tags, need at least 4"), std::string::npos) << few.error;
  EXPECT_EQ(few.unused, std::vector<int>{ 99 });
  EXPECT_EQ(few.missing.size(), 3u);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
