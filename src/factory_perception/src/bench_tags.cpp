// bench_tags [--frames N] [--seed S] [--json FILE]
// AprilTag localisation benchmark on synthetic frames (deterministic: fixed seeds), one core,
// the node's default settings (ar_localization.yaml):
//   1. ms per frame (detection + localisation of every tag; rendering not timed), 640x480 and
//      1280x720, 10 tags of 0.12 m on robots spread over a 5x3 workspace of 0.5 m cells;
//   2. localisation error against the camera's height (straight down);
//   3. localisation error against the camera's tilt (height 2.4 m, looking at the workspace).
// Prints tables (median and p95) and, with --json, writes them for plot_tag_bench (PNG chart).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "factory_perception/synthetic_camera.h"
#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_localizer.h"

namespace fp = factory_perception;

namespace
{
// The node's defaults (config/perception/ar_localization.yaml).
fp::TagDetectorSettings nodeDefaults()
{
  fp::TagDetectorSettings s;
  s.quad_decimate = 2.0;
  s.nthreads = 1;
  return s;
}

constexpr double kTagSize = 0.12;    // [m]
constexpr double kTagHeight = 0.12;  // [m] on the robot's top
constexpr double kCell = 0.5;        // [m]

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx)), hi = static_cast<std::size_t>(std::ceil(idx));
  return v[lo] + (v[hi] - v[lo]) * (idx - lo);
}

struct Scene
{
  std::vector<fp::SceneTag> tags;
  std::vector<fp::SceneBox> boxes;
};

// n robots on distinct cells of a W x H grid centred at (cx, cy), jittered +-5 cm, any yaw.
Scene robots(std::mt19937& rng, int n, int W, int H, double cx, double cy)
{
  std::vector<int> cells(W * H);
  for (int i = 0; i < W * H; ++i)
    cells[i] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), yaw(-M_PI, M_PI);
  Scene s;
  for (int i = 0; i < n && i < W * H; ++i)
  {
    const double x = cx + ((cells[i] % W) + 0.5 - W / 2.0) * kCell + jitter(rng);
    const double y = cy + ((cells[i] / W) + 0.5 - H / 2.0) * kCell + jitter(rng);
    const double a = yaw(rng);
    fp::SceneTag t;
    t.id = i;
    t.size = kTagSize;
    t.tag_in_map = fp::poseFromXyzRpy(x, y, kTagHeight, 0, 0, a);
    s.tags.push_back(t);
    fp::SceneBox b;
    b.pose_in_map = fp::poseFromXyzRpy(x, y, 0, 0, 0, a);
    b.height = kTagHeight - 0.002;
    s.boxes.push_back(b);
  }
  return s;
}

struct ErrorStats
{
  std::vector<double> position, yaw;  // [m], [rad]
  int expected = 0, localised = 0;
};

void localise(const fp::TagDetector& det, const fp::TagLocalizer& loc, const cv::Mat& gray, const Scene& s,
              ErrorStats& e)
{
  const auto found = det.detect(gray);
  for (const auto& d : found)
  {
    if (d.id < 0 || d.id >= static_cast<int>(s.tags.size()))
      continue;
    fp::TagMount m;
    m.id = d.id;
    m.size = kTagSize;
    m.z = kTagHeight;
    const auto r = loc.robotPose(d, m);
    if (!r.ok)
      continue;
    const cv::Vec3d truth = s.tags[d.id].tag_in_map.translation();
    e.position.push_back(std::hypot(r.pose.x - truth[0], r.pose.y - truth[1]));
    e.yaw.push_back(std::abs(factory_geometry::normalizeAngle(r.pose.yaw - fp::planarYaw(s.tags[d.id].tag_in_map))));
    ++e.localised;
  }
}

struct Timing
{
  std::string name;
  std::vector<double> ms;
  int tags = 0, frames = 0;
};

