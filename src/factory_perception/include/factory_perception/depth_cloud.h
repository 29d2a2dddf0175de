// Depth image -> organised point cloud in the camera's optical frame (REP 103: z forward,
// x right, y down), as kinect_node publishes it. ROS-free.
#ifndef FACTORY_PERCEPTION_DEPTH_CLOUD_H
#define FACTORY_PERCEPTION_DEPTH_CLOUD_H

#include <factory_perception/camera_pose.h>
#include <factory_perception/cloud_view.h>

#include <cstdint>
#include <string>

namespace factory_perception
{
// `depth_mm` holds k.width * k.height depths in millimetres (libfreenect's
// FREENECT_DEPTH_REGISTERED), row-major; 0 means no return and becomes NaN, as does a depth
// outside [min_mm, max_mm]. Pixel (u, v) at depth z [m] maps to ((u - cx) z / fx, (v - cy) z / fy, z).
XyzCloud depthToCloud(const std::uint16_t* depth_mm, const PinholeIntrinsics& k, const std::string& frame_id,
                      std::uint16_t min_mm = 400, std::uint16_t max_mm = 10000);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_DEPTH_CLOUD_H
