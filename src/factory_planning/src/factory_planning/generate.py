"""Seeded scenario generator: factories no one chose by hand, for the full-stack soak.

`generate(seed)` draws a factory (DESIGN section 3) from `random.Random(seed)` alone, so one
seed always gives the same YAML text. The draws cover what a user's own factory may hold:
2-5 teams, workspaces from 3x3 to 8x5 cells of 0.3-1.0 m, static obstacles, youBot workers and
NXT chargers (and now and then the generic mock backend), crowded pit stops (several robots
starting there), teams that cannot finish alone (no robot of their own can do one of their
stages) with a helper team holding a spare wet worker, unique AprilTag ids and workspaces
placed apart on the floor.

Every factory is solvable by construction: `max_makespan` is an upper bound of a plan that
exists, a single capable worker doing every stage of every toy in turn (4-connected shortest
paths, which any grid allows), a needy team's work done by the borrowed spare after it arrived,
plus slack for getting past the team's other robots. Instances stay small (at most
`MAX_WORK` stage-toy pairs per team, `MAX_HORIZON` steps) so that `cogfactory plan` takes
seconds on a small machine. ROS-free.
"""
from __future__ import annotations

import math
import random
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Set, Tuple

from factory_planning.backends import backends_for, type_actions

Cell = Tuple[int, int]

ALL_STAGES = ("cut", "carve", "assemble", "paint_black", "paint_color", "stamp")
WET_ONLY = ("cut", "paint_black", "paint_color")      # DESIGN section 1: no liquid for dry workers
ROBOT_TYPES = {
    "wet_worker": {"exchangeable": True, "can": list(ALL_STAGES)},
    "dry_worker": {"exchangeable": True, "can": ["carve", "assemble", "stamp"]},
    "charger": {"exchangeable": False, "can": ["charge"]},
}
# Each type on a backend whose driver does its actions (factory_planning.backends: workers on
# youBots, chargers on NXTs), now and then on the generic `mock` backend.
HARDWARE_FOR = {name: backends_for(type_actions(spec["can"]))[0]
                for name, spec in ROBOT_TYPES.items()}
MOCK_BACKEND_SHARE = 0.1

MIN_TEAMS, MAX_TEAMS = 2, 5
MIN_SIZE, MAX_SIZE = (3, 3), (8, 5)        # [cells] columns x rows
CELL_SIZES_CM = range(30, 101, 5)          # [cm] 0.30 .. 1.00 m
MAX_WORK = 6                  # stages x toys of one team: keeps each team's planning in seconds
MAX_HORIZON = 34              # steps; the seed's k; a draw above it is drawn again
MAX_TRIES = 200               # draws of a whole factory before giving up (never reached)
FLOOR_GAP_M = (0.5, 1.5)      # [m] free floor between two workspaces
TAG_LIST_SIZE = 32            # ids 0..31 are in config/perception/tags.yaml
TAG_IDS = 587                 # tag36h11: ids 0..586


class GeneratorError(ValueError):
    """The arguments cannot give a factory (e.g. a team count outside 2..5)."""


@dataclass(frozen=True)
class Fit:
    """What the run's hardware accepts, for factories meant to run (docs/benchmarks.md, soak):
    `floor_seen(width_m, height_m)` whether one Kinect sees the whole floor, `min_cell(robots)`
    the smallest cell [m] whose pit stop shows that many robots' tags apart. The defaults
    accept every floor and cell."""
    floor_seen: Callable[[float, float], bool] = lambda width_m, height_m: True
    min_cell: Callable[[int], float] = lambda robots: 0.0
    option: str = ""          # the `cogfactory generate` option that stands for it


@dataclass
class _Robot:
    name: str
    type: str
    start: Cell = (1, 1)
    tool: str = "none"
    battery: Optional[int] = None
    hardware: str = "youbot"
    tag: int = 0
    spare: bool = False       # the helper's extra wet worker, lent to a needy team


