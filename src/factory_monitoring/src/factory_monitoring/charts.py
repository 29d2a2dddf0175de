"""The report's pictures: the Gantt chart of planned against executed actions per robot (with
replans, failures and transfers), and a top-down picture of each team's workspace with every
robot's executed trajectory over its planned path. Drawn with matplotlib (Agg) from the
records of factory_monitoring.bag and .execution; ROS-free.
"""
from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt                        # noqa: E402  (after choosing Agg)
from matplotlib.lines import Line2D                    # noqa: E402
from matplotlib.patches import Patch, Rectangle        # noqa: E402

from factory_monitoring.bag import BagReport           # noqa: E402
from factory_monitoring.execution import (Bar, TeamExecution,  # noqa: E402
                                          TransferOutcome)
from factory_planning.gantt import COLOURS             # noqa: E402

OUTCOME_EDGES = {"ok": "white", "failed": "#d62828", "cancelled": "#6c757d",
                 "interrupted": "#343a40"}
TRANSFER = "#e63946"
ROBOT_COLOURS = plt.get_cmap("tab10").colors
STATIC = "#404040"
PERCEIVED = "#e76f51"
PIT_STOP = "#ffb703"
LINE = "#219ebc"
JUMP_M = 1.0            # [m] a jump this long (a transfer) splits a trajectory


Row = Tuple[str, str]   # (team, robot)


def gantt_rows(executions: Dict[str, TeamExecution]) -> List[Row]:
    """(team, robot) rows: team by team, robots in order of their first planned or executed
    action."""
    rows: List[Row] = []
    for team, execution in executions.items():
        for bar in sorted(execution.planned + execution.executed,
                          key=lambda b: (b.step, b.start_s)):
            if (team, bar.robot) not in rows:
                rows.append((team, bar.robot))
    return rows


def _bar(axes, bar: Bar, y: float, t0: float, planned: bool) -> None:
    colour = COLOURS.get(bar.action, "#adb5bd")
    width = max(bar.end_s - bar.start_s, 0.05)
    if planned:
        axes.barh(y - 0.19, width, left=bar.start_s - t0, height=0.34, color=colour,
                  alpha=0.4, edgecolor="white", linewidth=0.4)
        return
    axes.barh(y + 0.19, width, left=bar.start_s - t0, height=0.34, color=colour,
              edgecolor=OUTCOME_EDGES.get(bar.outcome, "white"),
              linewidth=1.6 if bar.outcome != "ok" else 0.4,
              hatch="xx" if bar.outcome == "failed" else
              ("//" if bar.outcome in ("cancelled", "interrupted") else None))
    if bar.action == "process" and width > 0.6:
        axes.text(bar.start_s - t0 + width / 2, y + 0.19, bar.label, ha="center",
                  va="center", fontsize=6, color="white")