Timing timeFrames(const std::string& name, int width, int height, double f, int frames, unsigned seed)
{
  Timing t;
  t.name = name;
  const fp::CameraModel cam = fp::pinholeCamera(width, height, f);
  const cv::Affine3d optical = fp::poseFromXyzRpy(1.25, 0.75, 2.4, 0, M_PI / 2, M_PI / 2) * fp::opticalInBody();
  fp::SyntheticCameraSettings ss;
  ss.seed = seed;
  fp::SyntheticCamera render(cam, optical, ss);
  const fp::TagDetector det(nodeDefaults());
  const fp::TagLocalizer loc(cam, optical);
  std::mt19937 rng(seed);
  for (int i = 0; i < frames; ++i)
  {
    const Scene s = robots(rng, 10, 5, 3, 1.25, 0.75);
    cv::Mat gray;
    cv::cvtColor(render.render(s.boxes, s.tags, i / 15.0), gray, cv::COLOR_RGB2GRAY);
    ErrorStats e;
    const auto t0 = std::chrono::steady_clock::now();
    localise(det, loc, gray, s, e);
    const auto t1 = std::chrono::steady_clock::now();
    t.ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    t.tags += e.localised;
    ++t.frames;
  }
  return t;
}

struct Row
{
  double x = 0.0;  // height [m] or tilt [deg]
  ErrorStats e;
};

Row errorAt(double height, double tilt_deg, int frames, unsigned seed)
{
  Row row;
  const fp::CameraModel cam = fp::pinholeCamera(640, 480, 500);
  // Tilted about the workspace's x axis towards north, keeping the workspace centre in view.
  const double tilt = tilt_deg * M_PI / 180.0;
  const double cx = 1.25, cy = 0.75 - height * std::tan(tilt);
  const cv::Affine3d body = fp::poseFromXyzRpy(cx, cy, height, 0, M_PI / 2 - tilt, M_PI / 2);
  const cv::Affine3d optical = body * fp::opticalInBody();
  fp::SyntheticCameraSettings ss;
  ss.seed = seed;
  fp::SyntheticCamera render(cam, optical, ss);
  const fp::TagDetector det(nodeDefaults());
  const fp::TagLocalizer loc(cam, optical);
  std::mt19937 rng(seed);
  for (int i = 0; i < frames; ++i)
  {
    Scene all = robots(rng, 10, 5, 3, 1.25, 0.75);
    Scene s;  // only tags fully in view count as expected
    for (std::size_t k = 0; k < all.tags.size(); ++k)
    {
      s.tags.push_back(all.tags[k]);
      s.boxes.push_back(all.boxes[k]);
      if (render.inView(all.tags[k]))
        ++row.e.expected;
    }
    cv::Mat gray;
    cv::cvtColor(render.render(s.boxes, s.tags, i / 15.0), gray, cv::COLOR_RGB2GRAY);
    localise(det, loc, gray, s, row.e);
  }
  return row;
}

void printErrors(const char* what, const std::vector<Row>& rows)
{
  std::printf("%-10s %9s %11s %11s %11s %11s\n", what, "found", "pos med mm", "pos p95 mm", "yaw med deg",
              "yaw p95 deg");
  for (const auto& r : rows)
    std::printf("%-10.2f %4d/%-4d %11.2f %11.2f %11.3f %11.3f\n", r.x, r.e.localised, r.e.expected,
                1000 * percentile(r.e.position, 0.5), 1000 * percentile(r.e.position, 0.95),
                percentile(r.e.yaw, 0.5) * 180 / M_PI, percentile(r.e.yaw, 0.95) * 180 / M_PI);
}

void jsonRows(std::ofstream& out, const std::vector<Row>& rows)
{
  out << "[";
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const Row& r = rows[i];
    out << (i ? ", " : "") << "{\"x\": " << r.x << ", \"found\": " << r.e.localised
        << ", \"expected\": " << r.e.expected << ", \"pos_median_m\": " << percentile(r.e.position, 0.5)
        << ", \"pos_p95_m\": " << percentile(r.e.position, 0.95)
        << ", \"yaw_median_deg\": " << percentile(r.e.yaw, 0.5) * 180 / M_PI
        << ", \"yaw_p95_deg\": " << percentile(r.e.yaw, 0.95) * 180 / M_PI << "}";
  }
  out << "]";
}
}  // namespace

