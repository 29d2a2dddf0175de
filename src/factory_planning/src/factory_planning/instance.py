"""The one translator from the scenario model to the team encoding's instance facts.

`team_facts(team, robot_types, horizon, ...)` writes one fact per attribute, grouped by object
under a comment (STYLE §11). Besides the scenario's own attributes it writes facts derived from
the workspace that the encoding treats as input:

- `edge(C1,C2)`: the moves that are allowed (8-neighbourhood, inside the grid, no obstacle, a
  diagonal only if neither orthogonal cell it passes is an obstacle). This is the PRE part of the
  hybrid reasoning: a feasibility checker (OMPL) can later replace `allowed_moves`.
- `dist(C1,C2,D)`: shortest path lengths over `edge/2` (used to ground only reachable states).
- `neighbour(C1,C2)`: cells within one cell in x and y (a charger's range).
- `fuel_cost(C1,C2,W)` and, when a time estimate is given, `time_cost(X,C1,C2,W)`: move weights in
  hundredths of a cell (fuel) and in milliseconds (time); see `factory_planning.costs`.

Robot names become ASP constants; a borrowed robot `borrowed:<type>:<k>` becomes `b(<type>,<k>)`.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from factory_planning.costs import FUEL_SCALE, TIME_SCALE, MoveTimeEstimate, move_length_cells
from factory_planning.plan_schema import borrowed_name, parse_borrowed
from factory_planning.scenario import NO_TOOL, Cell, RobotType, Team, Workspace


@dataclass(frozen=True)
class RobotState:
    """A robot's state at the step a replan starts from."""
    cell: Cell
    tool: str = NO_TOOL
    battery: Optional[int] = None


@dataclass(frozen=True)
class TeamState:
    """A team's state at a step: robots still in the workspace (own and already arrived borrowed
    ones, by name) and the number of stages done per toy (missing toys: 0)."""
    robots: Mapping[str, RobotState]
    done: Mapping[str, int] = field(default_factory=dict)


@dataclass
class Instance:
    """Instance facts plus the name mappings needed to read models back."""
    text: str
    horizon: int
    term_of: Dict[str, str]          # robot name -> ASP term text
    name_of: Dict[str, str]          # ASP term text -> robot name
    robot_type: Dict[str, str]       # robot name -> type name
    borrowable: Dict[str, int]       # type -> number of borrowable robots grounded
    stages: Tuple[str, ...] = ()     # stage names in order (stage index J = position + 1)
    pit_stop: Cell = (1, 1)
    start: Dict[str, Cell] = field(default_factory=dict)   # robot name -> start cell
    hybrid: Any = field(default=None, compare=False, repr=False)   # hybrid.Feasibility or None


def borrowed_term(robot_type: str, index: int) -> str:
    """The ASP term of the robot plan_schema.borrowed_name(robot_type, index) names."""
    return f"b({robot_type},{index})"


def _cell(cell: Cell) -> str:
    return f"({cell[0]},{cell[1]})"


def neighbour_moves(workspace: Workspace) -> List[Tuple[Cell, Cell]]:
    """Directed moves to one of the 8 neighbours between free cells, corner cuts included
    (the candidates the PRE feasibility check is asked about)."""
    moves = []
    for (x, y) in workspace.cells():
        if not workspace.free((x, y)):
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                to = (x + dx, y + dy)
                if (dx, dy) != (0, 0) and workspace.free(to):
                    moves.append(((x, y), to))
    return moves


def allowed_moves(workspace: Workspace) -> List[Tuple[Cell, Cell]]:
    """The grid rule of DESIGN §4: moves to one of the 8 neighbours that are inside, free, and
    do not cut a corner past an obstacle (either orthogonal cell of a diagonal move being an
    obstacle)."""
    return [(a, b) for a, b in neighbour_moves(workspace)
            if a[0] == b[0] or a[1] == b[1]
            or (workspace.free((b[0], a[1])) and workspace.free((a[0], b[1])))]


def shortest_paths(cells: Iterable[Cell], moves: Sequence[Tuple[Cell, Cell]]
                   ) -> Dict[Cell, Dict[Cell, int]]:
    """All-pairs shortest path lengths (in moves) by breadth-first search from every cell."""
    succ: Dict[Cell, List[Cell]] = {}
    for a, b in moves:
        succ.setdefault(a, []).append(b)
    result: Dict[Cell, Dict[Cell, int]] = {}
    for source in cells:
        dist = {source: 0}
        queue = deque([source])
        while queue:
            here = queue.popleft()
            for nxt in succ.get(here, ()):
                if nxt not in dist:
                    dist[nxt] = dist[here] + 1
                    queue.append(nxt)
        result[source] = dist
    return result


