// Reading PCD files (ascii, binary, binary_compressed; any fields with float32 x, y, z) into a
// cloud the obstacle library can check and read. ROS-free; PCL's IO stays in pcd_cloud.cpp.
#ifndef FACTORY_PERCEPTION_PCD_CLOUD_H
#define FACTORY_PERCEPTION_PCD_CLOUD_H

#include <factory_perception/cloud_view.h>

#include <cstdint>
#include <string>
#include <vector>

namespace factory_perception
{
struct OwnedCloud
{
  std::vector<std::uint8_t> data;
  CloudView layout;  // data pointer unset; use view()

  CloudView view() const;
};

// false with a one-line reason (missing file, not a PCD, no float32 x y z ...).
bool readPcd(const std::string& path, OwnedCloud* cloud, std::string* error);

// Writes a cloud (all its fields, organised as it is) as binary_compressed PCD; false with a
// one-line reason.
bool writePcd(const std::string& path, const CloudView& cloud, std::string* error);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_PCD_CLOUD_H
