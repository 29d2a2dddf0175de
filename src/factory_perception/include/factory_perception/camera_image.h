// The boundary every camera image crosses before OpenCV or libapriltag see it (ROS-free).
// A RawImage is what arrived (a sensor_msgs/Image, a decoded file); nothing in it is trusted.
#ifndef FACTORY_PERCEPTION_CAMERA_IMAGE_H
#define FACTORY_PERCEPTION_CAMERA_IMAGE_H

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace factory_perception
{
// Bad input to the AprilTag side of perception; the message names what is wrong and a fix.
class TagError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct RawImage
{
  int width = 0;
  int height = 0;
  std::size_t step = 0;  // [bytes] per row
  std::string encoding;  // sensor_msgs/image_encodings name
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // [bytes] readable at data
};

// mono8, mono16, rgb8, bgr8, rgba8, bgra8.
const std::vector<std::string>& supportedEncodings();
// Largest width or height accepted (a corrupt header must not allocate gigabytes).
constexpr int kMaxImageSide = 16384;

// "" if the image can be read; else what is wrong, e.g.
// "step 1000 bytes < width 640 x 3 bytes (rgb8)".
std::string checkImage(const RawImage& image);

// 8-bit grey / RGB copies of a checked image; TagError (with checkImage's text) otherwise.
cv::Mat toGray(const RawImage& image);
cv::Mat toRgb(const RawImage& image);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_CAMERA_IMAGE_H