def team_facts(team: Team, robot_types: Mapping[str, RobotType], horizon: int,
               borrowable: Optional[Mapping[str, int]] = None,
               state: Optional[TeamState] = None,
               time_estimate: Optional[MoveTimeEstimate] = None,
               moves: Optional[Sequence[Tuple[Cell, Cell]]] = None,
               hybrid: Any = None) -> Instance:
    """Facts for one team planning over steps 0..horizon.

    `borrowable` gives, per exchangeable type, how many borrowed robots b(type,1..n) to ground
    (they appear only when a borrow is committed or asked). `state` replaces the robots' start
    states and the toys' progress (replanning). `moves` overrides `allowed_moves`. `hybrid`
    (a hybrid.Feasibility) travels with the instance to every Control grounded from it.
    """
    ws = team.workspace
    borrowable = dict(borrowable or {})
    lines: List[str] = [f"% = INSTANCE: team {team.name} ===", "",
                        "% horizon: steps 0..k", f"horizon({horizon}).", ""]
    free_cells = [c for c in ws.cells() if ws.free(c)]
    moves = list(moves if moves is not None else allowed_moves(ws))
    dist = shortest_paths(free_cells, moves)

    lines.append("% workspace: free cells, obstacles, pit stop, line row")
    lines.append(f"width({ws.width}). height({ws.height}).")
    lines.append(" ".join(f"cell({_cell(c)})." for c in free_cells))
    if ws.obstacles:
        lines.append(" ".join(f"obstacle({_cell(c)})." for c in sorted(ws.obstacles)))
    lines.append(f"pit({_cell(ws.pit_stop)}).")
    lines.append("")
    lines.append("% allowed moves (generated; a feasibility checker may replace them)")
    lines.append(" ".join(f"edge({_cell(a)},{_cell(b)})." for a, b in moves))
    lines.append("% shortest path lengths over edge/2")
    lines.append(" ".join(f"dist({_cell(a)},{_cell(b)},{d})."
                          for a in free_cells for b, d in sorted(dist[a].items())))
    lines.append("% charging range: cells within one cell in x and y")
    lines.append(" ".join(f"neighbour({_cell(a)},{_cell(b)})." for a in free_cells
                          for b in free_cells if a != b
                          and max(abs(a[0] - b[0]), abs(a[1] - b[1])) == 1))
    lines.append("% fuel weight of a move in hundredths of a cell length")
    lines.append(" ".join(f"fuel_cost({_cell(a)},{_cell(b)},"
                          f"{round(FUEL_SCALE * move_length_cells(a, b))})." for a, b in moves))
    lines.append("")

    lines.append("% stages in order (stage s needs tool s)")
    lines.append(" ".join(f"stage({i},{s})." for i, s in enumerate(team.stages, start=1)))
    lines.append("")

    used_types = sorted({r.type for r in team.robots} | {x for x, n in borrowable.items() if n})
    if state is not None:
        used_types = sorted(set(used_types) | {_state_type(n, team) for n in state.robots})
    lines.append("% robot types")
    for x in used_types:
        rt = robot_types[x]
        facts = [f"rtype({x})."]
        facts += [f"can({x},{s})." for s in sorted(rt.stages) if s in team.stages]
        if rt.exchangeable:
            facts.append(f"exchangeable({x}).")
        if rt.is_charger:
            facts.append(f"charger_type({x}).")
        lines.append(" ".join(facts))
        if time_estimate is not None:
            lines.append(" ".join(
                f"time_cost({x},{_cell(a)},{_cell(b)},"
                f"{round(TIME_SCALE * time_estimate(rt, ws.cell_size * move_length_cells(a, b)))})."
                for a, b in moves))
    lines.append("")

    lines.append("% toys")
    for toy in team.toys:
        facts = [f"toy({toy.id}).", f"slot({toy.id},{toy.slot})."]
        done = state.done.get(toy.id, 0) if state is not None else 0
        if done:
            facts.append(f"done({toy.id},{done}).")
        lines.append(" ".join(facts))
    lines.append("")

    term_of: Dict[str, str] = {}
    robot_type: Dict[str, str] = {}
    starts: Dict[str, Cell] = {}
    lines.append("% robots")
    capacity_of_type = team.type_capacities()
    if state is None:
        entries = [(r.name, r.type, r.start, r.tool, r.battery, r.battery, False)
                   for r in team.robots]
    else:
        entries = []
        for name, rs in state.robots.items():
            x = _state_type(name, team)
            try:
                capacity = team.robot(name).battery
            except KeyError:
                capacity = capacity_of_type.get(x)
            entries.append((name, x, rs.cell, rs.tool, rs.battery if capacity else None,
                            capacity, parse_borrowed(name) is not None))
    for name, x, cell, tool, battery, capacity, was_borrowed in entries:
        term = _robot_term(name)
        term_of[name] = term
        robot_type[name] = x
        starts[name] = cell
        facts = [f"robot({term}).", f"type({term},{x}).", f"start({term},{_cell(cell)})."]
        if not robot_types[x].is_charger:
            facts.append(f"tool({term},{tool}).")
        if capacity is not None:
            facts += [f"battery({term},{battery if battery is not None else capacity}).",
                      f"capacity({term},{capacity})."]
        if was_borrowed:
            facts.append(f"arrived({term}).")
        lines.append(" ".join(facts))
    lines.append("")

    lines.append("% borrowable robots: they appear at the pit stop only when borrowed")
    taken: Dict[str, int] = {}
    for name in term_of:
        parsed = parse_borrowed(name)
        if parsed:
            taken[parsed[0]] = max(taken.get(parsed[0], 0), parsed[1])
    for x, count in sorted(borrowable.items()):
        for k in range(taken.get(x, 0) + 1, taken.get(x, 0) + count + 1):
            name = borrowed_name(x, k)
            term = borrowed_term(x, k)
            term_of[name] = term
            robot_type[name] = x
            facts = [f"robot({term}).", f"type({term},{x}).", f"borrowed({term})."]
            if x in capacity_of_type:
                facts.append(f"capacity({term},{capacity_of_type[x]}).")
            lines.append(" ".join(facts))
    lines.append("")
    return Instance(text="\n".join(lines) + "\n", horizon=horizon, term_of=term_of,
                    name_of={t: n for n, t in term_of.items()}, robot_type=robot_type,
                    borrowable={x: n for x, n in borrowable.items()},
                    stages=tuple(team.stages), pit_stop=ws.pit_stop, start=starts,
                    hybrid=hybrid)


def _robot_term(name: str) -> str:
    parsed = parse_borrowed(name)
    return borrowed_term(*parsed) if parsed else name


def _state_type(name: str, team: Team) -> str:
    parsed = parse_borrowed(name)
    if parsed:
        return parsed[0]
    return team.robot(name).type
