// A synthetic overhead camera (ROS-free): the real bitmaps of a libapriltag family on robots at
// given poses, seen through a calibrated camera model over a floor texture, with blur, noise,
// changing light and an optional occluder. mock_overhead_camera, the gtests and bench_tags use
// it; it shares no code with detection or localisation beyond the camera model and tagCorners.
#ifndef FACTORY_PERCEPTION_SYNTHETIC_CAMERA_H
#define FACTORY_PERCEPTION_SYNTHETIC_CAMERA_H

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/affine.hpp>

#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_localizer.h"

namespace factory_perception
{
struct SyntheticCameraSettings
{
  std::string family = "tag36h11";
  unsigned seed = 1;
  double blur_sigma = 0.7;           // [px] optics; 0 = none
  double noise_sigma = 2.0;          // [grey levels] sensor noise; 0 = none
  double lighting_amplitude = 0.15;  // relative swing of the light level and its gradient
  double lighting_period = 30.0;     // [s]
  bool occluder = false;             // an arm sweeping across the view
  double occluder_period = 20.0;     // [s] per sweep
  double floor_resolution = 0.004;   // [m/px] floor texture
  int supersample = 8;               // tag edges rendered at 1/supersample px
};
// "" if usable.
std::string checkSettings(const SyntheticCameraSettings& settings);

struct SceneTag
{
  int id = -1;
  double size = 0.0;        // [m] black-square edge (the family's width at border)
  cv::Affine3d tag_in_map;  // tag frame as in tag_localizer.h
};

// A robot body: a box standing on the floor, seen from above.
struct SceneBox
{
  cv::Affine3d pose_in_map;                        // centre of its footprint on the floor, yaw
  double length = 0.3, width = 0.3, height = 0.1;  // [m]
  cv::Vec3b rgb = cv::Vec3b(200, 120, 40);
};

class SyntheticCamera
{
public:
  SyntheticCamera(const CameraModel& camera, const cv::Affine3d& optical_in_map,
                  const SyntheticCameraSettings& settings = SyntheticCameraSettings());  // TagError
  ~SyntheticCamera();

  const CameraModel& camera() const;
  const TagFamily& family() const;

  // An RGB8 frame of the scene at time t [s] (the light and the occluder move with t; the
  // noise follows the seed and the number of frames rendered so far).
  cv::Mat render(const std::vector<SceneBox>& bodies, const std::vector<SceneTag>& tags, double t);
  // Where a perfect detector would put the tag's corners (OpenCV pixel convention,
  // libapriltag's order); false if the tag is not in front of the camera.
  bool idealCorners(const SceneTag& tag, std::array<cv::Point2d, 4>& corners) const;
  // Whether the whole tag, quiet zone included, lies inside the image.
  bool inView(const SceneTag& tag) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_SYNTHETIC_CAMERA_H