@dataclass
class _Team:
    name: str
    stages: List[str]
    optimize: List[str]
    size: Cell
    pit_stop: Cell
    cell_size: float
    toys: List[Tuple[str, int]]
    robots: List[_Robot] = field(default_factory=list)
    obstacles: List[Cell] = field(default_factory=list)
    origin: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    needy: bool = False
    helper: Optional[str] = None

    def line_cell(self, slot: int) -> Cell:
        return (slot, self.size[1])


def generate(seed: int, teams: Optional[int] = None, fit: Fit = Fit()) -> str:
    """The YAML text of the factory of `seed` (with `teams` teams, else 2-5 drawn) that `fit`
    accepts (a draw it refuses is drawn again, from the same random stream)."""
    if teams is not None and not MIN_TEAMS <= teams <= MAX_TEAMS:
        raise GeneratorError(f"{teams} teams: use {MIN_TEAMS}..{MAX_TEAMS}")
    rng = random.Random(seed)
    for _ in range(MAX_TRIES):
        drawn = _draw_factory(rng, teams, fit)
        if drawn is not None:
            return _yaml(seed, teams, fit.option, *drawn)
    raise GeneratorError(f"seed {seed}: no factory within {MAX_HORIZON} steps that the "
                         f"hardware accepts after {MAX_TRIES} draws")


# -- drawing --------------------------------------------------------------------------------


def _draw_factory(rng: random.Random, teams: Optional[int], fit: Fit
                  ) -> Optional[Tuple[List[_Team], Dict[str, Any]]]:
    count = teams if teams is not None else rng.randint(MIN_TEAMS, MAX_TEAMS)
    needy_count = rng.choice((0, 1, 1, 1, 2)) if count > 2 else rng.choice((0, 1, 1))
    needy = set(rng.sample(range(count), needy_count))
    others = [i for i in range(count) if i not in needy]
    drawn = [_draw_team(rng, i, i in needy) for i in range(count)]
    for i in sorted(needy):
        helper = drawn[rng.choice(others)]
        drawn[i].helper = helper.name
        helper.robots.append(_Robot(name="", type="wet_worker", spare=True))
    delay = rng.randint(1, 3)
    wet_bound = max(1, sum(1 for t in drawn for r in t.robots if r.spare))
    transfer: Dict[str, Any] = {"max_robots": {"wet_worker": min(2, wet_bound + rng.randint(0, 1))},
                                "delay": delay}
    if rng.random() < 0.5:
        transfer["max_robots"]["dry_worker"] = 1
    if not _cell_sizes(rng, drawn, fit):
        return None
    for team in drawn:
        _name_robots(team)
        _place(rng, team)
    _tags(rng, drawn)
    _origins(rng, drawn)
    horizon = _horizon(drawn, delay)
    if horizon is None or horizon > MAX_HORIZON:
        return None
    for team in drawn:
        _batteries(rng, team, horizon)
    return drawn, {"max_makespan": horizon, "transfer": transfer}


