#include "factory_drivers/omni_kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace factory_drivers
{
using factory_geometry::normalizeAngle;
using factory_geometry::Twist2D;

OmniKinematics::OmniKinematics(const OmniSettings& s) : settings_(s)
{
  if (!(s.wheel_radius > 0.0) || !(s.base_radius > 0.0) || !(s.gear_ratio > 0.0))
    throw std::invalid_argument("omniwheel kinematics: wheel_radius, base_radius and gear_ratio must be > 0 (got " +
                                std::to_string(s.wheel_radius) + ", " + std::to_string(s.base_radius) + ", " +
                                std::to_string(s.gear_ratio) + ")");
  for (int i = 0; i < 3; ++i)
  {
    if (s.motor_signs[i] != 1 && s.motor_signs[i] != -1)
      throw std::invalid_argument("omniwheel kinematics: motor_signs[" + std::to_string(i) + "] is " +
                                  std::to_string(s.motor_signs[i]) + "; use 1 or -1");
    const double k = s.motor_signs[i] * s.gear_ratio / s.wheel_radius;
    forward_[i][0] = -std::sin(s.wheel_angles[i]) * k;
    forward_[i][1] = std::cos(s.wheel_angles[i]) * k;
    forward_[i][2] = s.base_radius * k;
  }
  const double(&m)[3][3] = forward_;
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (std::fabs(det) < 1e-9)
    throw std::invalid_argument("omniwheel kinematics: wheel_angles give a singular layout (two wheels parallel?); "
                                "use e.g. [0, 120, 240] degrees");
  inverse_[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  inverse_[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inverse_[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inverse_[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  inverse_[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inverse_[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inverse_[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  inverse_[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inverse_[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
}

std::array<double, 3> OmniKinematics::motorSpeeds(const Twist2D& b) const
{
  std::array<double, 3> w;
  for (int i = 0; i < 3; ++i)
    w[i] = forward_[i][0] * b.vx + forward_[i][1] * b.vy + forward_[i][2] * b.wz;
  return w;
}

Twist2D OmniKinematics::bodyTwist(const std::array<double, 3>& w) const
{
  Twist2D t;
  t.vx = inverse_[0][0] * w[0] + inverse_[0][1] * w[1] + inverse_[0][2] * w[2];
  t.vy = inverse_[1][0] * w[0] + inverse_[1][1] * w[1] + inverse_[1][2] * w[2];
  t.wz = inverse_[2][0] * w[0] + inverse_[2][1] * w[1] + inverse_[2][2] * w[2];
  return t;
}

Twist2D OmniKinematics::bodyDisplacement(const std::array<double, 3>& d) const
{
  return bodyTwist(d);
}

Twist2D OmniOdometry::update(const std::array<int32_t, 3>& counts, double dt_s)
{
  Twist2D twist;
  if (!have_baseline_)
  {
    last_ = counts;
    have_baseline_ = true;
    return twist;
  }
  std::array<double, 3> delta;
  for (int i = 0; i < 3; ++i)
  {
    // int64 difference: wrap-safe for 32-bit counters.
    const int64_t dc = static_cast<int64_t>(counts[i]) - static_cast<int64_t>(last_[i]);
    const int32_t wrapped = static_cast<int32_t>(static_cast<uint32_t>(dc));
    delta[i] = wrapped * M_PI / 180.0;
  }
  last_ = counts;
  const Twist2D d = kinematics_.bodyDisplacement(delta);
  // Integrate at the mid-point heading.
  const double mid = pose_.yaw + 0.5 * d.wz;
  pose_.x += std::cos(mid) * d.vx - std::sin(mid) * d.vy;
  pose_.y += std::sin(mid) * d.vx + std::cos(mid) * d.vy;
  pose_.yaw = normalizeAngle(pose_.yaw + d.wz);
  if (dt_s > 0.0)
  {
    twist.vx = d.vx / dt_s;
    twist.vy = d.vy / dt_s;
    twist.wz = d.wz / dt_s;
  }
  return twist;
}

}  // namespace factory_drivers