def draw_execution_gantt(executions: Dict[str, TeamExecution],
                         transfers: Sequence[TransferOutcome], path: str, title: str,
                         step_s: float) -> None:
    """Planned (light, upper half of a row) against executed (solid, lower half) actions per
    robot, in seconds from the first team's start."""
    rows = gantt_rows(executions)
    index = {row: i for i, row in enumerate(rows)}
    starts = [e.started_s for e in executions.values() if e.started_s is not None]
    t0 = min(starts) if starts else 0.0
    ends = [b.end_s for e in executions.values() for b in e.planned + e.executed]
    span = max([e - t0 for e in ends] + [1.0])
    height = max(3.0, 0.55 * len(rows) + 2.0)
    figure, axes = plt.subplots(figsize=(min(22.0, max(9.0, 0.12 * span + 5)), height))
    for team, execution in executions.items():
        for bar in execution.planned:
            _bar(axes, bar, index[(team, bar.robot)], t0, planned=True)
        for bar in execution.executed:
            _bar(axes, bar, index[(team, bar.robot)], t0, planned=False)
        team_rows = [i for (t, _), i in index.items() if t == team]
        if not team_rows:
            continue
        low, high = min(team_rows) - 0.45, max(team_rows) + 0.45
        for replan in execution.replans:
            axes.vlines(replan.time_s - t0, low, high, colors="#6c757d", linestyles=":",
                        linewidth=1.2)
            axes.text(replan.time_s - t0, low, " replan", fontsize=6, color="#6c757d",
                      va="bottom")
        for failure in execution.failures:
            axes.plot([failure.time_s - t0], [low + 0.1], marker="X", color="#d62828", markersize=8)
        if execution.ended_s is not None or execution.final_state:
            end = (execution.ended_s if execution.ended_s is not None else
                   max([b.end_s for b in execution.executed] or [t0])) - t0
            axes.text(end, high, f" {execution.final_state or 'no status'}", fontsize=7,
                      va="top", color="#d62828" if execution.final_state == "failed" else "black")
    for transfer in transfers:
        lender, borrower = (transfer.from_team, transfer.robot), (transfer.to_team, transfer.robot)
        if lender not in index or borrower not in index:
            continue
        lent_from, lent_to = executions.get(transfer.from_team), executions.get(transfer.to_team)
        if transfer.planned_lend is not None and lent_from and lent_to and \
                lent_from.started_s is not None and lent_to.started_s is not None:
            # planned times: each team's own steps from its own start
            axes.annotate("", xy=(lent_to.started_s - t0 + transfer.planned_arrival * step_s,
                                  index[borrower] - 0.19),
                          xytext=(lent_from.started_s - t0
                                  + (transfer.planned_lend + 1) * step_s, index[lender] - 0.19),
                          arrowprops={"arrowstyle": "->", "color": TRANSFER, "lw": 1.0,
                                      "linestyle": "--", "alpha": 0.6})
        if transfer.lent_s is not None and transfer.arrived_s is not None:
            axes.annotate("", xy=(transfer.arrived_s - t0, index[borrower] + 0.19),
                          xytext=(transfer.lent_s - t0, index[lender] + 0.19),
                          arrowprops={"arrowstyle": "->", "color": TRANSFER, "lw": 1.6})
    axes.set_yticks(range(len(rows)))
    axes.set_yticklabels([f"{team}: {robot}" for team, robot in rows], fontsize=8)
    axes.set_ylim(len(rows) - 0.5, -0.5)
    axes.set_xlim(0, span * 1.04)
    axes.set_xlabel(f"time [s] since the first team started (planned: step × {step_s:g} s)")
    axes.grid(axis="x", linewidth=0.3)
    handles = [Patch(color=c, label=k) for k, c in COLOURS.items()]
    handles += [Patch(facecolor="#adb5bd", alpha=0.4, label="planned (upper)"),
                Patch(facecolor="#adb5bd", label="executed (lower)"),
                Patch(facecolor="white", edgecolor=OUTCOME_EDGES["failed"], hatch="xx",
                      label="failed step"),
                Patch(facecolor="white", edgecolor=OUTCOME_EDGES["cancelled"], hatch="//",
                      label="cancelled / interrupted"),
                Line2D([], [], color=TRANSFER, linestyle="--", label="transfer planned"),
                Line2D([], [], color=TRANSFER, label="transfer executed"),
                Line2D([], [], color="#6c757d", linestyle=":", label="replan"),
                Line2D([], [], marker="X", color="#d62828", linestyle="", label="failure")]
    axes.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1 - 0.5 / height),
                ncol=7, fontsize=7, frameon=False)
    axes.set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def _to_local(frame: Tuple[float, float, float], x: float, y: float) -> Tuple[float, float]:
    ox, oy, yaw = frame
    dx, dy = x - ox, y - oy
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * dx + s * dy, -s * dx + c * dy)


def local_trajectories(report: BagReport, team: str) -> Dict[str, List[List[Tuple[float, float]]]]:
    """Each robot's trajectory in the team's workspace frame [m], cut into the pieces that lie
    on the workspace (half a cell of margin); robots never on it are left out."""
    frame = report.workspaces.get(team)
    grids = report.obstacles.get(team)
    if frame is None or not grids:
        return {}
    grid = grids[-1]
    margin = grid.cell_size / 2
    width, height = grid.width * grid.cell_size, grid.height * grid.cell_size
    pieces: Dict[str, List[List[Tuple[float, float]]]] = {}
    for robot, samples in report.trajectories.items():
        current: List[Tuple[float, float]] = []
        robot_pieces: List[List[Tuple[float, float]]] = []
        for _, x, y in samples:
            lx, ly = _to_local(frame, x, y)
            inside = -margin <= lx <= width + margin and -margin <= ly <= height + margin
            jump = current and math.hypot(lx - current[-1][0], ly - current[-1][1]) > JUMP_M
            if not inside or jump:
                if current:
                    robot_pieces.append(current)
                current = [(lx, ly)] if inside else []
                continue
            current.append((lx, ly))
        if current:
            robot_pieces.append(current)
        if robot_pieces:
            pieces[robot] = robot_pieces
    return pieces


def robot_colours(robots: Sequence[str]) -> Dict[str, Tuple[float, float, float]]:
    return {r: ROBOT_COLOURS[i % len(ROBOT_COLOURS)] for i, r in enumerate(sorted(robots))}