int main(int argc, char** argv)
{
  int frames = 100;
  unsigned seed = 1;
  std::string json;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if ((a == "--frames" || a == "--seed" || a == "--json") && i + 1 < argc)
    {
      const std::string v = argv[++i];
      if (a == "--json")
        json = v;
      else if (a == "--frames")
        frames = std::max(1, std::atoi(v.c_str()));
      else
        seed = static_cast<unsigned>(std::atoi(v.c_str()));
    }
    else
    {
      std::fprintf(stderr, "usage: bench_tags [--frames N] [--seed S] [--json FILE]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  cv::setNumThreads(1);  // one core, as the node runs
  const fp::TagDetectorSettings d = nodeDefaults();
  std::printf("bench_tags: %d frames per case, seed %u, %s, quad_decimate %.1f, refine_edges %d, nthreads %d, "
              "tags %.2f m at %.2f m height, cells %.1f m\n",
              frames, seed, d.family.c_str(), d.quad_decimate, d.refine_edges, d.nthreads, kTagSize, kTagHeight, kCell);
  std::printf("\n1. time per frame (detection + localisation), camera 2.4 m above a 5x3 workspace, 10 tags\n");
  std::vector<Timing> timings = { timeFrames("640x480", 640, 480, 500, frames, seed),
                                  timeFrames("1280x720", 1280, 720, 1000, frames, seed + 1) };
  std::printf("%-10s %9s %9s %9s %13s\n", "frame", "median ms", "p95 ms", "max ms", "tags/frame");
  for (const auto& t : timings)
    std::printf("%-10s %9.2f %9.2f %9.2f %13.2f\n", t.name.c_str(), percentile(t.ms, 0.5), percentile(t.ms, 0.95),
                percentile(t.ms, 1.0), static_cast<double>(t.tags) / t.frames);

  const int err_frames = std::max(1, frames / 4);
  std::vector<Row> by_height, by_tilt;
  for (double h : { 1.5, 2.0, 2.4, 3.0, 3.5, 4.0 })
  {
    Row r = errorAt(h, 0.0, err_frames, seed + 10);
    r.x = h;
    by_height.push_back(r);
  }
  for (double tilt : { 0.0, 10.0, 20.0, 30.0, 40.0 })
  {
    Row r = errorAt(2.4, tilt, err_frames, seed + 20);
    r.x = tilt;
    by_tilt.push_back(r);
  }
  std::printf("\n2. localisation error against camera height (640x480, f 500 px, straight down), %d frames each\n",
              err_frames);
  printErrors("height m", by_height);
  std::printf("\n3. localisation error against camera tilt (640x480, f 500 px, 2.4 m high), %d frames each\n",
              err_frames);
  printErrors("tilt deg", by_tilt);

  if (!json.empty())
  {
    std::ofstream out(json);
    if (!out)
    {
      std::fprintf(stderr, "bench_tags: cannot write %s\n", json.c_str());
      return 2;
    }
    out << "{\"frames\": " << frames << ", \"seed\": " << seed << ", \"timing\": [";
    for (std::size_t i = 0; i < timings.size(); ++i)
      out << (i ? ", " : "") << "{\"frame\": \"" << timings[i].name
          << "\", \"median_ms\": " << percentile(timings[i].ms, 0.5)
          << ", \"p95_ms\": " << percentile(timings[i].ms, 0.95)
          << ", \"tags_per_frame\": " << static_cast<double>(timings[i].tags) / timings[i].frames << "}";
    out << "], \"by_height\": ";
    jsonRows(out, by_height);
    out << ", \"by_tilt\": ";
    jsonRows(out, by_tilt);
    out << "}\n";
    std::printf("\nwrote %s\n", json.c_str());
  }
  return 0;
}
