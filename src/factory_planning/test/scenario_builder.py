"""Builds small in-memory scenarios for unit tests (no files, no ROS)."""
from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Dict

from factory_planning.scenario import Scenario, parse_scenario

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "config" / "scenarios"
BAD_SCENARIOS = REPO / "tests" / "scenarios" / "bad"

ROBOT_TYPES = {
    "wet_worker": {"exchangeable": True, "can": ["cut", "carve", "paint"]},
    "dry_worker": {"exchangeable": True, "can": ["carve"]},
    "charger": {"exchangeable": False, "can": ["charge"]},
}


def tiny_document(width: int = 4, height: int = 2, obstacles=(), robots=None, toys=None,
                  stages=("cut", "carve"), max_makespan: int = 10) -> Dict[str, Any]:
    """One team `team1` on a small grid with the pit stop at (1, 1)."""
    if robots is None:
        robots = [{"name": "w1", "type": "wet_worker", "start": [1, 1]}]
    if toys is None:
        toys = [{"id": "t1", "slot": 2}]
    return {
        "factory": {"name": "tiny", "max_makespan": max_makespan,
                    "transfer": {"max_robots": {"wet_worker": 1, "dry_worker": 1}, "delay": 1}},
        "robot_types": copy.deepcopy(ROBOT_TYPES),
        "teams": [{
            "name": "team1", "stages": list(stages),
            "workspace": {"size": [width, height], "pit_stop": [1, 1],
                          "obstacles": [list(c) for c in obstacles]},
            "toys": copy.deepcopy(toys), "robots": copy.deepcopy(robots)}],
    }


def tiny_scenario(**kwargs) -> Scenario:
    return parse_scenario(tiny_document(**kwargs), "tiny.yaml")


def tiny_plan() -> Dict[str, Any]:
    """A valid hand-made global plan of tiny_two_teams (no transfer): busy 7, idle 3."""
    busy = [{"t": 0, "robot": "bw1", "action": "change_tool", "tool": "cut"},
            {"t": 1, "robot": "bw1", "action": "move", "to": [1, 2]},
            {"t": 2, "robot": "bw1", "action": "process", "toy": "b1", "stage": "cut"},
            {"t": 3, "robot": "bw1", "action": "move", "to": [2, 2]},
            {"t": 4, "robot": "bw1", "action": "process", "toy": "b2", "stage": "cut"},
            {"t": 5, "robot": "bw1", "action": "move", "to": [3, 2]},
            {"t": 6, "robot": "bw1", "action": "process", "toy": "b3", "stage": "cut"}]
    idle = [{"t": 0, "robot": "iw1", "action": "change_tool", "tool": "paint"},
            {"t": 1, "robot": "iw1", "action": "move", "to": [2, 2]},
            {"t": 2, "robot": "iw1", "action": "process", "toy": "i1", "stage": "paint"}]
    return {"scenario": "tiny_two_teams", "makespan": 7, "transfers": [],
            "teams": {"busy": {"makespan": 7, "actions": busy},
                      "idle": {"makespan": 3, "actions": idle}}}
