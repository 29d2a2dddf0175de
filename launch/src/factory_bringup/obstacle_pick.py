"""Where to put a run-time obstacle so that a team must replan (the demo's Kinect obstacle,
`put_obstacle`), ROS-free: a cell that one of the team's robots enters at least `lead_steps`
steps from now, that no robot stands on then, and that the team's work does not need (its pit
stop and the line cells of its toys), so a plan around it exists in a grid with room."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterable, Optional, Sequence, Tuple

from factory_planning.scenario import Team

Cell = Tuple[int, int]


@dataclass(frozen=True)
class Move:
    t: int
    robot: str
    to: Cell


@dataclass(frozen=True)
class Pick:
    cell: Cell
    step: int          # the step whose move enters it
    robot: str


def cells_at(team: Team, moves: Sequence[Move], step: int) -> Dict[str, Cell]:
    """Each robot's cell at the start of `step` under the plan (a borrowed robot appears at
    the pit stop)."""
    where: Dict[str, Cell] = {r.name: tuple(r.start) for r in team.robots}
    for move in sorted(moves, key=lambda m: m.t):
        if move.t >= step:
            break
        where[move.robot] = move.to
    for move in moves:
        where.setdefault(move.robot, tuple(team.workspace.pit_stop))
    return where


def pick_cell(team: Team, moves: Iterable[Move], step: int, lead_steps: int = 4
              ) -> Optional[Pick]:
    """The first move at or after step + lead_steps into a cell free of robots now and not
    needed by the team's work; None when the rest of the plan has no such move."""
    moves = list(moves)
    ws = team.workspace
    needed = {tuple(ws.pit_stop)} | {tuple(ws.line_cell(toy.slot)) for toy in team.toys}
    occupied = set(cells_at(team, moves, step).values())
    for move in sorted(moves, key=lambda m: (m.t, m.robot)):
        if move.t >= step + lead_steps and move.to not in needed | occupied \
                and move.to not in ws.obstacles:
            return Pick(cell=move.to, step=move.t, robot=move.robot)
    return None
