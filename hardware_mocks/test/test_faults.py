"""The mocks' fault injection (no roscore): the push fault moves the true pose once and leaves
odometry alone, so only an outside observer (the overhead camera) sees it."""

import pytest

from factory_hardware_mocks.faults import FaultError, Faults
from factory_hardware_mocks.youbot_sim import YoubotSim


def test_push_moves_the_truth_once_and_not_the_odometry():
    faults = Faults({"push_at": 1.0, "push_dx": 0.3, "push_dy": -0.1})
    sim = YoubotSim(faults=faults)
    sim.set_truth([1.0, 2.0, 0.0])
    sim.command_velocity(0.1, 0.0, 0.0, 0.0)  # starts the motion clock
    sim.command_velocity(0.0, 0.0, 0.0, 0.01)
    t = 0.0
    while t < 0.9:
        t += 0.05
        sim.step(0.05, t)
    before_truth, before_odom = list(sim.truth), list(sim.odom)
    for _ in range(10):
        t += 0.05
        sim.step(0.05, t)
    moved = [sim.truth[i] - before_truth[i] for i in range(2)]
    odom_moved = [sim.odom[i] - before_odom[i] for i in range(2)]
    assert moved == pytest.approx([0.3, -0.1], abs=0.01)
    assert odom_moved == pytest.approx([0.0, 0.0], abs=0.01)
    for _ in range(20):  # once only
        t += 0.05
        sim.step(0.05, t)
    assert sim.truth[0] - before_truth[0] == pytest.approx(0.3, abs=0.01)


def test_push_is_off_without_push_at_and_distances_are_checked():
    assert Faults({}).push_due(100.0) is None
    with pytest.raises(FaultError, match="push_dx: .* is not a number of metres"):
        Faults({"push_at": 1.0, "push_dx": "far"})
