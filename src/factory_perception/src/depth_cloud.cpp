#include <factory_perception/depth_cloud.h>

#include <limits>

namespace factory_perception
{
XyzCloud depthToCloud(const std::uint16_t* depth_mm, const PinholeIntrinsics& k, const std::string& frame_id,
                      std::uint16_t min_mm, std::uint16_t max_mm)
{
  XyzCloud cloud;
  cloud.width = k.width;
  cloud.height = k.height;
  cloud.frame_id = frame_id;
  cloud.xyz.assign(std::size_t(k.width) * k.height * 3, std::numeric_limits<float>::quiet_NaN());
  const double inv_fx = 1.0 / k.fx, inv_fy = 1.0 / k.fy;
  for (std::uint32_t v = 0; v < k.height; ++v)
  {
    const double ray_y = (v - k.cy) * inv_fy;
    for (std::uint32_t u = 0; u < k.width; ++u)
    {
      const std::size_t i = std::size_t(v) * k.width + u;
      const std::uint16_t mm = depth_mm[i];
      if (mm == 0 || mm < min_mm || mm > max_mm)
        continue;
      const double z = mm * 0.001;
      float* p = &cloud.xyz[i * 3];
      p[0] = static_cast<float>((u - k.cx) * inv_fx * z);
      p[1] = static_cast<float>(ray_y * z);
      p[2] = static_cast<float>(z);
    }
  }
  return cloud;
}

}  // namespace factory_perception
