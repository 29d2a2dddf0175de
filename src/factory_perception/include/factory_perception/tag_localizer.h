// Tag and robot poses from AprilTag detections (ROS-free): the camera model, the frames, the
// planar-ambiguity rule, and the extrinsic calibration of an overhead camera.
//
// Frames (REP 103): map; the camera body frame <team>/overhead_camera (x along the optical
// axis, y left, z up); its optical frame <team>/overhead_camera_optical (z along the optical
// axis, x right, y down), the frame of image pixels; a tag frame at the tag centre with x to the
// printed tag's right edge, y to its top edge, z out of the printed face.
// Poses are cv::Affine3d: `a_in_b` maps coordinates in frame a to frame b.
#ifndef FACTORY_PERCEPTION_TAG_LOCALIZER_H
#define FACTORY_PERCEPTION_TAG_LOCALIZER_H

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/affine.hpp>

#include "factory_geometry/workspace_geometry.h"
#include "factory_perception/tag_detector.h"

namespace factory_perception
{
struct CameraModel
{
  int width = 0;   // [px]
  int height = 0;  // [px]
  cv::Matx33d K = cv::Matx33d::zeros();
  std::vector<double> D;                       // empty or all zero: no distortion
  std::string distortion_model = "plumb_bob";  // plumb_bob (5) | rational_polynomial (8)
};
// "" if usable; else what is wrong (zero focal length, centre outside the image, ...).
std::string checkCameraModel(const CameraModel& camera);
// A pinhole camera of that size with focal length f [px] and the centre in the middle.
CameraModel pinholeCamera(int width, int height, double f);

// R = Rz(yaw) * Ry(pitch) * Rx(roll), REP 103 fixed-axis roll-pitch-yaw.
cv::Affine3d poseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);
// {x, y, z, roll, pitch, yaw}
std::array<double, 6> xyzRpy(const cv::Affine3d& pose);
// The optical frame in the camera body frame (fixed by REP 103).
cv::Affine3d opticalInBody();
// Yaw of a frame's x axis projected onto the map floor.
double planarYaw(const cv::Affine3d& pose);

// A tag on a robot (or on the floor): its id, black-square edge length, name, and where it
// sits in base_link: face up, centre at (x, y, z), its x axis at `yaw` from base_link's.
struct TagMount
{
  int id = -1;
  double size = 0.0;  // [m]
  std::string name;
  double x = 0.0, y = 0.0, z = 0.0;  // [m]
  double yaw = 0.0;                  // [rad]
  cv::Affine3d tagInBase() const;
};

struct LocalizerSettings
{
  // Position and yaw from the corner rays cut with the tag's known plane (z = mount height),
  // which does not suffer the depth error of a small tag; PnP then only picks and checks.
  bool known_height = true;
  double max_tilt = 0.35;               // [rad] tag normal vs. up; more = rejected
  double max_height_error = 0.25;       // [m] PnP height vs. mount height; more = rejected
  double max_reprojection_error = 2.0;  // [px] more = rejected
};
// "" if usable.
std::string checkSettings(const LocalizerSettings& settings);

struct PnpSolution
{
  cv::Affine3d tag_in_optical;
  double reprojection_error = 0.0;  // [px] RMS over the four corners
};

struct TagPoseEstimate
{
  bool ok = false;
  std::string rejected;  // why not, for logs: names the tag and the rule
  cv::Affine3d tag_in_map;
  double reprojection_error = 0.0;  // [px] chosen solution
  double other_error = 0.0;         // [px] the other planar solution
  double tilt = 0.0;                // [rad] chosen solution's normal vs. up
  double height_error = 0.0;        // [m] PnP height minus the expected height
};

struct RobotPoseEstimate
{
  bool ok = false;
  std::string rejected;
  factory_geometry::Pose2D pose;  // base_link in map
  TagPoseEstimate tag;
  double quality = 0.0;  // 0..1 from decision margin and reprojection error
};

class TagLocalizer
{
public:
  // optical_in_map: the calibrated extrinsics (map -> overhead_camera -> optical).
  TagLocalizer(const CameraModel& camera, const cv::Affine3d& optical_in_map,
               const LocalizerSettings& settings = LocalizerSettings());  // TagError if unusable

  const CameraModel& camera() const { return camera_; }
  const cv::Affine3d& opticalInMap() const { return optical_in_map_; }

  // Both solutions of the planar ambiguity (IPPE_SQUARE), lower reprojection error first.
  std::vector<PnpSolution> solvePnp(const TagDetection& detection, double size) const;
  // Tag pose in map: of the two solutions, the one whose normal is nearer up (tags lie face up);
  // its height must match expected_height [m] within max_height_error.
  TagPoseEstimate tagPose(const TagDetection& detection, double size, double expected_height) const;
  // base_link in map from a tag mounted on the robot.
  RobotPoseEstimate robotPose(const TagDetection& detection, const TagMount& mount) const;

  // Map point where the ray through an (OpenCV-convention) pixel meets the plane z = height;
  // false if the ray does not reach it in front of the camera.
  bool pixelToPlane(const cv::Point2d& pixel, double height, cv::Point3d& out) const;
  // OpenCV-convention pixels of map points (distortion applied).
  std::vector<cv::Point2d> project(const std::vector<cv::Point3d>& map_points) const;

private:
  CameraModel camera_;
  cv::Affine3d optical_in_map_;
  LocalizerSettings settings_;
};

// The four corners of a tag in its own frame, in libapriltag's order.
std::array<cv::Point3d, 4> tagCorners(double size);

// --- extrinsic calibration: the camera pose from tags lying at known poses ---
struct KnownTag
{
  int id = -1;
  double size = 0.0;        // [m]
  cv::Affine3d tag_in_map;  // face up on the floor (or any known pose)
};

struct CalibrationResidual
{
  int id = -1;
  double reprojection_error = 0.0;  // [px] RMS of the tag's corners through the result
  double position_error = 0.0;      // [m] tag re-localised with the result vs. its known pose
  double yaw_error = 0.0;           // [rad]
};

struct CalibrationResult
{
  bool ok = false;
  std::string error;
  cv::Affine3d optical_in_map;
  cv::Affine3d body_in_map;                    // the static transform map -> <team>/overhead_camera
  std::vector<CalibrationResidual> residuals;  // one per tag used, by id
  double rms_error = 0.0;                      // [px] over every corner
  std::vector<int> unused;                     // detected ids that are not known tags
  std::vector<int> missing;                    // known tags that were not detected
};

CalibrationResult calibrateExtrinsics(const CameraModel& camera, const std::vector<TagDetection>& detections,
                                      const std::vector<KnownTag>& known, int min_tags = 4);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TAG_LOCALIZER_H
