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

// A PCD header as declared, checked for consistency (the data is not read).
struct PcdHeader
{
  std::uint64_t width = 0, height = 0, points = 0;
  std::uint64_t point_step = 0;        // [bytes] sum of SIZE x COUNT
  std::uint64_t values_per_point = 0;  // sum of COUNT
  std::string data;                    // ascii | binary | binary_compressed
  std::size_t data_offset = 0;         // [bytes] where the data starts in the file
};

// "" and the header, or what is wrong with it (one line, no path). `text`: the file's start.
std::string parsePcdHeader(const std::string& text, PcdHeader* header);
// "" if `data_bytes` (the file after the header) can hold what the header declares, before
// anything is allocated for it; binary_compressed also gives its two declared sizes [bytes].
std::string checkPcdBody(const PcdHeader& header, std::uint64_t data_bytes, std::uint64_t compressed_bytes = 0,
                         std::uint64_t uncompressed_bytes = 0);

// false with a one-line reason (missing file, not a PCD, no float32 x y z, a declared size the
// file cannot hold ...). Memory is bounded by the file's real size.
bool readPcd(const std::string& path, OwnedCloud* cloud, std::string* error);

// Writes a cloud (all its fields, organised as it is) as binary_compressed PCD; false with a
// one-line reason.
bool writePcd(const std::string& path, const CloudView& cloud, std::string* error);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_PCD_CLOUD_H
