"""Cost model of the secondary optimisations (DESIGN §1: actions, early, fuel, time).

The encoding's weights are integers: fuel in hundredths of a cell length (FUEL_SCALE), time in
milliseconds (TIME_SCALE). A move's duration comes from a `MoveTimeEstimate` that the caller
passes in: `trapezoid_time_s` by default, the OMPL library's through
`hybrid.move_time_estimate()`.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, Mapping, Sequence, Tuple

from factory_planning.scenario import Cell, RobotType

FUEL_SCALE = 100          # fuel weights are hundredths of a cell length (sqrt(2) -> 141)
TIME_SCALE = 1000         # time weights are milliseconds
NON_MOVE_TIME_S = 1.0     # [s] time cost of an action other than a move (optimize: time)

# (robot type, move length [m]) -> estimated duration [s]
MoveTimeEstimate = Callable[[RobotType, float], float]


def move_length_cells(a: Cell, b: Cell) -> float:
    return math.hypot(b[0] - a[0], b[1] - a[1])


def trapezoid_time_s(robot_type: RobotType, length_m: float) -> float:
    """Straight move of `length_m` from rest to rest with a trapezoidal (or triangular) speed
    profile limited by the type's max_speed [m/s] and max_accel [m/s^2]."""
    v, a = robot_type.max_speed, robot_type.max_accel
    if length_m >= v * v / a:
        return length_m / v + v / a
    return 2.0 * math.sqrt(length_m / a)


def plan_costs(actions: Sequence[Dict[str, Any]], start: Mapping[str, Tuple[int, int]],
               types: Mapping[str, RobotType], cell_size_m: float, pit_stop: Tuple[int, int],
               time_estimate: MoveTimeEstimate = trapezoid_time_s) -> Dict[str, float]:
    """All four secondary costs of a plan (lends are committed and cost nothing).

    fuel counts a move by its length in cells (sqrt 2 as 1.41, the encoding's integer weight
    141/100) and any other action as 1; time adds the move time estimates and NON_MOVE_TIME_S
    per other action, in seconds.
    """
    pos = dict(start)
    costs = {"actions": 0, "early": 0, "fuel": 0, "time": 0}
    for action in sorted(actions, key=lambda a: a["t"]):
        if action["action"] == "lend":
            continue
        robot = action["robot"]
        costs["actions"] += 1
        costs["early"] += action["t"] + 1
        if action["action"] == "move":
            here = pos.get(robot, pit_stop)
            to = (action["to"][0], action["to"][1])
            length = move_length_cells(here, to)
            costs["fuel"] += round(FUEL_SCALE * length)
            costs["time"] += round(TIME_SCALE * time_estimate(types[robot],
                                                              cell_size_m * length))
            pos[robot] = to
        else:
            costs["fuel"] += FUEL_SCALE
            costs["time"] += round(TIME_SCALE * NON_MOVE_TIME_S)
    return {"actions": costs["actions"], "early": costs["early"],
            "fuel": round(costs["fuel"] / FUEL_SCALE, 2),
            "time": round(costs["time"] / TIME_SCALE, 3)}


def structural_bound(criterion: str, tasks: Sequence[Tuple[str, Cell, str]],
                     robots: Sequence[Tuple[Cell, str]], pit_stop: Cell,
                     shortest_move_s: float) -> float:
    """A lower bound on a plan's `criterion` cost that needs no search, for the plan JSON's
    `cost_bound` when the optimisation stopped at its time cap (DESIGN §5).

    `tasks`: the processes still to do as (toy, line cell, stage) in stage order per toy;
    `robots`: (cell, tool) of every robot present at the start or arriving. Every task is one
    process action; every stage no robot holds yet needs a tool change; every line cell with a
    task that no robot stands on needs a move into it (distinct cells, distinct moves).
    `early` counts a toy's r remaining stages as 1 + 2 + ... + r (one per step at most)."""
    held = {tool for _cell, tool in robots}
    occupied = {cell for cell, _tool in robots}
    changes = len({stage for _toy, _cell, stage in tasks} - held)
    entries = len({cell for _toy, cell, _stage in tasks if cell != pit_stop} - occupied)
    processes = len(tasks)
    if criterion == "actions":
        return processes + changes + entries
    if criterion == "early":
        per_toy: Dict[str, int] = {}
        for toy, _cell, _stage in tasks:
            per_toy[toy] = per_toy.get(toy, 0) + 1
        return sum(r * (r + 1) // 2 for r in per_toy.values()) + changes + entries
    if criterion == "fuel":
        return float(processes + changes + entries)
    if criterion == "time":
        return round((processes + changes) * NON_MOVE_TIME_S + entries * shortest_move_s, 3)
    raise ValueError(f"unknown criterion {criterion!r}")
