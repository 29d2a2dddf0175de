#include <factory_perception/synthetic_scene.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace factory_perception
{
namespace
{
// Smallest t > 0 at which o + t d enters the box, or +inf.
double hitBox(const SceneBox& b, const double o[3], const double d[3])
{
  const double lo[3] = { b.min_x, b.min_y, b.min_z }, hi[3] = { b.max_x, b.max_y, b.max_z };
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
  {
    if (std::fabs(d[i]) < 1e-12)
    {
      if (o[i] < lo[i] || o[i] > hi[i])
        return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (lo[i] - o[i]) / d[i], tb = (hi[i] - o[i]) / d[i];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1)
      return std::numeric_limits<double>::infinity();
  }
  return t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

double hitCylinder(const SceneCylinder& c, const double o[3], const double d[3])
{
  double best = std::numeric_limits<double>::infinity();
  const double ox = o[0] - c.x, oy = o[1] - c.y;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a > 1e-12)
  {
    const double b = 2 * (ox * d[0] + oy * d[1]), cc = ox * ox + oy * oy - c.radius * c.radius;
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0)
    {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o[2] + t * d[2];
      if (t > 0 && z >= 0 && z <= c.height)
        best = t;
    }
  }
  if (std::fabs(d[2]) > 1e-12)  // the top
  {
    const double t = (c.height - o[2]) / d[2];
    const double x = ox + t * d[0], y = oy + t * d[1];
    if (t > 0 && x * x + y * y <= c.radius * c.radius)
      best = std::min(best, t);
  }
  return best;
}
}  // namespace

XyzCloud renderScene(const SyntheticScene& scene, const CameraPose& optical_pose, const PinholeIntrinsics& k,
                     const SensorModel& sensor)
{
  const RigidTransform pose = toTransform(optical_pose);
  const double o[3] = { pose.t[0], pose.t[1], pose.t[2] };
  std::mt19937 rng(sensor.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();

  XyzCloud cloud;
  cloud.width = k.width;
  cloud.height = k.height;
  cloud.xyz.assign(std::size_t(k.width) * k.height * 3, nan);
  for (std::uint32_t v = 0; v < k.height; ++v)
  {
    for (std::uint32_t u = 0; u < k.width; ++u)
    {
      // optical ray with z = 1, so the hit parameter is the depth z
      const double ray[3] = { (u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0 };
      const double d[3] = { pose.r[0] * ray[0] + pose.r[1] * ray[1] + pose.r[2],
                            pose.r[3] * ray[0] + pose.r[4] * ray[1] + pose.r[5],
                            pose.r[6] * ray[0] + pose.r[7] * ray[1] + pose.r[8] };
      double t = std::numeric_limits<double>::infinity();
      if (scene.floor && d[2] < -1e-12)
        t = -o[2] / d[2];
      for (const SceneBox& b : scene.boxes)
        t = std::min(t, hitBox(b, o, d));
      for (const SceneCylinder& c : scene.cylinders)
        t = std::min(t, hitCylinder(c, o, d));
      // every pixel draws the same random numbers, so a scene change moves no other pixel's noise
      const double noise = gauss(rng), drop = uniform(rng);
      if (!(t >= sensor.min_range && t <= sensor.max_range) || drop < sensor.dropout)
        continue;
      double z = t + sensor.depth_noise * t * t * noise;
      if (sensor.disparity_step > 0.0)
      {
        const double fb = k.fx * sensor.baseline;
        const double disparity = std::round(fb / std::max(z, 1e-3) / sensor.disparity_step) * sensor.disparity_step;
        z = fb / std::max(disparity, sensor.disparity_step);
      }
      float* p = &cloud.xyz[(std::size_t(v) * k.width + u) * 3];
      p[0] = static_cast<float>(ray[0] * z);
      p[1] = static_cast<float>(ray[1] * z);
      p[2] = static_cast<float>(z);
    }
  }
  return cloud;
}

}  // namespace factory_perception
