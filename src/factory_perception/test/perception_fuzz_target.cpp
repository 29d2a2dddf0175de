// perception_fuzz_target: the perception inputs' checks, driven by the fuzz harnesses of
// src/factory_planning/test/fuzzers.py over stdin/stdout (one process for many inputs).
//
// Request: a kind byte, a little-endian uint32 length, that many payload bytes.
//   'p' PCD file bytes: written to a temporary file, readPcd, then the obstacle detector
//   'i' image file bytes: decodeGrayImage (tag detector's minimum side), then detection
//   'c' a PointCloud2 as packed by fuzzers.py: the node's path (checkCloudLayout, process)
//   'm' a sensor_msgs/Image as packed by fuzzers.py: checkInput, then detection
//   's' a seed: a small organised cloud written as binary_compressed PCD (payload ignored)
// Answer: `A|R <peak rss kB> <n>\n` and n bytes (what was accepted, or the refusal), or for
// 's' the PCD bytes. Anything on stderr is a library talking past our one-line errors.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <factory_perception/image_file.h>
#include <factory_perception/obstacle_detector.h>
#include <factory_perception/pcd_cloud.h>
#include <factory_perception/tag_detector.h>

#include "obstacle_scene.h"

namespace fp = factory_perception;

namespace
{
long peakRssKb()
{
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

void answer(char verdict, const std::string& text)
{
  std::printf("%c %ld %zu\n", verdict, peakRssKb(), text.size());
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

// Reads little-endian fields from a packed message; false once past the end.
struct Reader
{
  const std::vector<std::uint8_t>& b;
  std::size_t at = 0;
  bool ok = true;
  std::uint32_t u32()
  {
    if (at + 4 > b.size())
      return ok = false, 0;
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = v << 8 | b[at + i];
    at += 4;
    return v;
  }
  std::uint8_t u8()
  {
    if (at + 1 > b.size())
      return ok = false, 0;
    return b[at++];
  }
  std::string text()
  {
    const std::uint32_t n = u32();
    if (!ok || at + n > b.size())
      return ok = false, "";
    std::string s(b.begin() + at, b.begin() + at + n);
    at += n;
    return s;
  }
};

std::string detected(const fp::TagDetector& detector, const cv::Mat& gray)
{
  return std::to_string(gray.cols) + "x" + std::to_string(gray.rows) + " " +
         std::to_string(detector.detect(gray).size()) + " tags";
}

std::string processed(const fp::CloudView& view)
{
  fp::ObstacleDetectorSettings s;
  s.cloud_width = 0;
  s.cloud_height = 0;
  s.fit_floor = false;
  fp::ObstacleDetector detector(fp::test::toyTeam(), s);
  const fp::FrameResult r = detector.process(view, fp::CameraPose{ 1.25, 0.75, 2.0, 0.0, M_PI / 2, 0.0 }, {});
  return r.ok ? "ok " + std::to_string(r.finite_points) + " points" : "refused: " + r.error;
}
}  // namespace

int main()
{
  fp::TagDetectorSettings ts;
  ts.quad_decimate = 1.0;
  const fp::TagDetector tags(ts);
  const std::string pcd = "/tmp/perception_fuzz_" + std::to_string(::getpid()) + ".pcd";
  for (;;)
  {
    unsigned char head[5];
    if (std::fread(head, 1, 5, stdin) != 5)
      break;
    const std::uint32_t n = std::uint32_t(head[1]) | std::uint32_t(head[2]) << 8 | std::uint32_t(head[3]) << 16 |
                            std::uint32_t(head[4]) << 24;
    std::vector<std::uint8_t> bytes(n);
    if (n && std::fread(bytes.data(), 1, n, stdin) != n)
      break;
    std::string error;
    try
    {
      if (head[0] == 'p')
      {
        std::ofstream(pcd, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), n);
        fp::OwnedCloud cloud;
        if (!fp::readPcd(pcd, &cloud, &error))
          answer('R', error);
        else
        {
          const fp::CloudView v = cloud.view();
          const std::string bad = fp::checkCloudLayout(v, fp::CloudExpectation{ 0, 0, "" }, nullptr);
          answer('A', std::to_string(v.width) + "x" + std::to_string(v.height) + " step " +
                          std::to_string(v.point_step) + " bytes " + std::to_string(v.size) + " " +
                          (bad.empty() ? processed(v) : "layout: " + bad));
        }
      }
      else if (head[0] == 'i')
      {
        cv::Mat gray;
        if (!fp::decodeGrayImage(bytes.data(), bytes.size(), tags.minimumImageSide(), &gray, &error))
          answer('R', error);
        else
          answer('A', detected(tags, gray));
      }
      else if (head[0] == 'c')
      {
        Reader r{ bytes };
        fp::CloudView v;
        v.width = r.u32();
        v.height = r.u32();
        v.point_step = r.u32();
        v.row_step = r.u32();
        v.is_bigendian = r.u8() != 0;
        const std::uint32_t fields = r.u32();
        for (std::uint32_t i = 0; r.ok && i < fields && i < 64; ++i)
        {
          fp::CloudField f;
          f.name = r.text();
          f.offset = r.u32();
          f.datatype = r.u8();
          f.count = r.u32();
          v.fields.push_back(f);
        }
        const std::string data = r.text();
        v.data = reinterpret_cast<const std::uint8_t*>(data.data());
        v.size = data.size();
        if (!r.ok)
          answer('R', "packing: message cut short");
        else
        {
          const std::string result = processed(v);
          answer(result.compare(0, 2, "ok") == 0 ? 'A' : 'R', result);
        }
      }
      else if (head[0] == 'm')
      {
        Reader r{ bytes };
        fp::RawImage image;
        image.width = static_cast<int>(r.u32());
        image.height = static_cast<int>(r.u32());
        image.step = r.u32();
        image.encoding = r.text();
        const std::string data = r.text();
        image.data = reinterpret_cast<const std::uint8_t*>(data.data());
        image.size = data.size();
        if (!r.ok)
          answer('R', "packing: message cut short");
        else
        {
          const fp::DetectionResult d = tags.detect(image);
          answer(d.ok ? 'A' : 'R', d.ok ? std::to_string(d.detections.size()) + " tags" : d.error);
        }
      }
      else if (head[0] == 's')
      {
        fp::XyzCloud cloud;
        cloud.width = 32;
        cloud.height = 24;
        cloud.frame_id = "kinect_optical";
        for (std::uint32_t i = 0; i < cloud.width * cloud.height; ++i)
          for (float c : { 0.01f * (i % 32), 0.01f * (i / 32), 2.0f + 0.001f * i })
            cloud.xyz.push_back(c);
        fp::writePcd(pcd, cloud.view(), &error);
        std::ifstream in(pcd, std::ios::binary);
        std::ostringstream all;
        all << in.rdbuf();
        answer('A', all.str());
      }
      else
        answer('R', "unknown kind");
    }
    catch (const std::bad_alloc&)
    {
      answer('X', "std::bad_alloc: a declared size was allocated");
    }
    catch (const std::exception& e)
    {
      answer('X', std::string("exception: ") + e.what());
    }
  }
  std::remove(pcd.c_str());
  return 0;
}
