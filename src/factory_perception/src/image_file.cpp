#include "factory_perception/image_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "factory_perception/camera_image.h"

namespace factory_perception
{
namespace
{
// A file larger than this is not read at all: 16384 px a side of 8-bit grey is 256 MB, and
// compressed photos are far smaller.
constexpr std::uint64_t kMaxImageFileBytes = 256ull << 20;

std::uint32_t bigEndian(const std::uint8_t* p, int bytes)
{
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v = v << 8 | p[i];
  return v;
}

std::int64_t littleEndianSigned32(const std::uint8_t* p)
{
  const std::uint32_t v = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                          std::uint32_t(p[3]) << 24;
  return static_cast<std::int32_t>(v);
}

std::string pngHeader(const std::uint8_t* d, std::size_t n, ImageHeader* h)
{
  if (n < 24 || std::memcmp(d + 12, "IHDR", 4) != 0)
    return "PNG without its IHDR header (truncated?)";
  h->format = "png";
  const std::uint32_t w = bigEndian(d + 16, 4), hh = bigEndian(d + 20, 4);
  h->width = int(std::min<std::uint32_t>(w, 1u << 30));
  h->height = int(std::min<std::uint32_t>(hh, 1u << 30));
  return "";
}

// The markers up to the first frame header (SOFn) give the size; libjpeg reads the same.
std::string jpegHeader(const std::uint8_t* d, std::size_t n, ImageHeader* h)
{
  std::size_t at = 2;
  while (at + 4 <= n)
  {
    if (d[at] != 0xFF)
      return "JPEG with a broken marker sequence before its frame header";
    const std::uint8_t marker = d[at + 1];
    if (marker == 0xFF)
    {
      ++at;  // fill byte
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8))
    {
      at += 2;
      continue;
    }
    const std::size_t length = bigEndian(d + at + 2, 2);
    if (length < 2)
      return "JPEG with a broken marker sequence before its frame header";
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof)
    {
      if (at + 9 > n)
        break;
      h->format = "jpeg";
      h->height = int(bigEndian(d + at + 5, 2));
      h->width = int(bigEndian(d + at + 7, 2));
      if (h->height == 0)
        return "JPEG whose height is given after the scan (DNL marker), not supported";
      return "";
    }
    if (marker == 0xDA || marker == 0xD9)
      return "JPEG without a frame header before its scan";
    at += 2 + length;
  }
  return "JPEG without its frame header (truncated?)";
}

std::string pnmHeader(const std::uint8_t* d, std::size_t n, ImageHeader* h)
{
  std::size_t at = 2;
  long values[2] = { 0, 0 };
  for (long& v : values)
  {
    while (at < n && (std::isspace(d[at]) || d[at] == '#'))
    {
      if (d[at] == '#')
        while (at < n && d[at] != '\n')
          ++at;
      else
        ++at;
    }
    if (at >= n || !std::isdigit(d[at]))
      return "PGM/PPM header without its width and height";
    for (int digits = 0; at < n && std::isdigit(d[at]); ++at)
      if (++digits <= 9)
        v = v * 10 + (d[at] - '0');
      else
        v = 1 << 30;
  }
  h->format = "pnm";
  h->width = int(values[0]);
  h->height = int(values[1]);
  return "";
}

std::string bmpHeader(const std::uint8_t* d, std::size_t n, ImageHeader* h)
{
  if (n < 26)
    return "BMP without its header (truncated?)";
  const std::int64_t w = littleEndianSigned32(d + 18), hh = littleEndianSigned32(d + 22);
  h->format = "bmp";
  h->width = int(std::max<std::int64_t>(-1, std::min<std::int64_t>(w, 1 << 30)));
  h->height = int(std::min<std::int64_t>(hh < 0 ? -hh : hh, 1 << 30));  // negative: rows top-down
  return "";
}

