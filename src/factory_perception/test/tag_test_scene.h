// Shared by the AprilTag gtests: the mock overhead camera's geometry (640x480, f = 500 px,
// 2.5 m above the centre of a 5x3 workspace of 0.5 m cells, looking straight down, image up =
// north) and seeded scenes of robots with tags.
#ifndef FACTORY_PERCEPTION_TEST_TAG_TEST_SCENE_H
#define FACTORY_PERCEPTION_TEST_TAG_TEST_SCENE_H

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "factory_perception/synthetic_camera.h"
#include "factory_perception/tag_localizer.h"

namespace factory_perception
{
namespace testing
{
constexpr double kTagSize = 0.12;    // [m]
constexpr double kTagHeight = 0.12;  // [m] tag on the robot's top

inline CameraModel mockCamera()
{
  return pinholeCamera(640, 480, 500.0);
}

// map -> overhead_camera (body frame): pitch 90 deg looks down, yaw 90 deg puts north up.
inline cv::Affine3d mockCameraBody(double x = 1.25, double y = 0.75, double z = 2.5)
{
  return poseFromXyzRpy(x, y, z, 0.0, M_PI / 2, M_PI / 2);
}

inline cv::Affine3d mockOptical()
{
  return mockCameraBody() * opticalInBody();
}

struct Robot
{
  int id;
  double x, y, yaw;  // base_link in map
};

struct Scene
{
  std::vector<Robot> robots;
  std::vector<SceneTag> tags;
  std::vector<SceneBox> boxes;
};

// A robot's tag mounted at `mount` (relative to base_link).
inline void addRobot(Scene& s, const Robot& r, const TagMount& mount)
{
  s.robots.push_back(r);
  const cv::Affine3d base = poseFromXyzRpy(r.x, r.y, 0.0, 0.0, 0.0, r.yaw);
  SceneTag t;
  t.id = r.id;
  t.size = mount.size;
  t.tag_in_map = base * mount.tagInBase();
  s.tags.push_back(t);
  SceneBox b;
  b.pose_in_map = base;
  b.height = mount.z - 0.002;
  s.boxes.push_back(b);
}

inline TagMount centredMount(int id, double size = kTagSize)
{
  TagMount m;
  m.id = id;
  m.size = size;
  m.z = kTagHeight;
  return m;
}

// n robots (ids first_id..) on distinct cells of the 5x3 workspace, jittered, any yaw.
inline Scene randomScene(std::mt19937& rng, int n, int first_id = 0)
{
  std::vector<int> cells(15);
  for (int i = 0; i < 15; ++i)
    cells[i] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  std::uniform_real_distribution<double> jitter(-0.06, 0.06), yaw(-M_PI, M_PI);
  Scene s;
  for (int i = 0; i < n; ++i)
  {
    Robot r{ first_id + i, (cells[i] % 5 + 0.5) * 0.5 + jitter(rng), (cells[i] / 5 + 0.5) * 0.5 + jitter(rng),
             yaw(rng) };
    addRobot(s, r, centredMount(r.id));
  }
  return s;
}

inline cv::Mat gray(const cv::Mat& rgb)
{
  cv::Mat g;
  cv::cvtColor(rgb, g, cv::COLOR_RGB2GRAY);
  return g;
}

}  // namespace testing
}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TEST_TAG_TEST_SCENE_H