def _draw_team(rng: random.Random, index: int, needy: bool) -> _Team:
    size = (rng.randint(MIN_SIZE[0], MAX_SIZE[0]), rng.randint(MIN_SIZE[1], MAX_SIZE[1]))
    stage_count = rng.randint(1, 3)
    stages = sorted(rng.sample(ALL_STAGES, stage_count), key=ALL_STAGES.index)
    if needy and not set(stages) & set(WET_ONLY):
        stages[rng.randrange(stage_count)] = rng.choice(
            [s for s in WET_ONLY if s not in stages])
        stages.sort(key=ALL_STAGES.index)
    toy_count = rng.randint(1, min(3, MAX_WORK // stage_count, size[0]))
    slots = sorted(rng.sample(range(1, size[0] + 1), toy_count))
    pit_stop = (rng.randint(1, size[0]), rng.randint(1, size[1] - 1))
    secondary = rng.choice(("actions", "actions", "early", "fuel"))
    team = _Team(name=f"team{index + 1}", stages=stages, optimize=["makespan", secondary],
                 size=size, pit_stop=pit_stop, cell_size=0.0,
                 toys=[(f"k{n + 1}", slot) for n, slot in enumerate(slots)], needy=needy)
    dry_ok = not set(stages) & set(WET_ONLY)
    if needy:                     # dry workers only: someone else's wet worker must do the rest
        team.robots = [_Robot("", "dry_worker") for _ in range(rng.randint(1, 2))]
    else:
        first = "dry_worker" if dry_ok and rng.random() < 0.4 else "wet_worker"
        team.robots = [_Robot("", first)]
        team.robots += [_Robot("", rng.choice(("wet_worker", "dry_worker")))
                        for _ in range(rng.randint(0, 2))]
    if rng.random() < 0.5:
        team.robots.append(_Robot("", "charger"))
    for robot in team.robots:
        robot.hardware = "mock" if rng.random() < MOCK_BACKEND_SHARE else HARDWARE_FOR[robot.type]
        can = ROBOT_TYPES[robot.type]["can"]
        tools = [s for s in stages if s in can]
        if robot.type != "charger" and tools and rng.random() < 0.25:
            robot.tool = rng.choice(tools)
    return team


def _cell_sizes(rng: random.Random, teams: Sequence[_Team], fit: Fit) -> bool:
    """Each team's cell size, among those `fit` accepts; False if a team has none. Every
    exchangeable robot may visit any pit stop, and a team's chargers stay home beside them."""
    visitors = sum(1 for t in teams for r in t.robots if ROBOT_TYPES[r.type]["exchangeable"])
    home = max(sum(1 for r in t.robots if not ROBOT_TYPES[r.type]["exchangeable"])
               for t in teams)
    smallest = fit.min_cell(visitors + home)
    for team in teams:
        sizes = [c / 100.0 for c in CELL_SIZES_CM if c / 100.0 >= smallest - 1e-9]
        # A floor's smaller copies are seen too: the sizes seen are a prefix, found by bisection.
        low, high = 0, len(sizes)
        while low < high:
            mid = (low + high) // 2
            if fit.floor_seen(team.size[0] * sizes[mid], team.size[1] * sizes[mid]):
                low = mid + 1
            else:
                high = mid
        if not low:
            return False
        team.cell_size = rng.choice(sizes[:low])
    return True


def _name_robots(team: _Team) -> None:
    prefix = f"t{team.name[len('team'):]}"
    counts: Dict[str, int] = {}
    for robot in team.robots:
        letter = robot.type[0]                 # w, d, c
        counts[letter] = counts.get(letter, 0) + 1
        robot.name = f"{prefix}{letter}{counts[letter]}"
    for robot in team.robots:                  # the spare's hardware was not drawn yet
        if robot.spare:
            robot.hardware = HARDWARE_FOR[robot.type]


def _place(rng: random.Random, team: _Team) -> None:
    """Obstacles and start cells: line cells of toys and the pit stop stay free, every free cell
    stays reachable from the pit stop, only the pit stop holds several robots."""
    width, height = team.size
    keep = {team.pit_stop} | {team.line_cell(slot) for _, slot in team.toys}
    cells = [(x, y) for x in range(1, width + 1) for y in range(1, height + 1)]
    for _ in range(rng.randint(0, max(0, (width * height) // 7))):
        candidates = [c for c in cells if c not in keep and c not in team.obstacles]
        if not candidates:
            break
        cell = rng.choice(candidates)
        blocked = set(team.obstacles) | {cell}
        if len(_distances(team.size, blocked, team.pit_stop)) == len(cells) - len(blocked):
            team.obstacles.append(cell)
    crowd = rng.randint(2, 3) if rng.random() < 0.4 else rng.randint(0, 1)
    free = [c for c in cells if c not in team.obstacles and c != team.pit_stop]
    rng.shuffle(free)
    for i, robot in enumerate(team.robots):
        robot.start = team.pit_stop if i < crowd or not free else free.pop()


def _tags(rng: random.Random, teams: Sequence[_Team]) -> None:
    """Unique ids: half the factories number their tags from 0 (as a lab does, inside the
    shipped tag list), the others use ids anywhere in the family."""
    robots = [r for t in teams for r in t.robots]
    if rng.random() < 0.5 and len(robots) <= TAG_LIST_SIZE:
        ids = list(range(len(robots)))
    else:
        ids = rng.sample(range(TAG_IDS), len(robots))
    for robot, tag in zip(robots, ids):
        robot.tag = tag


def _origins(rng: random.Random, teams: Sequence[_Team]) -> None:
    """Workspaces side by side along map x with a gap of free floor; one in five is turned by a
    multiple of 90 degrees. Each floor's bounding box starts where the previous one ended."""
    cursor = 0.0
    for team in teams:
        yaw = rng.choice((math.pi / 2, math.pi, -math.pi / 2)) if rng.random() < 0.2 else 0.0
        yaw = round(yaw, 4)
        w_m, h_m = team.size[0] * team.cell_size, team.size[1] * team.cell_size
        corners = [(x * math.cos(yaw) - y * math.sin(yaw), x * math.sin(yaw) + y * math.cos(yaw))
                   for x, y in ((0, 0), (w_m, 0), (0, h_m), (w_m, h_m))]
        min_x = min(c[0] for c in corners)
        max_x = max(c[0] for c in corners)
        min_y = min(c[1] for c in corners)
        y_shift = round(rng.uniform(0.0, 1.0), 2)
        team.origin = (round(cursor - min_x, 3), round(y_shift - min_y, 3), yaw)
        cursor += (max_x - min_x) + round(rng.uniform(*FLOOR_GAP_M), 2)


def _batteries(rng: random.Random, team: _Team, horizon: int) -> None:
    """Half the teams set batteries, never below the horizon (a worker does at most one
    battery action per step), so they never decide solvability."""
    if rng.random() < 0.5:
        return
    for robot in team.robots:
        if robot.type != "charger":
            robot.battery = horizon + rng.randint(0, 8)


# -- the bound ------------------------------------------------------------------------------


def _distances(size: Cell, blocked: Set[Cell], source: Cell) -> Dict[Cell, int]:
    """4-connected shortest path lengths from `source` over the grid's free cells."""
    found = {source: 0}
    queue = deque([source])
    while queue:
        x, y = queue.popleft()
        for nxt in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if (1 <= nxt[0] <= size[0] and 1 <= nxt[1] <= size[1] and nxt not in blocked
                    and nxt not in found):
                found[nxt] = found[(x, y)] + 1
                queue.append(nxt)
    return found


def _solo_steps(team: _Team, start: Cell, tool: str) -> int:
    """Steps of one worker doing every stage of every toy in turn from `start` holding `tool`:
    per stage, to the pit stop and change tool (unless held), then the toys west to east."""
    blocked = set(team.obstacles)
    steps, here = 0, start
    for stage in team.stages:
        if tool != stage:
            steps += _distances(team.size, blocked, here)[team.pit_stop] + 1
            here, tool = team.pit_stop, stage
        for _, slot in sorted(team.toys, key=lambda toy: toy[1]):
            target = team.line_cell(slot)
            steps += _distances(team.size, blocked, here)[target] + 1
            here = target
    return steps


def _capable(robot: _Robot, stages: Iterable[str]) -> bool:
    return set(stages) <= set(ROBOT_TYPES[robot.type]["can"])


def _horizon(teams: Sequence[_Team], delay: int) -> Optional[int]:
    """max_makespan: the longest team bound plus slack, or None if a team has no bound."""
    by_name = {t.name: t for t in teams}
    spares_used: Set[str] = set()
    bounds = []
    for team in teams:
        # Getting past the team's other robots (and the borrowed one): a few steps each.
        slack = 2 + len(team.robots)
        if team.needy:
            helper = by_name[team.helper]
            spare = next(r for r in helper.robots if r.spare and r.name not in spares_used)
            spares_used.add(spare.name)
            lend = _distances(helper.size, set(helper.obstacles), spare.start)[helper.pit_stop]
            bounds.append(lend + delay + _solo_steps(team, team.pit_stop, "none") + slack)
            continue
        own = [_solo_steps(team, r.start, r.tool) for r in team.robots
               if not r.spare and _capable(r, team.stages)]
        if not own:
            return None
        bounds.append(min(own) + slack)
    return max(bounds)


# -- YAML -----------------------------------------------------------------------------------


def _flow(value: Any) -> str:
    """A value in YAML flow style (names are plain words, numbers short)."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.4f}".rstrip("0").rstrip(".") if value != int(value) else f"{value:.1f}"
    return str(value)


def _features(teams: Sequence[_Team]) -> List[str]:
    lines = []
    for team in teams:
        notes = []
        if team.needy:
            missing = [s for s in team.stages if s in WET_ONLY]
            notes.append(f"cannot finish alone (no robot of its own can {', '.join(missing)}; "
                         f"{team.helper} has a spare wet worker)")
        crowd = sum(1 for r in team.robots if r.start == team.pit_stop)
        if crowd >= 2:
            notes.append(f"{crowd} robots start at the pit stop")
        if team.origin[2]:
            notes.append(f"workspace turned {math.degrees(team.origin[2]):.0f} deg")
        if notes:
            lines.append(f"#   {team.name}: {'; '.join(notes)}")
    return lines


def _yaml(seed: int, teams_arg: Optional[int], option: str, teams: Sequence[_Team],
          factory: Dict[str, Any]) -> str:
    command = f"cogfactory generate --seed {seed}" + \
        (f" --teams {teams_arg}" if teams_arg is not None else "") + \
        (f" {option}" if option else "")
    name = f"gen_{seed}" + (f"_{teams_arg}t" if teams_arg is not None else "")
    out = [f"# Generated by `{command}` (factory_planning.generate): {len(teams)} teams, "
           f"{sum(len(t.robots) for t in teams)} robots.",
           "# max_makespan bounds a plan that exists: one worker per team doing everything in "
           "turn."]
    out += _features(teams)
    out += ["factory:", f"  name: {name}", f"  max_makespan: {factory['max_makespan']}",
            "  step_duration: 2.0", f"  transfer: {_flow(factory['transfer'])}", "robot_types:"]
    out += [f"  {n}: {_flow(spec)}" for n, spec in ROBOT_TYPES.items()]
    out.append("teams:")
    for team in teams:
        out += [f"  - name: {team.name}", f"    stages: {_flow(team.stages)}",
                f"    optimize: {_flow(team.optimize)}", "    workspace:",
                f"      size: {_flow(team.size)}", f"      pit_stop: {_flow(team.pit_stop)}",
                f"      obstacles: {_flow(sorted(team.obstacles))}",
                f"      cell_size: {_flow(team.cell_size)}",
                f"      origin: {_flow(list(team.origin))}",
                "    toys: " + _flow([{"id": i, "slot": s} for i, s in team.toys]),
                "    robots:"]
        for robot in team.robots:
            entry: Dict[str, Any] = {"name": robot.name, "type": robot.type,
                                     "start": list(robot.start)}
            if robot.type != "charger":
                entry["tool"] = robot.tool
            if robot.battery is not None:
                entry["battery"] = robot.battery
            entry.update(hardware=robot.hardware, tag=robot.tag)
            out.append(f"      - {_flow(entry)}")
    return "\n".join(out) + "\n"