def draw_topdown(report: BagReport, execution: TeamExecution, path: str,
                 colours: Dict[str, Tuple[float, float, float]]) -> bool:
    """The team's workspace seen from above (its own frame): cells, pit stop, static and
    perceived obstacles, the assembly line; each robot's executed trajectory (a line, start
    circle, end square) over its planned path (wide and pale). False if the bag lacks the
    workspace's frame or grid."""
    team = execution.team
    grids = report.obstacles.get(team)
    if report.workspaces.get(team) is None or not grids:
        return False
    grid = grids[-1]
    size = grid.cell_size
    width, height = grid.width * size, grid.height * size
    ever = frozenset().union(*(g.perceived for g in grids))
    figure, axes = plt.subplots(figsize=(max(4.5, 1.3 * grid.width + 2),
                                         max(3.2, 1.3 * grid.height + 1.6)))
    for x in range(grid.width + 1):
        axes.plot([x * size] * 2, [0, height], color="#adb5bd", linewidth=0.6)
    for y in range(grid.height + 1):
        axes.plot([0, width], [y * size] * 2, color="#adb5bd", linewidth=0.6)
    pit = _pit_stop(report, team)
    if pit is not None:
        axes.add_patch(Rectangle(((pit[0] - 1) * size, (pit[1] - 1) * size), size, size,
                                 color=PIT_STOP, alpha=0.5, linewidth=0))
    for cell in grid.static:
        axes.add_patch(Rectangle(((cell[0] - 1) * size, (cell[1] - 1) * size), size, size,
                                 color=STATIC))
    for cell in ever - grid.static:
        now = cell in grid.perceived
        axes.add_patch(Rectangle(((cell[0] - 1) * size, (cell[1] - 1) * size), size, size,
                                 facecolor=PERCEIVED if now else "none", edgecolor=PERCEIVED,
                                 hatch=None if now else "//", linewidth=1.2))
    axes.add_patch(Rectangle((0, height), width, 0.18 * size, color=LINE, alpha=0.8))
    trajectories = local_trajectories(report, team)
    starts = {}
    for robot, pieces in trajectories.items():
        colour = colours.get(robot, "black")
        for piece in pieces:
            xs, ys = zip(*piece)
            axes.plot(xs, ys, color=colour, linewidth=1.8, alpha=0.9)
        axes.plot(*pieces[0][0], marker="o", color=colour, markersize=7)
        axes.plot(*pieces[-1][-1], marker="s", color=colour, markersize=7)
        axes.annotate(robot, pieces[-1][-1], xytext=(5, 5), textcoords="offset points",
                      fontsize=8, color=colour)
        starts[robot] = pieces[0][0]
    for robot, cells in _planned_paths(execution, starts, size, pit).items():
        xs = [(c[0] - 0.5) * size for c in cells]
        ys = [(c[1] - 0.5) * size for c in cells]
        # wide and pale under the executed line, so both show where they coincide
        axes.plot(xs, ys, color=colours.get(robot, "black"), linewidth=6, alpha=0.25,
                  solid_capstyle="round", zorder=1)
    axes.set_aspect("equal")
    axes.set_xlim(-0.6 * size, width + 0.6 * size)
    axes.set_ylim(-0.6 * size, height + 0.5 * size)
    axes.set_xlabel(f"x [m] in {team}/workspace")
    axes.set_ylabel("y [m]")
    handles = [Line2D([], [], color="black", label="executed"),
               Line2D([], [], color="black", linewidth=6, alpha=0.25, label="planned"),
               Patch(color=STATIC, label="static obstacle"),
               Patch(color=PERCEIVED, label="perceived (at the end)"),
               Patch(facecolor="none", edgecolor=PERCEIVED, hatch="//", label="perceived, gone"),
               Patch(color=PIT_STOP, alpha=0.5, label="pit stop")]
    axes.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3,
                fontsize=7, frameon=False)
    axes.set_title(f"{team}: executed trajectories over the planned paths", fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return True


def _pit_stop(report: BagReport, team: str) -> Optional[Tuple[int, int]]:
    """The team's pit stop cell, from its recorded workspace markers."""
    point, grids = report.pit_stops.get(team), report.obstacles.get(team)
    if point is None or not grids:
        return None
    size = grids[-1].cell_size
    return (math.floor(point[0] / size) + 1, math.floor(point[1] / size) + 1)


def _planned_paths(execution: TeamExecution, starts: Dict[str, Tuple[float, float]],
                   size: float, pit: Optional[Tuple[int, int]]) -> Dict[str, List[Tuple[int, int]]]:
    """Each robot's planned cells: where it was first seen on this workspace (a borrowed
    robot: the pit stop), then the targets of its planned moves."""
    paths: Dict[str, List[Tuple[int, int]]] = {}
    for bar in sorted(execution.planned, key=lambda b: b.step):
        if bar.action != "move":
            continue
        target = tuple(int(v) for v in bar.label.strip("()").split(","))
        if bar.robot not in paths:
            start = starts.get(bar.robot)
            first = (math.floor(start[0] / size) + 1, math.floor(start[1] / size) + 1) \
                if start else pit
            paths[bar.robot] = [first] if first else []
        paths[bar.robot].append(target)
    return paths
