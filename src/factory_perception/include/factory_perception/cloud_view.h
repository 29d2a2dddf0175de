// A borrowed view of an organised point cloud's bytes, as a sensor_msgs/PointCloud2 or a
// pcl::PCLPointCloud2 lays them out, so the obstacle library can validate a cloud before any
// PCL call and nodes stay free of PCL headers. ROS-free and PCL-free.
#ifndef FACTORY_PERCEPTION_CLOUD_VIEW_H
#define FACTORY_PERCEPTION_CLOUD_VIEW_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace factory_perception
{
// One field of a point; datatype uses sensor_msgs/PointField's codes (FLOAT32 = 7), which are
// also pcl::PCLPointField's.
struct CloudField
{
  static constexpr std::uint8_t kFloat32 = 7;
  std::string name;
  std::uint32_t offset = 0;  // [bytes] from the start of a point
  std::uint8_t datatype = 0;
  std::uint32_t count = 1;
};

struct CloudView
{
  const std::uint8_t* data = nullptr;  // not owned
  std::size_t size = 0;                // [bytes] of data
  std::uint32_t width = 0;
  std::uint32_t height = 0;  // 1: unorganised
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  bool is_bigendian = false;
  std::vector<CloudField> fields;
  std::string frame_id;
};

// What a cloud must look like. Zero width/height or an empty frame accept any.
struct CloudExpectation
{
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  std::string frame_id;
};

// Byte offsets of the float32 x, y, z fields; filled by checkCloudLayout.
struct XyzOffsets
{
  std::uint32_t x = 0;
  std::uint32_t y = 0;
  std::uint32_t z = 0;
};

// Checks the layout (organised, size, fields, byte counts, endianness, frame) without reading a
// point. Returns "" when the cloud can be read, else one line naming what is wrong and what
// was expected.
std::string checkCloudLayout(const CloudView& cloud, const CloudExpectation& expected, XyzOffsets* offsets);

// A cloud that owns its bytes: float32 x, y, z per point (12 bytes), NaN where there is no
// return. Used by the synthetic scenes, the depth conversion and the tests.
struct XyzCloud
{
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<float> xyz;  // 3 per point, row-major
  std::string frame_id;

  CloudView view() const;
};

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_CLOUD_VIEW_H
