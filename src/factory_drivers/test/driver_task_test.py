#!/usr/bin/env python3
"""rostest client for driver_node: sends RobotTask goals from ~cases to
/<robot>/execute and checks code, reason, timing and the mock's ground truth.

~robot: robot name and ~cases, or ~robots: a list of {robot, cases} run one
after the other in the same graph. ~workspace: {cell_size, origin: [x, y,
yaw]} to check arrival against. cases: a list of
  {action, to: [x, y], team, target, tool, stage, timeout,
   code: expected result code, reason: substring of the reason,
   tolerance: [m] max ground-truth distance to the cell centre after success,
   wait_healthy: wait for <robot>/driver/status (diagnostic_msgs/DiagnosticStatus) to be OK first,
   health: the status's code named during or after the case}
~expect_battery: wait for a sensor_msgs/BatteryState on <robot>/battery.
"""
import math
import sys
import threading
import time
import unittest

import actionlib
import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from factory_msgs.msg import Cell, RobotTaskAction, RobotTaskGoal
from factory_planning.scenario import Workspace
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState

CODES = ['OK', 'TIMEOUT', 'STALLED', 'LINK_LOST', 'LOW_BATTERY', 'PREEMPTED', 'INVALID_GOAL', 'HARDWARE_ERROR']


class DriverTaskTest(unittest.TestCase):
    def setUp(self) -> None:
        self.lock = threading.Lock()
        self.subscribers = []

    def connect(self, robot: str) -> None:
        for sub in self.subscribers:
            sub.unregister()
        with self.lock:
            self.robot = robot
            self.status = None       # the result code of the driver's status ('OK', 'LINK_LOST', …)
            self.codes_seen = []     # every status code since the case began
            self.truth = None
            self.battery = None
        self.subscribers = [
            rospy.Subscriber(f'/{robot}/driver/status', DiagnosticStatus, self._on_status, robot),
            rospy.Subscriber(f'/{robot}/ground_truth', Odometry, self._on_truth, robot),
            rospy.Subscriber(f'/{robot}/battery', BatteryState, self._on_battery, robot),
        ]
        self.client = actionlib.SimpleActionClient(f'/{self.robot}/execute', RobotTaskAction)
        self.assertTrue(self.client.wait_for_server(rospy.Duration(30.0)),
                        f'/{self.robot}/execute never came up')

    def _on_status(self, msg: DiagnosticStatus, robot: str) -> None:
        codes = [kv.value for kv in msg.values if kv.key == 'code']
        code = codes[0] if codes else '(no code)'
        # the level agrees with the code: OK exactly when the driver is healthy
        level_ok = (msg.level == DiagnosticStatus.OK) == (code == 'OK')
        with self.lock:
            if robot == self.robot:
                self.status = code if level_ok else f'level {msg.level} with code {code}'
                self.codes_seen.append(self.status)

    def _on_truth(self, msg: Odometry, robot: str) -> None:
        with self.lock:
            if robot == self.robot:
                self.truth = (msg.pose.pose.position.x, msg.pose.pose.position.y)

    def _on_battery(self, msg: BatteryState, robot: str) -> None:
        with self.lock:
            if robot == self.robot:
                self.battery = msg

    def wait_for(self, predicate, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.05)
        self.fail(f'{self.robot}: timed out after {timeout:.0f} s waiting for {what} (status {self.status!r})')

    def cell_centre(self, x: int, y: int):
        ws = rospy.get_param('~workspace', {'cell_size': 0.5, 'origin': [0.0, 0.0, 0.0]})
        # the grid size is not given here and the conversion does not use it
        workspace = Workspace(width=x, height=y, pit_stop=(1, 1), obstacles=frozenset(),
                              cell_size=float(ws['cell_size']),
                              origin=tuple(float(v) for v in ws['origin']))
        return workspace.cell_pose((x, y))[:2]

    def test_cases(self) -> None:
        robots = rospy.get_param('~robots', None)
        if robots is None:
            robots = [{'robot': rospy.get_param('~robot'), 'cases': rospy.get_param('~cases')}]
        for entry in robots:
            self.run_robot(entry['robot'], entry['cases'])

    def run_robot(self, robot: str, cases) -> None:
        self.connect(robot)
        self.wait_for(lambda: self.status == 'OK', 30.0, 'a healthy driver')
        for i, case in enumerate(cases):
            self.run_case(i, case)
        if rospy.get_param('~expect_battery', False):
            self.wait_for(lambda: self.battery is not None, 10.0, 'a BatteryState')
            self.assertTrue(5.0 < self.battery.voltage < 10.0, f'battery voltage {self.battery.voltage}')
            self.assertTrue(0.0 <= self.battery.percentage <= 1.0)
        # The node stays up whatever happened.
        self.assertTrue(rosnode.rosnode_ping(f'/{self.robot}/driver', max_count=1), f'{self.robot}: driver_node died')

    def run_case(self, i: int, case: dict) -> None:
        if case.get('wait_healthy'):
            # The failure before may not have reached the status topic yet:
            # give it a moment to turn bad, then wait until it is ok again.
            end = time.monotonic() + 1.0
            while time.monotonic() < end and self.status == 'OK':
                time.sleep(0.02)
            self.wait_for(lambda: self.status == 'OK', 20.0, 'the driver to recover')
        goal = RobotTaskGoal()
        goal.action = case['action']
        to = case.get('to', [0, 0])
        goal.to = Cell(x=int(to[0]), y=int(to[1]))
        goal.team = case.get('team', '')
        goal.target = case.get('target', '')
        goal.tool = case.get('tool', '')
        goal.stage = case.get('stage', '')
        goal.toy = case.get('toy', '')
        goal.step = i
        goal.timeout = float(case.get('timeout', 20.0))
        with self.lock:
            self.codes_seen = []
        t0 = time.monotonic()
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(goal.timeout + 10.0)),
                        f'case {i}: no result within timeout + 10 s')
        elapsed = time.monotonic() - t0
        result = self.client.get_result()
        self.assertIsNotNone(result, f'case {i}: no result')
        expected = CODES.index(case.get('code', 'OK'))
        self.assertEqual(CODES[result.code], CODES[expected], f'{self.robot} case {i}: {result.reason}')
        self.assertEqual(result.success, expected == 0)
        if 'reason' in case:
            self.assertIn(case['reason'], result.reason, f'{self.robot} case {i}')
        if expected != 0:
            self.assertLess(elapsed, goal.timeout + 2.0, f'case {i}: aborted only after {elapsed:.1f} s')
        if 'health' in case:
            # the driver's status named the fault, as a code
            self.wait_for(lambda: case['health'] in self.codes_seen, 3.0, f'status code {case["health"]}')
        rospy.loginfo(f'{self.robot}: case {i} {goal.action}: {CODES[result.code]} after {elapsed:.1f} s: '
                      f'{result.reason}')
        if expected == 0 and 'tolerance' in case:
            rospy.sleep(0.3)
            cx, cy = self.cell_centre(goal.to.x, goal.to.y)
            with self.lock:
                tx, ty = self.truth
            d = math.hypot(tx - cx, ty - cy)
            self.assertLess(d, float(case['tolerance']),
                            f'case {i}: ground truth ({tx:.3f}, {ty:.3f}) is {d:.3f} m from the centre of '
                            f'({goal.to.x},{goal.to.y}) = ({cx:.3f}, {cy:.3f})')


if __name__ == '__main__':
    rospy.init_node('driver_task_test', anonymous=True)
    rostest.rosrun('factory_drivers', 'driver_task_test', DriverTaskTest, sys.argv)
