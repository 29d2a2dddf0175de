// detect_tags IMAGE... [--family tag36h11] [--decimate D] [--sigma S] [--threads N]
//   [--max-hamming B] [--min-margin M]
// Offline check of a camera or a photo (no roscore): one line per detection on stdout,
//   ID x1 y1 x2 y2 x3 y3 x4 y4
// the corners in libapriltag's own order and pixel coordinates, unchanged. Full resolution by
// default (--decimate 1), so 20-pixel tags are found. With several images, a `# FILE: N tags`
// line goes to stderr before each one's detections. Exit 0; 2 if an image cannot be read or an
// argument is bad (one line on stderr each). Images are read by image_file.h: the size from the
// header is checked before decoding, truncated files and decoder warnings are refused.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>

#include "factory_perception/image_file.h"
#include "factory_perception/tag_detector.h"

namespace fp = factory_perception;

namespace
{
int usage(const char* error)
{
  if (error)
    std::fprintf(stderr, "detect_tags: %s\n", error);
  std::fprintf(error ? stderr : stdout,
               "usage: detect_tags IMAGE... [--family FAMILY] [--decimate D] [--sigma S] [--threads N]\n"
               "                   [--max-hamming B] [--min-margin M]\n"
               "  prints `ID x1 y1 x2 y2 x3 y3 x4 y4` per tag (libapriltag's corner order and pixels)\n"
               "  --family    tag36h11 (default), tag25h9, tag16h5, tagStandard41h12\n"
               "  --decimate  quad detection at 1/D resolution; default 1 (full: small tags are found)\n"
               "  --sigma     Gaussian blur [px] before quad detection; default 0\n"
               "  --threads   default 1\n"
               "  --max-hamming  bits the decoder may correct, 0..2; default per family (tag16h5 0)\n"
               "  --min-margin   detections with a lower decision margin are dropped; default per family\n"
               "  PNG, JPEG, PGM/PPM or BMP images, each side up to 16384 px\n");
  return error ? 2 : 0;
}

bool number(const char* text, double& out)
{
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end && *end == '\0' && end != text;
}
}  // namespace

int main(int argc, char** argv)
{
  fp::TagDetectorSettings s;
  s.quad_decimate = 1.0;
  double max_hamming = -1.0, min_margin = -1.0;  // < 0: the family's default
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
      return usage(nullptr);
    if (a == "--family" || a == "--decimate" || a == "--sigma" || a == "--threads" || a == "--max-hamming" ||
        a == "--min-margin")
    {
      if (i + 1 >= argc)
        return usage((a + " needs a value").c_str());
      const char* v = argv[++i];
      double d = 0.0;
      if (a == "--family")
        s.family = v;
      else if (!number(v, d))
        return usage((a + " " + v + ": not a number").c_str());
      else if (a == "--decimate")
        s.quad_decimate = d;
      else if (a == "--sigma")
        s.quad_sigma = d;
      else if (a == "--max-hamming")
      {
        if (d != std::floor(d) || d < 0.0)
          return usage((a + " " + v + ": not a whole number 0..2").c_str());
        max_hamming = d;
      }
      else if (a == "--min-margin")
      {
        if (!(d >= 0.0))
          return usage((a + " " + v + ": must be >= 0").c_str());
        min_margin = d;
      }
      else
        s.nthreads = static_cast<int>(d);
    }
    else if (!a.empty() && a[0] == '-')
      return usage(("unknown option " + a).c_str());
    else
      images.push_back(a);
  }
  if (images.empty())
    return usage("no image given");
  const fp::FamilyDecoding decoding = fp::familyDecoding(s.family);
  s.max_hamming = max_hamming >= 0.0 ? int(std::min(max_hamming, 99.0)) : decoding.max_hamming;
  s.min_decision_margin = min_margin >= 0.0 ? min_margin : decoding.min_decision_margin;
  const std::string bad = fp::checkSettings(s);
  if (!bad.empty())
    return usage(bad.c_str());
  fp::TagDetector detector(s);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // our one line says it
  int status = 0;
  for (const auto& path : images)
  {
    cv::Mat gray;
    std::string error;
    if (!fp::readGrayImage(path, detector.minimumImageSide(), &gray, &error))
    {
      std::fprintf(stderr, "detect_tags: %s\n", error.c_str());
      status = 2;
      continue;
    }
    const std::vector<fp::TagDetection> found = detector.detect(gray);
    if (images.size() > 1)
      std::fprintf(stderr, "# %s: %zu tags\n", path.c_str(), found.size());
    for (const auto& d : found)
    {
      std::printf("%d", d.id);
      for (const auto& c : d.corners)
        std::printf(" %.4f %.4f", c.x, c.y);
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  return status;
}
