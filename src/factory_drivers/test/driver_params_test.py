#!/usr/bin/env python3
"""rostest client for the driver_node parameter defects of issue 15.

- Battery health: the `battery` topic of an NXT robot reads DEAD exactly when the voltage is
  below that robot's own `~nxt/min_battery_v` (robots in ~battery_cases: {robot, health}).
- Backends own their settings: a driver_node started for one backend reads (and logs as
  defaults) no parameter of another backend. Each backend is started here as a child process
  with a fresh private namespace, and its "defaults used:" log line is read from its output.
- A parameter of the wrong form ends the node with exit code 2 and a message naming it.
"""
import os
import signal
import subprocess
import sys
import tempfile
import threading
import unittest
from typing import List

import rospy
import rostest
from sensor_msgs.msg import BatteryState

HEALTH = {BatteryState.POWER_SUPPLY_HEALTH_GOOD: 'GOOD', BatteryState.POWER_SUPPLY_HEALTH_DEAD: 'DEAD'}
BACKENDS = ('mock', 'youbot', 'nxt')


def start_driver(namespace: str, params: dict) -> subprocess.Popen:
    rospy.set_param(f'/{namespace}/driver', params)
    # stdbuf: line-buffered output through the pipe, so 'ready' is seen when it is printed.
    command = ['rosrun', 'factory_drivers', 'driver_node', '__name:=driver', f'__ns:=/{namespace}']
    return subprocess.Popen(['stdbuf', '-oL'] + command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)


def read_until_ready(proc: subprocess.Popen, timeout: float) -> List[str]:
    """Lines the driver prints until it reports 'ready' (or exits, or the timeout passes)."""
    lines: List[str] = []
    ready = threading.Event()

    def reader() -> None:
        for line in proc.stdout:
            lines.append(line.rstrip())
            if 'backend ready' in line:
                ready.set()
        ready.set()

    threading.Thread(target=reader, daemon=True).start()
    ready.wait(timeout)
    return lines


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(20.0)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


class DriverParamsTest(unittest.TestCase):
    def test_battery_health_follows_min_battery_v(self) -> None:
        for case in rospy.get_param('~battery_cases'):
            robot, expected = case['robot'], case['health']
            msg = rospy.wait_for_message(f'/{robot}/battery', BatteryState, timeout=60.0)
            min_v = rospy.get_param(f'/{robot}/driver/nxt/min_battery_v')
            self.assertEqual(HEALTH.get(msg.power_supply_health, str(msg.power_supply_health)), expected,
                             f'{robot}: battery {msg.voltage:.2f} V with ~nxt/min_battery_v {min_v} V')

    def test_backend_reads_only_its_own_params(self) -> None:
        missing_device = os.path.join(tempfile.mkdtemp(), 'no_such_nxt')
        for hardware in BACKENDS:
            namespace = f'params_{hardware}'
            proc = start_driver(namespace, {'hardware': hardware, 'team': 'team1', 'nxt': {'device': missing_device}})
            try:
                lines = read_until_ready(proc, 60.0)
            finally:
                stop(proc)
            self.assertTrue(any('backend ready' in line for line in lines),
                            f'{hardware} driver never became ready:\n' + '\n'.join(lines))
            defaults = [line for line in lines if 'defaults used:' in line]
            self.assertEqual(len(defaults), 1, f'{hardware}: expected one "defaults used:" line:\n' + '\n'.join(lines))
            for other in BACKENDS:
                if other == hardware:
                    self.assertIn(f'{other}/', defaults[0], f'{hardware} backend logged none of its own defaults')
                else:
                    self.assertNotIn(f'{other}/', defaults[0],
                                     f'{hardware} backend read the parameters of the {other} backend')

    def test_bad_parameter_is_fatal_and_named(self) -> None:
        bad_waypoint = {'arm': [1, 2], 'hand': 3}
        proc = start_driver('params_bad', {'hardware': 'youbot', 'team': 'team1',
                                           'youbot': {'primitives': {'process': {'cut': [bad_waypoint]}}}})
        try:
            lines = read_until_ready(proc, 60.0)
            code = proc.wait(30.0)
        finally:
            stop(proc)
        output = '\n'.join(lines)
        self.assertEqual(code, 2, output)
        self.assertIn("~youbot/primitives/process/cut[0]: unknown key 'hand'; keys are arm, gripper, dwell", output)
        self.assertNotIn('backend ready', output)


if __name__ == '__main__':
    rospy.init_node('driver_params_test', anonymous=True)
    rostest.rosrun('factory_drivers', 'driver_params_test', DriverParamsTest, sys.argv)
