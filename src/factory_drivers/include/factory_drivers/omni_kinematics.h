// Holonomic base with three omniwheels driven by NXT motors: wheel speeds
// <-> body twist, and odometry from motor tacho counts.
//
// Wheel i sits at angle alpha_i (from the body x axis, counter-clockwise) at
// distance base_radius from the centre, its axle pointing at the centre; its
// rolling direction is (-sin alpha_i, cos alpha_i). Rim speed
//   v_i = -sin(alpha_i) vx + cos(alpha_i) vy + base_radius wz
// and motor speed omega_i = sign_i * gear_ratio * v_i / wheel_radius.
#ifndef FACTORY_DRIVERS_OMNI_KINEMATICS_H
#define FACTORY_DRIVERS_OMNI_KINEMATICS_H

#include <array>
#include <cstdint>

#include "factory_geometry/workspace_geometry.h"

namespace factory_drivers
{
struct OmniSettings
{
  double wheel_radius = 0.024;                                                            // [m]
  double base_radius = 0.085;                                                             // [m] centre to wheel contact
  std::array<double, 3> wheel_angles{ { 0.0, 2.0943951023931953, 4.1887902047863905 } };  // [rad]
  std::array<int, 3> motor_signs{ { 1, 1, 1 } };  // +1 / -1: motor direction per wheel
  double gear_ratio = 1.0;                        // motor turns per wheel turn
};

class OmniKinematics
{
public:
  // std::invalid_argument for a singular layout or non-positive radii.
  explicit OmniKinematics(const OmniSettings& settings = OmniSettings());

  // Motor speeds [rad/s] for a body twist.
  std::array<double, 3> motorSpeeds(const factory_geometry::Twist2D& body) const;
  // Body twist for motor speeds [rad/s] (least squares is exact: 3x3).
  factory_geometry::Twist2D bodyTwist(const std::array<double, 3>& motor_speeds) const;
  // Body displacement (dx, dy in the body frame at the start, dyaw) for motor
  // angle increments [rad].
  factory_geometry::Twist2D bodyDisplacement(const std::array<double, 3>& motor_deltas) const;

  const OmniSettings& settings() const { return settings_; }

private:
  OmniSettings settings_;
  double forward_[3][3];  // motor speed = forward_ * (vx, vy, wz)
  double inverse_[3][3];
};

// Integrates odometry from absolute motor positions (NXT rotation counts).
class OmniOdometry
{
public:
  explicit OmniOdometry(const OmniKinematics& kinematics) : kinematics_(kinematics) {}

  // Forget the previous counts (after a reconnect or a brick reset): the
  // next update() only sets the baseline, the pose stays.
  void resetBaseline() { have_baseline_ = false; }
  // Feeds absolute tacho counts [deg]; returns the body twist over dt_s
  // (zero on the first call or if dt_s <= 0).
  factory_geometry::Twist2D update(const std::array<int32_t, 3>& counts_deg, double dt_s);

  const factory_geometry::Pose2D& pose() const { return pose_; }

private:
  OmniKinematics kinematics_;
  std::array<int32_t, 3> last_{ { 0, 0, 0 } };
  bool have_baseline_ = false;
  factory_geometry::Pose2D pose_;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_OMNI_KINEMATICS_H
