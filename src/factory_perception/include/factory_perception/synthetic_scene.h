// Synthetic depth views of a workspace (floor, boxes, vertical cylinders for robots) through a
// pinhole camera, with Kinect-like noise: known geometry for the unit tests, the benchmark and
// the PCD fixtures of detect_obstacles. ROS-free, PCL-free, seeded.
#ifndef FACTORY_PERCEPTION_SYNTHETIC_SCENE_H
#define FACTORY_PERCEPTION_SYNTHETIC_SCENE_H

#include <factory_perception/camera_pose.h>
#include <factory_perception/cloud_view.h>

#include <cstdint>
#include <vector>

namespace factory_perception
{
struct SceneBox  // axis-aligned in the workspace frame [m]
{
  double min_x, min_y, min_z, max_x, max_y, max_z;
};

struct SceneCylinder  // vertical, standing on the floor [m]
{
  double x, y, radius, height;
};

struct SyntheticScene
{
  bool floor = true;  // the plane z = 0, unbounded
  std::vector<SceneBox> boxes;
  std::vector<SceneCylinder> cylinders;
};

struct SensorModel
{
  double depth_noise = 0.0;  // sigma = depth_noise * z^2 [m]; Kinect v1: 2.85e-3
  double dropout = 0.0;      // share of pixels with no return
  double min_range = 0.5;    // [m] Kinect v1 returns from 0.5 m ...
  double max_range = 4.5;    // [m] ... to about 4.5 m
  // The Kinect v1 measures disparity, in steps of 1/8 px over a 7.5 cm baseline: depth comes
  // in terraces of disparity_step / (fx * baseline) * z^2 (3.3 cm at 3.4 m). 0 = continuous.
  double disparity_step = 0.0;  // [px]; Kinect v1: 0.125
  double baseline = 0.075;      // [m] projector to IR camera
  std::uint32_t seed = 1;
};

// Renders what a camera whose optical frame sits at `optical_pose` (in the workspace frame)
// sees: an organised cloud in the optical frame, NaN where nothing is hit within range.
XyzCloud renderScene(const SyntheticScene& scene, const CameraPose& optical_pose, const PinholeIntrinsics& k,
                     const SensorModel& sensor);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_SYNTHETIC_SCENE_H
