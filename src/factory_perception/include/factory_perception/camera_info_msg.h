// The one bridge from a sensor_msgs/CameraInfo to the ROS-free CameraModel, for the nodes and
// tools that read a ROS calibration (the tag library itself never sees a message).
#ifndef FACTORY_PERCEPTION_CAMERA_INFO_MSG_H
#define FACTORY_PERCEPTION_CAMERA_INFO_MSG_H

#include <factory_perception/tag_localizer.h>

#include <sensor_msgs/CameraInfo.h>

namespace factory_perception
{
// Size, K, D and the distortion model as the message has them (check with checkCameraModel).
inline CameraModel cameraModelOf(const sensor_msgs::CameraInfo& info)
{
  CameraModel camera;
  camera.width = static_cast<int>(info.width);
  camera.height = static_cast<int>(info.height);
  for (int i = 0; i < 9; ++i)
    camera.K.val[i] = info.K[i];
  camera.D = info.D;
  camera.distortion_model = info.distortion_model;
  return camera;
}

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_CAMERA_INFO_MSG_H
