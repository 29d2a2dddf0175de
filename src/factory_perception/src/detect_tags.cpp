// detect_tags IMAGE... [--family tag36h11] [--decimate D] [--sigma S] [--threads N]
// Offline check of a camera or a photo (no roscore): one line per detection on stdout,
//   ID x1 y1 x2 y2 x3 y3 x4 y4
// the corners in libapriltag's own order and pixel coordinates, unchanged. Full resolution by
// default (--decimate 1), so 20-pixel tags are found. With several images, a `# FILE: N tags`
// line goes to stderr before each one's detections. Exit 0; 2 if an image cannot be read or an
// argument is bad (one line on stderr each).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fstream>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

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
               "  prints `ID x1 y1 x2 y2 x3 y3 x4 y4` per tag (libapriltag's corner order and pixels)\n"
               "  --family    tag36h11 (default), tag25h9, tag16h5, tagStandard41h12\n"
               "  --decimate  quad detection at 1/D resolution; default 1 (full: small tags are found)\n"
               "  --sigma     Gaussian blur [px] before quad detection; default 0\n"
               "  --threads   default 1\n");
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
  s.max_hamming = 2;  // offline: report what libapriltag reports by default
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
      return usage(nullptr);
    if (a == "--family" || a == "--decimate" || a == "--sigma" || a == "--threads")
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
  const std::string bad = fp::checkSettings(s);
  if (!bad.empty())
    return usage(bad.c_str());
  fp::TagDetector detector(s);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // our one line says it
  int status = 0;
  for (const auto& path : images)
  {
    if (!std::ifstream(path))
    {
      std::fprintf(stderr, "detect_tags: %s: cannot open (no such file, or no permission)\n", path.c_str());
      status = 2;
      continue;
    }
    const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (gray.empty() || gray.type() != CV_8UC1)
    {
      std::fprintf(stderr,
                   "detect_tags: %s: cannot read the image (not an image format OpenCV decodes, or "
                   "truncated)\n",
                   path.c_str());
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
