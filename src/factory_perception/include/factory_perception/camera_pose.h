// Camera poses and pinhole intrinsics shared by the obstacle detector, the Kinect node, the
// synthetic scenes and the offline tool. ROS-free.
//
// A CameraPose is a frame's pose in a team's workspace frame (DESIGN section 6): metres and
// radians, R = Rz(yaw) * Ry(pitch) * Rx(roll), p_workspace = R * p_frame + (x, y, z).
// Clouds are in the camera's optical frame (REP 103: z forward, x right, y down); the body
// frame `<team>/kinect_link` has x forward, y left, z up.
#ifndef FACTORY_PERCEPTION_CAMERA_POSE_H
#define FACTORY_PERCEPTION_CAMERA_POSE_H

#include <array>
#include <cstdint>
#include <string>

namespace factory_perception
{
struct CameraPose
{
  double x = 0.0;      // [m]
  double y = 0.0;      // [m]
  double z = 0.0;      // [m]
  double roll = 0.0;   // [rad]
  double pitch = 0.0;  // [rad]
  double yaw = 0.0;    // [rad]
};

// Row-major 3x3 rotation and translation: p' = R * p + t.
struct RigidTransform
{
  std::array<double, 9> r{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  std::array<double, 3> t{ { 0, 0, 0 } };

  std::array<double, 3> apply(const std::array<double, 3>& p) const;
};

RigidTransform toTransform(const CameraPose& pose);
CameraPose toPose(const RigidTransform& transform);
RigidTransform compose(const RigidTransform& a, const RigidTransform& b);  // a * b
// From a translation and a unit quaternion (x, y, z, w), as tf gives them.
CameraPose poseFromQuaternion(double x, double y, double z, double qx, double qy, double qz, double qw);
// The optical frame's pose for a body-frame (kinect_link) pose: body * Rz(-pi/2) * Rx(-pi/2).
CameraPose opticalFromBody(const CameraPose& body);
// The largest translation [m] and rotation [rad] between two poses.
double translationBetween(const CameraPose& a, const CameraPose& b);
double rotationBetween(const CameraPose& a, const CameraPose& b);
// "x y z roll pitch yaw" with 4 decimals, as detect_obstacles takes it.
std::string formatPose(const CameraPose& pose);

struct PinholeIntrinsics
{
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  double fx = 525.0;  // [px] Kinect v1 registered depth (the RGB camera's model)
  double fy = 525.0;  // [px]
  double cx = 319.5;  // [px]
  double cy = 239.5;  // [px]
};

// "" if usable, else what is wrong.
std::string checkIntrinsics(const PinholeIntrinsics& k);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_CAMERA_POSE_H