// Redirects file descriptor 2 while a decoder runs: libpng and libjpeg print their warnings
// and errors there themselves. What they printed is the reason, and it never reaches stderr.
class StderrCapture
{
public:
  StderrCapture()
  {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(2) : -1;
    if (saved_ >= 0)
      ::dup2(::fileno(file_), 2);
  }
  ~StderrCapture() { finish(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // The first line printed (trimmed), "" if nothing.
  std::string finish()
  {
    std::string text;
    if (saved_ >= 0)
    {
      std::fflush(stderr);
      ::dup2(saved_, 2);
      ::close(saved_);
      saved_ = -1;
      std::rewind(file_);
      char buffer[512] = {};
      const std::size_t got = std::fread(buffer, 1, sizeof(buffer) - 1, file_);
      text.assign(buffer, got);
    }
    if (file_)
    {
      std::fclose(file_);
      file_ = nullptr;
    }
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
      return "";
    text = text.substr(first, text.find_first_of("\r\n", first) - first);
    return text;
  }

private:
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

const char* kFormats = "PNG, JPEG, PGM/PPM or BMP";
}  // namespace

std::string readImageHeader(const std::uint8_t* data, std::size_t size, ImageHeader* header)
{
  ImageHeader h;
  std::string problem;
  if (size >= 8 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0)
    problem = pngHeader(data, size, &h);
  else if (size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF)
    problem = jpegHeader(data, size, &h);
  else if (size >= 3 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6' && std::isspace(data[2]))
    problem = pnmHeader(data, size, &h);
  else if (size >= 2 && data[0] == 'B' && data[1] == 'M')
    problem = bmpHeader(data, size, &h);
  else
    problem = std::string("not an image this reads (") + kFormats + ")";
  if (problem.empty())
    *header = h;
  return problem;
}

std::string checkImageEnd(const ImageHeader& header, const std::uint8_t* data, std::size_t size)
{
  const auto* end = data + size;
  if (header.format == "png")
  {
    static const std::uint8_t iend[] = { 'I', 'E', 'N', 'D' };
    if (std::search(data, end, iend, iend + 4) == end)
      return "truncated PNG (no IEND chunk at its end)";
  }
  else if (header.format == "jpeg")
  {
    // 0xFF 0xD9 cannot occur inside entropy-coded data (0xFF is stuffed), so the first one
    // after the first scan marker ends the image; an EXIF thumbnail comes before it.
    static const std::uint8_t sos[] = { 0xFF, 0xDA }, eoi[] = { 0xFF, 0xD9 };
    const auto* scan = std::search(data, end, sos, sos + 2);
    if (scan == end || std::search(scan, end, eoi, eoi + 2) == end)
      return "truncated JPEG (no end-of-image marker after its scan)";
  }
  return "";
}

bool decodeGrayImage(const std::uint8_t* data, std::size_t size, int min_side, cv::Mat* gray, std::string* error)
{
  ImageHeader h;
  std::string problem = readImageHeader(data, size, &h);
  std::ostringstream out;
  if (problem.empty() &&
      (h.width < min_side || h.height < min_side || h.width > kMaxImageSide || h.height > kMaxImageSide))
  {
    out << h.format << " of " << h.width << "x" << h.height << " px; each side must be " << min_side << ".."
        << kMaxImageSide << " px";
    if (h.width >= 1 && h.height >= 1 && (h.width < min_side || h.height < min_side))
      out << " (smaller images crash libapriltag at this decimation)";
    problem = out.str();
  }
  if (problem.empty())
    problem = checkImageEnd(h, data, size);
  if (problem.empty())
  {
    cv::Mat decoded;
    std::string said;
    {
      StderrCapture capture;
      try
      {
        decoded = cv::imdecode(cv::Mat(1, int(size), CV_8UC1, const_cast<std::uint8_t*>(data)), cv::IMREAD_GRAYSCALE);
      }
      catch (const cv::Exception& e)
      {
        decoded.release();
        said = e.what();
      }
      const std::string printed = capture.finish();
      if (said.empty())
        said = printed;
    }
    const bool sized = (decoded.cols == h.width && decoded.rows == h.height) ||
                       (decoded.cols == h.height && decoded.rows == h.width);  // EXIF rotation
    if (!said.empty())
      problem = "the " + h.format + " decoder reported: " + said.substr(0, 200) + " (corrupt or truncated file)";
    else if (decoded.empty() || decoded.type() != CV_8UC1 || !sized)
      problem = "the " + h.format + " data does not decode (corrupt or truncated file)";
    else
      *gray = decoded;
  }
  if (!problem.empty())
  {
    *error = problem;
    return false;
  }
  return true;
}

bool readGrayImage(const std::string& path, int min_side, cv::Mat* gray, std::string* error)
{
  struct stat info;
  std::ifstream in(path, std::ios::binary);
  if (!in || ::stat(path.c_str(), &info) != 0)
  {
    *error = path + ": cannot open (no such file, or no permission)";
    return false;
  }
  if (!S_ISREG(info.st_mode) || std::uint64_t(info.st_size) > kMaxImageFileBytes)
  {
    *error = path + ": not an image file (" + (S_ISREG(info.st_mode) ? "over 256 MB" : "a directory or a device") +
             "); give a " + kFormats + " file";
    return false;
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(info.st_size));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  bytes.resize(std::size_t(in.gcount()));
  if (!decodeGrayImage(bytes.data(), bytes.size(), min_side, gray, error))
  {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace factory_perception
