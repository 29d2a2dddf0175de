"""Holonomic kinematics of the mocks (written apart from the C++ driver, so a
bug in one does not hide in the other)."""
import math
from typing import List, Sequence, Tuple


class OmniBase:
    """Three omniwheels at wheel_angles_deg, base_radius from the centre;
    motor speed w_i = sign_i * gear / r * (-sin a_i vx + cos a_i vy + R wz)."""

    def __init__(self, wheel_radius: float = 0.024, base_radius: float = 0.085,
                 wheel_angles_deg: Sequence[float] = (0.0, 120.0, 240.0), motor_signs: Sequence[int] = (1, 1, 1),
                 gear_ratio: float = 1.0) -> None:
        if wheel_radius <= 0 or base_radius <= 0 or gear_ratio <= 0:
            raise ValueError('kinematics: wheel_radius, base_radius and gear_ratio must be > 0')
        if len(wheel_angles_deg) != 3 or len(motor_signs) != 3:
            raise ValueError('kinematics: wheel_angles_deg and motor_signs need 3 values each')
        self.rows = []
        for a, s in zip(wheel_angles_deg, motor_signs):
            k = float(s) * gear_ratio / wheel_radius
            a = math.radians(float(a))
            self.rows.append([-math.sin(a) * k, math.cos(a) * k, base_radius * k])
        self.inv = _inverse3(self.rows)
        self.pose: List[float] = [0.0, 0.0, 0.0]

    def body_twist(self, motor_speeds: Sequence[float]) -> Tuple[float, float, float]:
        return tuple(sum(self.inv[i][j] * motor_speeds[j] for j in range(3)) for i in range(3))

    def motor_speeds(self, vx: float, vy: float, wz: float) -> List[float]:
        return [r[0] * vx + r[1] * vy + r[2] * wz for r in self.rows]

    def integrate(self, motor_speeds: Sequence[float], dt: float) -> Tuple[float, float, float]:
        vx, vy, wz = self.body_twist(motor_speeds)
        dt = max(0.0, min(dt, 0.5))
        integrate_pose(self.pose, vx, vy, wz, dt)
        return vx, vy, wz


def integrate_pose(pose: List[float], vx: float, vy: float, wz: float, dt: float) -> None:
    mid = pose[2] + 0.5 * wz * dt
    pose[0] += (math.cos(mid) * vx - math.sin(mid) * vy) * dt
    pose[1] += (math.sin(mid) * vx + math.cos(mid) * vy) * dt
    pose[2] = math.atan2(math.sin(pose[2] + wz * dt), math.cos(pose[2] + wz * dt))


def _inverse3(m):
    det = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
           + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    if abs(det) < 1e-12:
        raise ValueError('kinematics: wheel_angles_deg give a singular layout; use e.g. [0, 120, 240]')
    cof = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            a = [[m[r][c] for c in range(3) if c != j] for r in range(3) if r != i]
            cof[i][j] = ((-1) ** (i + j)) * (a[0][0] * a[1][1] - a[0][1] * a[1][0])
    return [[cof[j][i] / det for j in range(3)] for i in range(3)]
