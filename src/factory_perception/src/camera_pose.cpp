#include <factory_perception/camera_pose.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace factory_perception
{
std::array<double, 3> RigidTransform::apply(const std::array<double, 3>& p) const
{
  return { r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + t[0], r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + t[1],
           r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + t[2] };
}

RigidTransform toTransform(const CameraPose& p)
{
  const double cr = std::cos(p.roll), sr = std::sin(p.roll);
  const double cp = std::cos(p.pitch), sp = std::sin(p.pitch);
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw);
  RigidTransform t;
  // Rz(yaw) * Ry(pitch) * Rx(roll)
  t.r = { cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,  //
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,  //
          -sp,
          cp * sr,
          cp * cr };
  t.t = { p.x, p.y, p.z };
  return t;
}

CameraPose toPose(const RigidTransform& t)
{
  CameraPose p;
  p.x = t.t[0];
  p.y = t.t[1];
  p.z = t.t[2];
  p.pitch = std::asin(std::max(-1.0, std::min(1.0, -t.r[6])));
  if (std::fabs(t.r[6]) < 1.0 - 1e-9)
  {
    p.roll = std::atan2(t.r[7], t.r[8]);
    p.yaw = std::atan2(t.r[3], t.r[0]);
  }
  else  // gimbal lock: roll and yaw share one axis; put it all into yaw
  {
    p.roll = 0.0;
    p.yaw = std::atan2(-t.r[1], t.r[4]);
  }
  return p;
}

RigidTransform compose(const RigidTransform& a, const RigidTransform& b)
{
  RigidTransform c;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      c.r[i * 3 + j] = a.r[i * 3] * b.r[j] + a.r[i * 3 + 1] * b.r[3 + j] + a.r[i * 3 + 2] * b.r[6 + j];
    c.t[i] = a.r[i * 3] * b.t[0] + a.r[i * 3 + 1] * b.t[1] + a.r[i * 3 + 2] * b.t[2] + a.t[i];
  }
  return c;
}

CameraPose poseFromQuaternion(double x, double y, double z, double qx, double qy, double qz, double qw)
{
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (n > 0.0)
  {
    qx /= n;
    qy /= n;
    qz /= n;
    qw /= n;
  }
  RigidTransform t;
  t.r = { 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw),     2 * (qx * qz + qy * qw),  //
          2 * (qx * qy + qz * qw),     1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),  //
          2 * (qx * qz - qy * qw),     2 * (qy * qz + qx * qw),     1 - 2 * (qx * qx + qy * qy) };
  t.t = { x, y, z };
  return toPose(t);
}

CameraPose opticalFromBody(const CameraPose& body)
{
  CameraPose optical_in_body;
  optical_in_body.roll = -M_PI / 2;
  optical_in_body.yaw = -M_PI / 2;
  return toPose(compose(toTransform(body), toTransform(optical_in_body)));
}

double translationBetween(const CameraPose& a, const CameraPose& b)
{
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

double rotationBetween(const CameraPose& a, const CameraPose& b)
{
  const RigidTransform ta = toTransform(a), tb = toTransform(b);
  double trace = 0.0;  // trace(Ra^T Rb)
  for (int i = 0; i < 9; ++i)
    trace += ta.r[i] * tb.r[i];
  return std::acos(std::max(-1.0, std::min(1.0, (trace - 1.0) / 2.0)));
}

std::string formatPose(const CameraPose& p)
{
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%.4f %.4f %.4f %.4f %.4f %.4f", p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
  return buffer;
}

std::string checkIntrinsics(const PinholeIntrinsics& k)
{
  char buffer[200];
  if (k.width == 0 || k.height == 0)
    return "camera size 0x0: width and height must be positive";
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy))
  {
    std::snprintf(buffer, sizeof buffer, "focal lengths fx %g, fy %g: must be positive pixels", k.fx, k.fy);
    return buffer;
  }
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    return "principal point is not finite";
  return "";
}

}  // namespace factory_perception
