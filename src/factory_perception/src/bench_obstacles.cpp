// bench_obstacles: milliseconds per 640x480 cloud through the obstacle library with the node's
// defaults, on synthetic Kinect v1 frames of team1 of the toy factory (floor, the scenario's
// box, three obstacles, two robots, depth noise 2.85e-3 z^2, 1/8 px disparity terraces,
// 1 % dropouts; fixed seeds).
// Single-threaded (PCL's filters are); pin it to one core: taskset -c 0 rosrun ...
//   rosrun factory_perception bench_obstacles [--frames N] [--json FILE]
// `rosrun factory_perception plot_bench_obstacles FILE.json OUT.png` draws the JSON.
#include "obstacle_scene.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include <sys/utsname.h>
#include <unistd.h>

using namespace factory_perception;
using namespace factory_perception::test;

namespace
{
double percentile(std::vector<double> v, double p)
{
  std::sort(v.begin(), v.end());
  const double i = p * (v.size() - 1);
  const std::size_t lo = std::size_t(i), hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (i - lo);
}

std::string loadAverage()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}
}  // namespace

int main(int argc, char** argv)
{
  int frames = 300;
  std::string json;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc)
      json = argv[++i];
    else
    {
      std::fprintf(stderr, "usage: bench_obstacles [--frames N] [--json FILE]\n");
      return 2;
    }
  }
  if (frames < 10)
  {
    std::fprintf(stderr, "bench_obstacles: --frames %d: use 10 or more\n", frames);
    return 2;
  }
  const TeamWorkspace ws = toyTeam();
  SyntheticScene scene = sceneWith(ws, { boxInCell(ws, Cell{ 2, 3 }, 0.15, 0.03), boxInCell(ws, Cell{ 4, 1 }, 0.2, 0.1),
                                         boxInCell(ws, Cell{ 5, 3 }, 0.25, 0.2) });
  scene.cylinders = { SceneCylinder{ 0.25, 0.75, 0.15, 0.35 }, SceneCylinder{ 0.75, 0.25, 0.15, 0.35 } };
  const std::vector<RobotFootprint> robots = { { "w1", 0.25, 0.75, 0.15 }, { "d1", 0.75, 0.25, 0.15 } };
  std::printf("bench_obstacles: rendering 10 synthetic 640x480 Kinect frames (seeds 1..10)\n");
  std::vector<XyzCloud> clouds;
  for (std::uint32_t seed = 1; seed <= 10; ++seed)
    clouds.push_back(render(scene, seed));

  ObstacleDetector detector(ws, ObstacleDetectorSettings());
  std::vector<double> total, read, transform, crop, columns, cells;
  double first_ms = 0.0;
  for (int i = 0; i < frames + 1; ++i)
  {
    const FrameResult r = detector.process(clouds[i % clouds.size()].view(), kinectOptical(), robots,
                                           "team1/kinect_optical_frame");
    if (!r.ok)
    {
      std::fprintf(stderr, "bench_obstacles: frame %d rejected: %s\n", i, r.error.c_str());
      return 1;
    }
    if (i == 0)  // the floor fit and the expected counts: paid once for a fixed camera
    {
      first_ms = r.timings.total;
      continue;
    }
    total.push_back(r.timings.total);
    read.push_back(r.timings.read);
    transform.push_back(r.timings.transform);
    crop.push_back(r.timings.crop);
    columns.push_back(r.timings.columns);
    cells.push_back(r.timings.cells);
    if ((i % 100) == 0)
      std::fprintf(stderr, "  %d/%d frames\n", i, frames);
  }
  utsname u;
  uname(&u);
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const double median = percentile(total, 0.5), p95 = percentile(total, 0.95);
  std::printf("machine: %s %s, %ld cores online; load average %s (shared machine: noisy)\n", u.sysname, u.machine,
              sysconf(_SC_NPROCESSORS_ONLN), loadAverage().c_str());
  std::printf("settings: node defaults (column %.2f m, min height %.3f m, N %d, M %d), %zu points per cloud\n",
              detector.settings().column_size, detector.settings().min_height, detector.settings().frames_to_occupy,
              detector.settings().frames_to_free, clouds[0].xyz.size() / 3);
  std::printf("first frame (floor fit + expected counts): %.2f ms\n", first_ms);
  std::printf("%d frames:   median %.2f ms   p95 %.2f ms   mean %.2f ms   max %.2f ms   (target: median < 15 ms)\n",
              frames, median, p95, std::accumulate(total.begin(), total.end(), 0.0) / total.size(),
              *std::max_element(total.begin(), total.end()));
  std::printf("stage medians [ms]: read %.2f | transform %.2f | crop %.2f | columns %.2f | cells %.2f\n",
              percentile(read, 0.5), percentile(transform, 0.5), percentile(crop, 0.5), percentile(columns, 0.5),
              percentile(cells, 0.5));
  std::printf("occupied: %zu perceived cell(s), floor fits %d\n", detector.perceivedCells().size(),
              detector.floor().fits);
  if (!json.empty())
  {
    std::ofstream out(json);
    out << "{\"benchmark\": \"obstacles\", \"frames\": " << frames << ", \"median_ms\": " << median
        << ", \"p95_ms\": " << p95 << ", \"first_frame_ms\": " << first_ms
        << ", \"stages_median_ms\": {\"read\": " << percentile(read, 0.5)
        << ", \"transform\": " << percentile(transform, 0.5) << ", \"crop\": " << percentile(crop, 0.5)
        << ", \"columns\": " << percentile(columns, 0.5) << ", \"cells\": " << percentile(cells, 0.5)
        << "}, \"load_average\": \"" << loadAverage() << "\", \"frames_ms\": [";
    for (std::size_t i = 0; i < total.size(); ++i)
      out << (i ? ", " : "") << total[i];
    out << "]}\n";
    if (!out)
    {
      std::fprintf(stderr, "bench_obstacles: cannot write %s\n", json.c_str());
      return 2;
    }
  }
  return 0;
}
