#include "factory_perception/camera_image.h"
#include "factory_perception/printable.h"

#include <algorithm>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace factory_perception
{
namespace
{
struct EncodingInfo
{
  const char* name;
  int channels;
  int bytes_per_channel;
};

const EncodingInfo kEncodings[] = {
  { "mono8", 1, 1 }, { "mono16", 1, 2 }, { "rgb8", 3, 1 }, { "bgr8", 3, 1 }, { "rgba8", 4, 1 }, { "bgra8", 4, 1 },
};

const EncodingInfo* findEncoding(const std::string& name)
{
  for (const auto& e : kEncodings)
    if (name == e.name)
      return &e;
  return nullptr;
}

// A header over the caller's bytes (no copy); only after checkImage passed.
cv::Mat wrap(const RawImage& image, const EncodingInfo& e)
{
  const int type = CV_MAKETYPE(e.bytes_per_channel == 2 ? CV_16U : CV_8U, e.channels);
  return cv::Mat(image.height, image.width, type, const_cast<std::uint8_t*>(image.data), image.step);
}

const EncodingInfo& checked(const RawImage& image)
{
  const std::string problem = checkImage(image);
  if (!problem.empty())
    throw TagError(problem);
  return *findEncoding(image.encoding);
}
}  // namespace

const std::vector<std::string>& supportedEncodings()
{
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : kEncodings)
      n.push_back(e.name);
    return n;
  }();
  return names;
}

std::string checkImage(const RawImage& image)
{
  std::ostringstream out;
  const EncodingInfo* e = findEncoding(image.encoding);
  if (!e)
  {
    out << "encoding '" << printable(image.encoding) << "' is not supported; use one of";
    for (const auto& n : supportedEncodings())
      out << ' ' << n;
    return out.str();
  }
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxImageSide || image.height > kMaxImageSide)
  {
    out << "size " << image.width << "x" << image.height << " is not an image (each side 1.." << kMaxImageSide
        << " px)";
    return out.str();
  }
  const std::size_t row = static_cast<std::size_t>(image.width) * e->channels * e->bytes_per_channel;
  if (image.step < row)
  {
    out << "step " << image.step << " bytes < width " << image.width << " x " << e->channels * e->bytes_per_channel
        << " bytes (" << image.encoding << ")";
    return out.str();
  }
  if (e->bytes_per_channel == 2 && image.step % 2 != 0)
  {
    out << "step " << image.step << " bytes is odd for 16-bit " << image.encoding;
    return out.str();
  }
  // The last row needs only its pixels, not the whole step.
  const std::size_t needed = image.step * static_cast<std::size_t>(image.height - 1) + row;
  if (!image.data || image.size < needed)
  {
    out << "data holds " << (image.data ? image.size : 0) << " bytes, " << image.width << "x" << image.height << " "
        << image.encoding << " with step " << image.step << " needs " << needed;
    return out.str();
  }
  return "";
}

cv::Mat toGray(const RawImage& image)
{
  const EncodingInfo& e = checked(image);
  const cv::Mat in = wrap(image, e);
  cv::Mat out;
  const std::string& enc = image.encoding;
  if (enc == "mono8")
    out = in.clone();
  else if (enc == "mono16")
    in.convertTo(out, CV_8U, 1.0 / 256.0);
  else if (enc == "rgb8")
    cv::cvtColor(in, out, cv::COLOR_RGB2GRAY);
  else if (enc == "bgr8")
    cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
  else if (enc == "rgba8")
    cv::cvtColor(in, out, cv::COLOR_RGBA2GRAY);
  else
    cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
  return out;
}

cv::Mat toRgb(const RawImage& image)
{
  const EncodingInfo& e = checked(image);
  const cv::Mat in = wrap(image, e);
  cv::Mat out;
  const std::string& enc = image.encoding;
  if (enc == "rgb8")
    out = in.clone();
  else if (enc == "bgr8")
    cv::cvtColor(in, out, cv::COLOR_BGR2RGB);
  else if (enc == "rgba8")
    cv::cvtColor(in, out, cv::COLOR_RGBA2RGB);
  else if (enc == "bgra8")
    cv::cvtColor(in, out, cv::COLOR_BGRA2RGB);
  else
    cv::cvtColor(toGray(image), out, cv::COLOR_GRAY2RGB);
  return out;
}

}  // namespace factory_perception
