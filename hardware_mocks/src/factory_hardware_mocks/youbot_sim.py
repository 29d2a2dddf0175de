"""A simulated KUKA youBot: holonomic base with velocity and acceleration
limits, five arm joints and two gripper fingers interpolated towards their
commanded positions, a battery. ROS-free; the node mock_youbot wraps it."""
import math
from typing import Dict, List, Optional, Sequence

from .faults import Faults
from .kinematics import integrate_pose

ARM_JOINTS = ['arm_joint_1', 'arm_joint_2', 'arm_joint_3', 'arm_joint_4', 'arm_joint_5']
GRIPPER_JOINTS = ['gripper_finger_joint_l', 'gripper_finger_joint_r']
# youBot joint limits [rad] / [m] (from the youBot manual).
LIMITS = {
    'arm_joint_1': (0.0100692, 5.84014), 'arm_joint_2': (0.0100692, 2.61799),
    'arm_joint_3': (-5.02655, -0.015708), 'arm_joint_4': (0.0221239, 3.4292),
    'arm_joint_5': (0.110619, 5.64159),
    'gripper_finger_joint_l': (0.0, 0.0115), 'gripper_finger_joint_r': (0.0, 0.0115),
}
HOME = {'arm_joint_1': 0.011, 'arm_joint_2': 0.011, 'arm_joint_3': -0.016, 'arm_joint_4': 0.023,
        'arm_joint_5': 0.111, 'gripper_finger_joint_l': 0.0, 'gripper_finger_joint_r': 0.0}


class YoubotSim:
    def __init__(self, max_vx: float = 0.8, max_vy: float = 0.8, max_wz: float = 1.5, max_accel: float = 1.0,
                 max_yaw_accel: float = 3.0, joint_speed: float = 1.0, gripper_speed: float = 0.02,
                 cmd_timeout: float = 0.5, battery_v: float = 24.0, drain_v_per_s: float = 0.001,
                 faults: Optional[Faults] = None) -> None:
        self.max = (max_vx, max_vy, max_wz)
        self.max_accel = max_accel
        self.max_yaw_accel = max_yaw_accel
        self.joint_speed = joint_speed
        self.gripper_speed = gripper_speed
        self.cmd_timeout = cmd_timeout
        self.battery_v = battery_v
        self.drain = drain_v_per_s
        self.faults = faults or Faults()
        self.cmd = [0.0, 0.0, 0.0]
        self.cmd_time = -1e9
        self.vel = [0.0, 0.0, 0.0]
        self.odom = [0.0, 0.0, 0.0]    # odom frame
        self.truth = [0.0, 0.0, 0.0]   # map frame
        self.q: Dict[str, float] = dict(HOME)
        self.q_goal: Dict[str, float] = dict(HOME)

    def command_velocity(self, vx: float, vy: float, wz: float, now: float) -> None:
        if not all(math.isfinite(v) for v in (vx, vy, wz)):
            return
        self.cmd = [max(-m, min(m, v)) for v, m in zip((vx, vy, wz), self.max)]
        self.cmd_time = now
        if any(abs(v) > 1e-6 for v in self.cmd):
            self.faults.motion(now)

    def command_joints(self, targets: Dict[str, float]) -> List[str]:
        """Sets joint goals (clamped to the limits); returns unknown joint names."""
        unknown = []
        for name, value in targets.items():
            if name not in LIMITS:
                unknown.append(name)
                continue
            lo, hi = LIMITS[name]
            self.q_goal[name] = max(lo, min(hi, value))
        return unknown

    def step(self, dt: float, now: float) -> None:
        if dt <= 0:
            return
        stalled = self.faults.active('stall_at', now)
        slow = self.faults.get('slow_factor', 0.2) if self.faults.active('slow_at', now) else 1.0
        cmd = self.cmd if now - self.cmd_time <= self.cmd_timeout else [0.0, 0.0, 0.0]
        for i in range(3):
            a = (self.max_accel if i < 2 else self.max_yaw_accel) * dt
            target = cmd[i] * slow
            self.vel[i] += max(-a, min(a, target - self.vel[i]))
        if stalled:
            self.vel = [0.0, 0.0, 0.0]
        integrate_pose(self.odom, self.vel[0], self.vel[1], self.vel[2], dt)
        integrate_pose(self.truth, self.vel[0], self.vel[1], self.vel[2], dt)
        push = self.faults.push_due(now)
        if push:  # bumped: the wheels (odometry) do not see it, the camera does
            self.truth[0] += push[0]
            self.truth[1] += push[1]
        for name, goal in self.q_goal.items():
            if stalled:
                break
            step = (self.gripper_speed if name.startswith('gripper') else self.joint_speed) * slow * dt
            self.q[name] += max(-step, min(step, goal - self.q[name]))
        load = sum(abs(v) for v in self.vel)
        self.battery_v -= self.drain * (1.0 + load) * dt

    def battery(self, now: float) -> float:
        if self.faults.active('low_battery_at', now):
            return self.faults.get('low_battery_v', 20.0)
        return self.battery_v

    def joint_names(self) -> List[str]:
        return ARM_JOINTS + GRIPPER_JOINTS

    def joint_positions(self) -> List[float]:
        return [self.q[n] for n in self.joint_names()]

    def set_truth(self, pose: Sequence[float]) -> None:
        self.truth = [float(pose[0]), float(pose[1]), float(pose[2])]
