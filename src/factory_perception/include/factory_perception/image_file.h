// Image files (PNG, JPEG, PGM/PPM, BMP) to 8-bit grey, bounded (ROS-free): the size is read
// from the file's own header and checked before anything is decoded, a truncated file or any
// decoder warning is an error, and the decoder libraries' own messages never reach stderr.
#ifndef FACTORY_PERCEPTION_IMAGE_FILE_H
#define FACTORY_PERCEPTION_IMAGE_FILE_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace factory_perception
{
struct ImageHeader
{
  std::string format;  // png | jpeg | pnm | bmp
  int width = 0;       // [px] as the header declares
  int height = 0;
};

// "" and the declared size, or why the bytes are not an image this reads (one line).
std::string readImageHeader(const std::uint8_t* data, std::size_t size, ImageHeader* header);

// "" if a PNG or JPEG has its end marker (IEND, EOI after the scan); else "truncated ...".
std::string checkImageEnd(const ImageHeader& header, const std::uint8_t* data, std::size_t size);

// Decodes to CV_8UC1 after checking the header's size against [min_side, kMaxImageSide] on
// each side; false with a one-line reason.
bool decodeGrayImage(const std::uint8_t* data, std::size_t size, int min_side, cv::Mat* gray, std::string* error);
// The same for a file; the reason starts with the path.
bool readGrayImage(const std::string& path, int min_side, cv::Mat* gray, std::string* error);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_IMAGE_FILE_H
