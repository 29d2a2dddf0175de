"""Scenario model of DESIGN section 3: load, validate, and split into public/private views.

The library is ROS-free. Every violation raises :class:`ScenarioError` with one line of the form
``<file>: <yaml path>: <what was found and the rule>; <how to fix it>``.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Dict, FrozenSet, List, Optional, Sequence, Set, Tuple


from factory_planning import limits
from factory_planning.backends import (BACKEND_ACTIONS, BACKEND_NAMES, CHANGE_TOOL, PROCESS,
                                       backends_for, missing_actions, type_actions)
from factory_planning.inputs import InputError, decode_utf8, describe, load_yaml, read_bytes

Cell = Tuple[int, int]
Point = Tuple[float, float]                 # [m] x, y
Pose2D = Tuple[float, float, float]         # [m, m, rad] x, y, yaw

NAME_RE = re.compile(r"^[a-z][a-z0-9_]*$")
SECONDARY_COSTS = ("actions", "early", "fuel", "time")
HARDWARE_KINDS = ("mock", "youbot", "nxt")
# Who localises the robots at run time (factory.launch `localization:=`, its default first):
# the mocks' ground truth, or each team's overhead camera by the robots' AprilTags.
LOCALIZATIONS = ("ground_truth", "camera")
TAG_IDS = 587                # tag36h11 has ids 0..586
# [m] workspaces whose floors overlap by less than this are taken as touching
FLOOR_TOLERANCE_M = 1e-6
CHARGE = "charge"
NO_TOOL = "none"
BORROWED_PREFIX = "borrowed"

# Geometry defaults of a robot type, used by feasibility checks and time estimates.
DEFAULT_RADIUS_M = 0.15      # [m] footprint radius
DEFAULT_MAX_SPEED = 0.25     # [m/s]
DEFAULT_MAX_ACCEL = 0.5      # [m/s^2]

# Hybrid reasoning (optional team key `feasibility:`, docs/hybrid.md): how each check is
# integrated; absent means the grid rule for moves and no collision checks.
FEASIBILITY_MOVES = ("grid", "pre", "int", "grepl", "repl")
FEASIBILITY_COLLISIONS = ("none", "grepl", "repl")
COLLISION_SCOPES = ("any", "step")      # a GREPL collision constraint holds at any step / its own
DEFAULT_MAX_REPLANS = 200
# Upper bound of `max_replans`: each replan grounds one more part on a long-lived Control, so a
# question needing more than this many rounds is better answered by another method (pre, int).
MAX_REPLANS_LIMIT = 10_000


class ScenarioError(InputError):
    """A scenario violates DESIGN section 3; the message is one line meant for an operator."""


@dataclass(frozen=True)
class RobotType:
    name: str
    exchangeable: bool
    can: FrozenSet[str]
    radius_m: float = DEFAULT_RADIUS_M
    max_speed: float = DEFAULT_MAX_SPEED      # [m/s]
    max_accel: float = DEFAULT_MAX_ACCEL      # [m/s^2]

    @property
    def is_charger(self) -> bool:
        return CHARGE in self.can

    @property
    def stages(self) -> FrozenSet[str]:
        return self.can - {CHARGE}


@dataclass(frozen=True)
class DelayOverride:
    from_team: str
    to_team: str
    type: str
    steps: int


@dataclass(frozen=True)
class TransferSpec:
    max_robots: Dict[str, int]
    delay: int
    delays: Tuple[DelayOverride, ...] = ()


@dataclass(frozen=True)
class Workspace:
    width: int
    height: int
    pit_stop: Cell
    obstacles: FrozenSet[Cell]
    cell_size: float = 0.5                       # [m]
    origin: Tuple[float, float, float] = (0.0, 0.0, 0.0)   # [m, m, rad] workspace frame in map

    def inside(self, cell: Cell) -> bool:
        return 1 <= cell[0] <= self.width and 1 <= cell[1] <= self.height

    def free(self, cell: Cell) -> bool:
        return self.inside(cell) and cell not in self.obstacles

    def cells(self) -> List[Cell]:
        return [(x, y) for y in range(1, self.height + 1) for x in range(1, self.width + 1)]

    def line_cell(self, slot: int) -> Cell:
        """Cell from which a worker processes the toy at line position `slot`."""
        return (slot, self.height)

    # -- geometry (DESIGN section 3) --------------------------------------------------------
    # The one Python home of cell <-> workspace frame <-> map conversions (C++:
    # factory_geometry). Cell (x, y) covers [(x-1)*c, x*c) x [(y-1)*c, y*c) of the workspace
    # frame `<team>/workspace`, c = cell_size; that frame sits in map at `origin`.

    def cell_centre_local(self, cell: Cell) -> Point:
        """Centre of a cell in the workspace frame [m]."""
        return ((cell[0] - 0.5) * self.cell_size, (cell[1] - 0.5) * self.cell_size)

    def cell_at_local(self, point: Point) -> Cell:
        """The cell holding a workspace-frame point (half-open cells); may be off the grid."""
        return (math.floor(point[0] / self.cell_size) + 1,
                math.floor(point[1] / self.cell_size) + 1)

    def to_map(self, point: Point) -> Point:
        """A workspace-frame point in map [m]."""
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return (ox + c * point[0] - s * point[1], oy + s * point[0] + c * point[1])

    def to_local(self, point: Point) -> Point:
        """A map point in the workspace frame [m]."""
        ox, oy, yaw = self.origin
        dx, dy = point[0] - ox, point[1] - oy
        c, s = math.cos(yaw), math.sin(yaw)
        return (c * dx + s * dy, -s * dx + c * dy)

    def cell_pose(self, cell: Cell) -> Pose2D:
        """Centre of a cell in map with the workspace's yaw: (x [m], y [m], yaw [rad])."""
        x, y = self.to_map(self.cell_centre_local(cell))
        return (x, y, self.origin[2])

    def cell_at(self, point: Point) -> Cell:
        """The cell holding a map point (half-open cells); may be off the grid."""
        return self.cell_at_local(self.to_local(point))


@dataclass(frozen=True)
class Toy:
    id: str
    slot: int


@dataclass(frozen=True)
class Robot:
    name: str
    type: str
    start: Cell
    tool: str = NO_TOOL
    battery: Optional[int] = None
    hardware: str = "mock"
    tag: Optional[int] = None


@dataclass(frozen=True)
class FeasibilitySpec:
    """A team's `feasibility:` entry: integration method per check, extra obstacle boxes [m]
    (min_x, min_y, max_x, max_y in the workspace frame) known only to the motion checker, and
    the bound on replans of one question."""
    moves: str = "grid"
    collisions: str = "none"
    boxes: Tuple[Tuple[float, float, float, float], ...] = ()
    max_replans: int = DEFAULT_MAX_REPLANS
    collision_scope: str = "any"


@dataclass(frozen=True)
class Team:
    name: str
    stages: Tuple[str, ...]
    optimize: Tuple[str, ...]
    workspace: Workspace
    toys: Tuple[Toy, ...]
    robots: Tuple[Robot, ...]
    feasibility: Optional[FeasibilitySpec] = None      # None: grid rule, no checker

    @property
    def secondary_cost(self) -> Optional[str]:
        return self.optimize[1] if len(self.optimize) > 1 else None

    def robot(self, name: str) -> Robot:
        for robot in self.robots:
            if robot.name == name:
                return robot
        raise KeyError(name)

    def toy(self, toy_id: str) -> Toy:
        for toy in self.toys:
            if toy.id == toy_id:
                return toy
        raise KeyError(toy_id)

    def type_capacities(self) -> Dict[str, int]:
        """Battery capacity per robot type: the largest of the team's robots of that type that
        have a battery. A borrowed robot of a type arrives full at this capacity; a type missing
        here has no battery model in this team."""
        capacities: Dict[str, int] = {}
        for robot in self.robots:
            if robot.battery is not None:
                capacities[robot.type] = max(capacities.get(robot.type, 0), robot.battery)
        return capacities


@dataclass(frozen=True)
class Scenario:
    name: str
    max_makespan: int
    step_duration: float                   # [s] execution time of one plan step
    transfer: TransferSpec
    robot_types: Dict[str, RobotType]
    teams: Tuple[Team, ...]
    source: str = "<memory>"               # file name used in messages
    raw: Dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    # pairs of teams whose workspaces may overlap on the floor (factory.shared_floor)
    shared_floor: FrozenSet[FrozenSet[str]] = frozenset()

    def team(self, name: str) -> Team:
        for team in self.teams:
            if team.name == name:
                return team
        raise KeyError(name)

    @property
    def team_names(self) -> List[str]:
        return [team.name for team in self.teams]

    @property
    def exchangeable_types(self) -> List[str]:
        """Types that may move between teams, in the order of `transfer.max_robots`."""
        return [x for x in self.transfer.max_robots if self.robot_types[x].exchangeable]

    def delay(self, from_team: str, to_team: str, robot_type: str) -> int:
        return transfer_delay(self.transfer, from_team, to_team, robot_type)


def transfer_delay(transfer: TransferSpec, from_team: str, to_team: str, robot_type: str) -> int:
    """Delay(i, j, x) in steps: the override for the pair and type, else the default."""
    for override in transfer.delays:
        if (override.from_team, override.to_team, override.type) == (from_team, to_team,
                                                                     robot_type):
            return override.steps
    return transfer.delay


def delay_table(transfer: TransferSpec) -> Dict[Tuple[str, str, str], int]:
    """The overrides by (from, to, type), for many look-ups (the default is transfer.delay)."""
    return {(o.from_team, o.to_team, o.type): o.steps for o in transfer.delays}


# ---------------------------------------------------------------------------------------------
# Public / private views (privacy, DESIGN section 3)
# ---------------------------------------------------------------------------------------------

def public_view(scenario: Scenario) -> Dict[str, Any]:
    """What the mediator may see: the `factory:` section and the team names, nothing else."""
    return {"factory": _deep_copy(scenario.raw["factory"]), "teams": list(scenario.team_names)}


def team_view(scenario: Scenario, team_name: str) -> Dict[str, Any]:
    """What one team may see: its own entry, the robot types and the factory limits.

    The result is itself a valid scenario document with one team, so a team node loads it with
    :func:`parse_scenario`. Other teams' names, workspaces and delays are left out.
    """
    raw_team = next(t for t in scenario.raw["teams"] if t["name"] == team_name)
    factory = scenario.raw["factory"]
    private_factory = {k: _deep_copy(factory[k]) for k in ("name", "max_makespan", "step_duration")
                       if k in factory}
    if "transfer" in factory and "max_robots" in factory["transfer"]:
        private_factory["transfer"] = {"max_robots": _deep_copy(factory["transfer"]["max_robots"])}
    return {"factory": private_factory,
            "robot_types": _deep_copy(scenario.raw["robot_types"]),
            "teams": [_deep_copy(raw_team)]}


def _deep_copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_deep_copy(v) for v in value]
    return value


# ---------------------------------------------------------------------------------------------
# Loading and validation
# ---------------------------------------------------------------------------------------------

def load_scenario(path: str) -> Scenario:
    """Read and validate a scenario file; raises ScenarioError with a one-line message."""
    data = read_bytes(path, limits.MAX_SCENARIO_BYTES, "scenario file", ScenarioError)
    return parse_scenario_bytes(data, os.path.basename(path))


def parse_scenario_bytes(data: bytes, source: str = "<memory>") -> Scenario:
    """A scenario from the bytes of a file: strict UTF-8, then `parse_scenario_text`."""
    return parse_scenario_text(decode_utf8(data, source, ScenarioError), source)


def parse_scenario_text(text: str, source: str = "<memory>") -> Scenario:
    """A scenario from YAML text (a file's or a node parameter's), checked before it is built
    (size, nesting, duplicate keys, integer literals: `factory_planning.inputs`)."""
    if not isinstance(text, str):
        raise ScenarioError(f"{source}: expected the scenario as YAML text, found "
                            f"{describe(text)}; pass `cogfactory view SCENARIO --team TEAM`")
    if len(text) > limits.MAX_SCENARIO_BYTES:
        raise ScenarioError(f"{source}: the scenario text has {len(text)} characters (limit "
                            f"{limits.MAX_SCENARIO_BYTES}); this is not a scenario")
    return parse_scenario(load_yaml(text, source, ScenarioError), source)


def parse_scenario(document: Any, source: str = "<memory>") -> Scenario:
    return _Parser(source).scenario(document)


class _Parser:
    """Walks the YAML document, keeping the YAML path for messages. Every list is measured
    against its limit (`factory_planning.limits`) before it is looped over, every name and
    number is type-checked before it is compared, hashed or stored, and duplicates are found
    with sets (linear time)."""

    def __init__(self, source: str):
        self.source = source

    # -- error helpers -------------------------------------------------------------------------

    def fail(self, path: str, problem: str, fix: str) -> None:
        where = f"{path}: " if path else ""
        raise ScenarioError(f"{self.source}: {where}{problem}; {fix}")

    def mapping(self, value: Any, path: str, required: Sequence[str],
                optional: Sequence[str] = ()) -> Dict[str, Any]:
        if not isinstance(value, dict):
            self.fail(path or "<top level>", f"expected a mapping, found {describe(value)}",
                      f"write it as keys: {', '.join(required)}")
        for key in value:
            if key not in required and key not in optional:
                allowed = ", ".join(list(required) + list(optional))
                self.fail(_join(path, _key(key)), "unknown key",
                          f"remove it or use one of: {allowed}")
        for key in required:
            if key not in value:
                self.fail(_join(path, key), "missing required key", f"add `{key}:`")
        return value

    def integer(self, value: Any, path: str, minimum: Optional[int] = None,
                maximum: Optional[int] = None, what: str = "") -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(path, f"expected an integer, found {describe(value)}",
                      "write a whole number")
        if minimum is not None and value < minimum:
            self.fail(path, f"{value} is below {minimum}{what}",
                      f"use a value of at least {minimum}")
        if maximum is not None and value > maximum:
            self.fail(path, f"{value} is above {maximum}{what}",
                      f"use a value of at most {maximum}")
        return value

    def number(self, value: Any, path: str, positive: bool = False,
               maximum: float = limits.MAX_COORDINATE_M) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(path, f"expected a number, found {describe(value)}", "write a number")
        if isinstance(value, int) and abs(value) > maximum:        # before float(): no overflow
            self.fail(path, f"{value} is above {maximum:g} (limit)",
                      f"use a value of at most {maximum:g}")
        value = float(value)
        if not math.isfinite(value):
            self.fail(path, f"{value} is not a finite number", "write a finite number")
        if positive and value <= 0:
            self.fail(path, f"{value:g} must be greater than 0", "use a positive value")
        if abs(value) > maximum:
            self.fail(path, f"{value:g} is above {maximum:g} (limit)",
                      f"use a value of at most {maximum:g}")
        return value

    def numbers(self, value: Any, path: str, count: int, form: str, fix: str) -> List[float]:
        """A list of `count` finite numbers within the coordinate limit."""
        if not isinstance(value, list) or len(value) != count or any(
                isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
            self.fail(path, f"expected {form}, found {describe(value)}", fix)
        return [self.number(v, f"{path}[{i}]") for i, v in enumerate(value)]

    def boolean(self, value: Any, path: str) -> bool:
        if not isinstance(value, bool):
            self.fail(path, f"expected true or false, found {describe(value)}",
                      "write true or false")
        return value

    def name(self, value: Any, path: str, what: str) -> str:
        if (not isinstance(value, str) or len(value) > limits.MAX_NAME_LENGTH
                or not NAME_RE.match(value)):
            self.fail(path, f"{describe(value)} is not a valid {what} name",
                      f"use lower-case letters, digits and _ , starting with a letter, at most "
                      f"{limits.MAX_NAME_LENGTH} characters")
        return value

    def sequence(self, value: Any, path: str, what: str, limit: int) -> List[Any]:
        if not isinstance(value, list):
            self.fail(path, f"expected a list of {what}, found {describe(value)}",
                      f"write a YAML list of {what}")
        if len(value) > limit:
            self.fail(path, f"{len(value)} {what} (limit {limit})",
                      f"list at most {limit} {what}")
        return value

    def cell(self, value: Any, path: str, workspace_size: Cell) -> Cell:
        if (not isinstance(value, list) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, int) for v in value)):
            self.fail(path, f"expected a cell [x, y], found {describe(value)}",
                      "write two whole numbers, e.g. [1, 2]")
        cell = (value[0], value[1])
        width, height = workspace_size
        if not (1 <= cell[0] <= width and 1 <= cell[1] <= height):
            self.fail(path, f"[{cell[0]}, {cell[1]}] is outside the {width}x{height} grid",
                      f"use x in 1..{width} and y in 1..{height}")
        return cell

    def choice(self, value: Any, path: str, allowed: Sequence[str], what: str) -> str:
        if not isinstance(value, str) or value not in allowed:
            self.fail(path, f"{describe(value)} is not a {what}",
                      f"use one of: {', '.join(allowed)}")
        return value

    # -- document ------------------------------------------------------------------------------

    def scenario(self, document: Any) -> Scenario:
        if document is None:
            self.fail("", "the file is empty",
                      "write the factory:, robot_types: and teams: sections")
        top = self.mapping(document, "", ("factory", "robot_types", "teams"))
        factory = self.mapping(top["factory"], "factory", ("name", "max_makespan"),
                               ("step_duration", "transfer", "shared_floor"))
        name = self.name(factory["name"], "factory.name", "factory")
        max_makespan = self.integer(factory["max_makespan"], "factory.max_makespan", minimum=1,
                                    maximum=limits.MAX_MAKESPAN,
                                    what=" (a plan needs at least one step)")
        step_duration = self.number(factory.get("step_duration", 2.0), "factory.step_duration",
                                    positive=True, maximum=limits.MAX_STEP_DURATION_S)
        robot_types = self.robot_types(top["robot_types"])
        teams_raw = self.sequence(top["teams"], "teams", "teams", limits.MAX_TEAMS)
        if not teams_raw:
            self.fail("teams", "the factory has no team", "add at least one team")
        team_names: Dict[str, str] = {}
        for index, team in enumerate(teams_raw):
            path = f"teams[{index}]"
            team = self.mapping(team, path, ("name", "stages", "workspace", "robots"),
                                ("optimize", "toys", "feasibility"))
            team_name = self.name(team["name"], f"{path}.name", "team")
            if team_name in team_names:
                self.fail(f"{path}.name", f"team name {team_name} is already used by "
                          f"{team_names[team_name]}", "give every team its own name")
            team_names[team_name] = path
        transfer = self.transfer(factory.get("transfer", {}), robot_types, team_names)
        shared_floor = self.shared_floor(factory.get("shared_floor", []), team_names)
        robot_names: Dict[str, str] = {}
        tags: Dict[int, str] = {}
        teams = tuple(self.team(raw, f"teams[{i}]", robot_types, robot_names, tags)
                      for i, raw in enumerate(teams_raw))
        for i, team in enumerate(teams):
            self.grounding_size(team, f"teams[{i}]", transfer, max_makespan)
        self.floor_overlaps(teams, shared_floor)
        return Scenario(name=name, max_makespan=max_makespan, step_duration=step_duration,
                        transfer=transfer, robot_types=robot_types, teams=teams,
                        source=self.source, raw=document, shared_floor=shared_floor)

    def shared_floor(self, value: Any, team_names: Dict[str, str]) -> FrozenSet[FrozenSet[str]]:
        """`factory.shared_floor`: pairs of teams whose workspaces may overlap on the floor."""
        path = "factory.shared_floor"
        most = len(team_names) * (len(team_names) - 1) // 2
        pairs: Dict[FrozenSet[str], str] = {}
        for i, raw in enumerate(self.sequence(value, path, "team pairs", max(1, most))):
            pair_path = f"{path}[{i}]"
            if not isinstance(raw, list) or len(raw) != 2:
                self.fail(pair_path, f"expected a pair of teams [team_a, team_b], found "
                          f"{describe(raw)}", "write two team names, e.g. [team1, team2]")
            for j, team in enumerate(raw):
                if not isinstance(team, str) or team not in team_names:
                    self.fail(f"{pair_path}[{j}]", f"unknown team {describe(team)}",
                              f"use one of: {', '.join(team_names)}")
            if raw[0] == raw[1]:
                self.fail(pair_path, f"{raw[0]} is paired with itself",
                          "name two different teams")
            pair = frozenset(raw)
            if pair in pairs:
                self.fail(pair_path, f"{raw[0]} and {raw[1]} are already paired in "
                          f"{pairs[pair]}", "list each pair once")
            pairs[pair] = pair_path
        return frozenset(pairs)

    def floor_overlaps(self, teams: Sequence[Team],
                       shared_floor: FrozenSet[FrozenSet[str]]) -> None:
        """Refuse two workspaces whose floor rectangles (origin, yaw, size x cell_size in map)
        overlap, unless factory.shared_floor pairs them: a robot of one team would drive into
        the other's cells, which neither plan knows about."""
        corners = [workspace_corners(t.workspace) for t in teams]
        for j, team in enumerate(teams):
            for i in range(j):
                other = teams[i]
                if frozenset((team.name, other.name)) in shared_floor:
                    continue
                depth = overlap_depth(corners[i], corners[j])
                if depth <= FLOOR_TOLERANCE_M:
                    continue
                self.fail(f"teams[{j}].workspace", f"the floor of {team.name} overlaps the floor "
                          f"of {other.name} (teams[{i}]) by {depth:.3g} m (each workspace is "
                          "size x cell_size from its origin in map; floors must not overlap)",
                          f"move the origin of one{_clear_origin_hint(other, team, j)}, or "
                          f"declare them shared: factory.shared_floor: [[{other.name}, "
                          f"{team.name}]]")

    def grounding_size(self, team: Team, path: str, transfer: TransferSpec,
                       max_makespan: int) -> None:
        """Refuse a team whose planning problem the encoding could not ground in reasonable
        memory (limits.MAX_GROUND_ATOMS): position atoms per robot (own and borrowable),
        free cell and step, plus battery levels per robot and step."""
        ws = team.workspace
        free = ws.width * ws.height - len(ws.obstacles)
        robots = len(team.robots) + sum(transfer.max_robots.values())
        steps = max_makespan + 1
        atoms = free * robots * steps + sum((r.battery or 0) + 1 for r in team.robots) * steps
        if atoms > limits.MAX_GROUND_ATOMS:
            self.fail(path, f"the planning problem is too large: {free} free cells x {robots} "
                      f"robots (own and borrowable) x {steps} steps ~ {atoms} atoms (limit "
                      f"{limits.MAX_GROUND_ATOMS})",
                      "use a smaller grid, fewer robots, smaller transfer bounds or a smaller "
                      "max_makespan")

    def robot_types(self, value: Any) -> Dict[str, RobotType]:
        if not isinstance(value, dict) or not value:
            self.fail("robot_types", f"expected a mapping of robot types, found {describe(value)}",
                      "define at least one type, e.g. wet_worker: {exchangeable: true, can: [cut]}")
        if len(value) > limits.MAX_ROBOT_TYPES:
            self.fail("robot_types", f"{len(value)} robot types (limit {limits.MAX_ROBOT_TYPES})",
                      f"define at most {limits.MAX_ROBOT_TYPES} types")
        types: Dict[str, RobotType] = {}
        for type_name, spec in value.items():
            path = f"robot_types.{_key(type_name)}"
            self.name(type_name, path, "robot type")
            spec = self.mapping(spec, path, ("exchangeable", "can"),
                                ("radius", "max_speed", "max_accel"))
            exchangeable = self.boolean(spec["exchangeable"], f"{path}.exchangeable")
            can = self.sequence(spec["can"], f"{path}.can", "stages", limits.MAX_STAGES + 1)
            if not can:
                self.fail(f"{path}.can", "the type can do nothing",
                          "list the stages it can do, or `charge`")
            for i, capability in enumerate(can):
                self.name(capability, f"{path}.can[{i}]", "stage")
            capabilities = frozenset(can)
            if CHARGE in capabilities and len(capabilities) > 1:
                self.fail(f"{path}.can", "a charger type cannot also process stages",
                          "split it into a charger type and a worker type")
            if CHARGE in capabilities and exchangeable:
                self.fail(f"{path}.exchangeable", "chargers are never exchanged between teams",
                          "set exchangeable: false")
            types[type_name] = RobotType(
                name=type_name, exchangeable=exchangeable, can=capabilities,
                radius_m=self.number(spec.get("radius", DEFAULT_RADIUS_M), f"{path}.radius",
                                     positive=True, maximum=limits.MAX_ROBOT_SIZE_M),
                max_speed=self.number(spec.get("max_speed", DEFAULT_MAX_SPEED),
                                      f"{path}.max_speed", positive=True,
                                      maximum=limits.MAX_SPEED),
                max_accel=self.number(spec.get("max_accel", DEFAULT_MAX_ACCEL),
                                      f"{path}.max_accel", positive=True,
                                      maximum=limits.MAX_SPEED))
        return types

    def transfer(self, value: Any, robot_types: Dict[str, RobotType],
                 team_names: Dict[str, str]) -> TransferSpec:
        path = "factory.transfer"
        spec = self.mapping(value, path, (), ("max_robots", "delay", "delays"))
        max_robots_raw = spec.get("max_robots", {})
        if not isinstance(max_robots_raw, dict):
            self.fail(f"{path}.max_robots", f"expected a mapping type: count, found "
                      f"{describe(max_robots_raw)}", "write e.g. {wet_worker: 2}")
        max_robots: Dict[str, int] = {}
        for type_name, count in max_robots_raw.items():
            type_path = f"{path}.max_robots.{_key(type_name)}"
            self.known_type(type_name, type_path, robot_types)
            if not robot_types[type_name].exchangeable:
                self.fail(type_path, f"{type_name} is not exchangeable",
                          "remove it, or set exchangeable: true in robot_types")
            max_robots[type_name] = self.integer(count, type_path, minimum=0,
                                                 maximum=limits.MAX_TRANSFER_ROBOTS)
        delay = self.integer(spec.get("delay", 0), f"{path}.delay", minimum=0,
                             maximum=limits.MAX_DELAY,
                             what=" (a transfer cannot arrive before it leaves)")
        overrides = []
        seen: Dict[Tuple[str, str, str], str] = {}
        most = len(team_names) * (len(team_names) - 1) * max(1, len(max_robots))
        for i, raw in enumerate(self.sequence(spec.get("delays", []), f"{path}.delays",
                                              "delay overrides", most)):
            item_path = f"{path}.delays[{i}]"
            raw = self.mapping(raw, item_path, ("from", "to", "type", "steps"))
            for key in ("from", "to"):
                if not isinstance(raw[key], str) or raw[key] not in team_names:
                    self.fail(f"{item_path}.{key}", f"unknown team {describe(raw[key])}",
                              f"use one of: {', '.join(team_names)}")
            if raw["from"] == raw["to"]:
                self.fail(item_path, "a team cannot transfer robots to itself",
                          "use two different teams")
            self.known_type(raw["type"], f"{item_path}.type", robot_types)
            if raw["type"] not in max_robots:
                self.fail(f"{item_path}.type", f"{raw['type']} has no transfer bound",
                          "add it to factory.transfer.max_robots")
            steps = self.integer(raw["steps"], f"{item_path}.steps", minimum=0,
                                 maximum=limits.MAX_DELAY,
                                 what=" (a transfer cannot arrive before it leaves)")
            key = (raw["from"], raw["to"], raw["type"])
            if key in seen:
                self.fail(item_path, f"a second delay for {key[0]} -> {key[1]} {key[2]} (the "
                          f"first is {seen[key]})", "give one delay per pair and type")
            seen[key] = item_path
            overrides.append(DelayOverride(raw["from"], raw["to"], raw["type"], steps))
        return TransferSpec(max_robots=max_robots, delay=delay, delays=tuple(overrides))

    def known_type(self, type_name: Any, path: str, robot_types: Dict[str, RobotType]) -> str:
        if not isinstance(type_name, str) or type_name not in robot_types:
            self.fail(path, f"unknown robot type {describe(type_name)}",
                      f"use one of: {', '.join(robot_types)}")
        return type_name

    def team(self, raw: Dict[str, Any], path: str, robot_types: Dict[str, RobotType],
             robot_names: Dict[str, str], tags: Dict[int, str]) -> Team:
        name = raw["name"]
        stages_raw = self.sequence(raw["stages"], f"{path}.stages", "stages", limits.MAX_STAGES)
        if not stages_raw:
            self.fail(f"{path}.stages", "the team has no stage", "list the stages of its toys")
        stages: List[str] = []
        for i, stage in enumerate(stages_raw):
            stage_path = f"{path}.stages[{i}]"
            self.name(stage, stage_path, "stage")
            if stage in stages:
                self.fail(stage_path, f"stage {stage} is listed twice", "list each stage once")
            if stage in (CHARGE, NO_TOOL):
                self.fail(stage_path, f"{stage} is reserved", "rename the stage")
            if not any(stage in t.stages for t in robot_types.values()):
                self.fail(stage_path, f"no robot type can do stage {stage}",
                          "add it to the `can` list of a robot type")
            stages.append(stage)
        optimize = self.optimize(raw.get("optimize", ["makespan", "actions"]), f"{path}.optimize")
        workspace = self.workspace(raw["workspace"], f"{path}.workspace")
        toys = self.toys(raw.get("toys", []), f"{path}.toys", workspace)
        robots = self.robots(raw["robots"], f"{path}.robots", workspace, stages, robot_types,
                             robot_names, tags)
        return Team(name=name, stages=tuple(stages), optimize=optimize, workspace=workspace,
                    toys=toys, robots=robots,
                    feasibility=self.feasibility(raw.get("feasibility"), f"{path}.feasibility",
                                                 workspace))

    def optimize(self, value: Any, path: str) -> Tuple[str, ...]:
        items = self.sequence(value, path, "criteria", 2)
        if not items or items[0] != "makespan":
            self.fail(path, f"{describe(value)} does not start with makespan",
                      "write [makespan] or [makespan, actions|early|fuel|time]")
        if len(items) == 2 and (not isinstance(items[1], str) or items[1] not in SECONDARY_COSTS):
            self.fail(path, f"{describe(value)} is not a known optimisation",
                      f"write [makespan] or [makespan, one of {'|'.join(SECONDARY_COSTS)}]")
        return tuple(items)

    def workspace(self, value: Any, path: str) -> Workspace:
        spec = self.mapping(value, path, ("size", "pit_stop"), ("obstacles", "cell_size", "origin"))
        size = spec["size"]
        if (not isinstance(size, list) or len(size) != 2
                or any(isinstance(v, bool) or not isinstance(v, int) for v in size)):
            self.fail(f"{path}.size", f"expected [columns, rows], found {describe(size)}",
                      "write two whole numbers, e.g. [5, 3]")
        if size[0] <= 0 or size[1] <= 0:
            self.fail(f"{path}.size", f"{describe(size)} has a size <= 0",
                      "use at least one column and one row")
        side = limits.MAX_GRID_SIDE
        if size[0] > side or size[1] > side or size[0] * size[1] > limits.MAX_GRID_CELLS:
            self.fail(f"{path}.size", f"{describe(size)} is too large (limit {side} cells a "
                      f"side, {limits.MAX_GRID_CELLS} cells)",
                      "split the workspace between teams or use larger cells")
        grid = (size[0], size[1])
        obstacles: Set[Cell] = set()
        for i, raw in enumerate(self.sequence(spec.get("obstacles", []), f"{path}.obstacles",
                                              "cells", grid[0] * grid[1])):
            cell = self.cell(raw, f"{path}.obstacles[{i}]", grid)
            if cell in obstacles:
                self.fail(f"{path}.obstacles[{i}]", f"{list(cell)} is listed twice",
                          "list each obstacle cell once")
            obstacles.add(cell)
        pit_stop = self.cell(spec["pit_stop"], f"{path}.pit_stop", grid)
        if pit_stop in obstacles:
            self.fail(f"{path}.pit_stop", f"{list(pit_stop)} is an obstacle cell",
                      "move the pit stop or the obstacle")
        cell_size = self.number(spec.get("cell_size", 0.5), f"{path}.cell_size", positive=True,
                                maximum=limits.MAX_CELL_SIZE_M)
        origin = self.numbers(spec.get("origin", [0.0, 0.0, 0.0]), f"{path}.origin", 3,
                              "[x, y, yaw]", "write three numbers in metres and radians, e.g. "
                              "[0.0, 0.0, 0.0]")
        return Workspace(width=grid[0], height=grid[1], pit_stop=pit_stop,
                         obstacles=frozenset(obstacles), cell_size=cell_size,
                         origin=(origin[0], origin[1], origin[2]))

    def feasibility(self, value: Any, path: str,
                    workspace: Workspace) -> Optional[FeasibilitySpec]:
        if value is None:
            return None
        spec = self.mapping(value, path, (), ("moves", "collisions", "boxes", "max_replans",
                                        "collision_scope"))
        methods = {}
        for key, allowed, default in (("moves", FEASIBILITY_MOVES, "grid"),
                                      ("collisions", FEASIBILITY_COLLISIONS, "none"),
                                      ("collision_scope", COLLISION_SCOPES, "any")):
            methods[key] = self.choice(spec.get(key, default), f"{path}.{key}", allowed,
                                       f"{key} method")
        width_m = workspace.width * workspace.cell_size
        height_m = workspace.height * workspace.cell_size
        boxes = []
        for i, raw in enumerate(self.sequence(spec.get("boxes", []), f"{path}.boxes",
                                              "boxes", limits.MAX_BOXES)):
            box_path = f"{path}.boxes[{i}]"
            x0, y0, x1, y1 = self.numbers(raw, box_path, 4, "[min_x, min_y, max_x, max_y]",
                                          "write four numbers in metres")
            if not (0 <= x0 < x1 <= width_m and 0 <= y0 < y1 <= height_m):
                self.fail(box_path, f"{describe(raw)} is not a box inside the "
                          f"{width_m:g} x {height_m:g} m workspace",
                          "use 0 <= min < max <= the workspace size")
            boxes.append((x0, y0, x1, y1))
        max_replans = self.integer(spec.get("max_replans", DEFAULT_MAX_REPLANS),
                                   f"{path}.max_replans", minimum=1, maximum=MAX_REPLANS_LIMIT)
        return FeasibilitySpec(moves=methods["moves"], collisions=methods["collisions"],
                               boxes=tuple(boxes), max_replans=max_replans,
                               collision_scope=methods["collision_scope"])

    def toys(self, value: Any, path: str, workspace: Workspace) -> Tuple[Toy, ...]:
        toys: List[Toy] = []
        ids: Set[str] = set()
        for i, raw in enumerate(self.sequence(value, path, "toys", limits.MAX_TOYS_PER_TEAM)):
            toy_path = f"{path}[{i}]"
            raw = self.mapping(raw, toy_path, ("id", "slot"))
            toy_id = self.name(raw["id"], f"{toy_path}.id", "toy")
            if toy_id in ids:
                self.fail(f"{toy_path}.id", f"toy id {toy_id} is already used",
                          "give every toy of a team its own id")
            ids.add(toy_id)
            slot = self.integer(raw["slot"], f"{toy_path}.slot")
            if not 1 <= slot <= workspace.width:
                self.fail(f"{toy_path}.slot",
                          f"slot {slot} is outside the line 1..{workspace.width}",
                          f"use a slot in 1..{workspace.width}")
            line_cell = workspace.line_cell(slot)
            if line_cell in workspace.obstacles:
                self.fail(f"{toy_path}.slot", f"the cell {list(line_cell)} in front of slot {slot} "
                          "is an obstacle", "move the toy or the obstacle")
            toys.append(Toy(id=toy_id, slot=slot))
        return tuple(toys)

    def robots(self, value: Any, path: str, workspace: Workspace, stages: List[str],
               robot_types: Dict[str, RobotType], robot_names: Dict[str, str],
               tags: Dict[int, str]) -> Tuple[Robot, ...]:
        robots: List[Robot] = []
        occupied: Dict[Cell, str] = {}
        for i, raw in enumerate(self.sequence(value, path, "robots",
                                              limits.MAX_ROBOTS_PER_TEAM)):
            robot_path = f"{path}[{i}]"
            raw = self.mapping(raw, robot_path, ("name", "type", "start"),
                               ("tool", "battery", "hardware", "tag"))
            name = self.name(raw["name"], f"{robot_path}.name", "robot")
            if name.startswith(BORROWED_PREFIX):
                self.fail(f"{robot_path}.name", f"{name} starts with the reserved word borrowed",
                          "rename the robot")
            if name in robot_names:
                self.fail(f"{robot_path}.name", f"robot name {name} is already used by "
                          f"{robot_names[name]}", "robot names must be unique in the factory")
            robot_names[name] = robot_path
            type_name = self.known_type(raw["type"], f"{robot_path}.type", robot_types)
            robot_type = robot_types[type_name]
            start = self.cell(raw["start"], f"{robot_path}.start", (workspace.width,
                                                                    workspace.height))
            if start in workspace.obstacles:
                self.fail(f"{robot_path}.start", f"{list(start)} is an obstacle cell",
                          "move the robot or the obstacle")
            if start in occupied and start != workspace.pit_stop:
                self.fail(f"{robot_path}.start", f"{list(start)} is already taken by "
                          f"{occupied[start]}", "only the pit stop may hold several robots")
            occupied[start] = name
            tool = raw.get("tool", NO_TOOL)
            if tool != NO_TOOL:
                if robot_type.is_charger:
                    self.fail(f"{robot_path}.tool", "a charger holds no tool",
                              "remove the tool or write tool: none")
                if not isinstance(tool, str) or tool not in stages:
                    self.fail(f"{robot_path}.tool", f"unknown tool {describe(tool)}",
                              f"use none or one of the team's stages: {', '.join(stages)}")
            battery = raw.get("battery")
            if battery is not None:
                battery = self.integer(battery, f"{robot_path}.battery", minimum=1,
                                       maximum=limits.MAX_BATTERY)
            hardware = raw.get("hardware", "mock")
            if not isinstance(hardware, str) or hardware not in HARDWARE_KINDS:
                self.fail(f"{robot_path}.hardware", f"unknown hardware {describe(hardware)}",
                          f"use one of: {', '.join(HARDWARE_KINDS)}")
            self.hardware_can(name, robot_type, hardware, f"{robot_path}.hardware")
            tag = raw.get("tag")
            if tag is not None:
                tag = self.integer(tag, f"{robot_path}.tag", minimum=0, maximum=TAG_IDS - 1,
                                   what=" (tag36h11 has ids 0..586)")
                if tag in tags:
                    self.fail(f"{robot_path}.tag", f"tag {tag} is already used by {tags[tag]}",
                              "give every robot its own AprilTag id")
                tags[tag] = name
            robots.append(Robot(name=name, type=type_name, start=start, tool=tool,
                                battery=battery, hardware=hardware, tag=tag))
        return tuple(robots)


    def hardware_can(self, name: str, robot_type: RobotType, hardware: str, path: str) -> None:
        """Refuse a robot whose type needs an action (DESIGN section 4) that its backend's driver
        refuses at run time with INVALID_GOAL (factory_planning.backends)."""
        needed = type_actions(robot_type.can)
        missing = missing_actions(hardware, needed)
        if not missing:
            return
        role = "charger" if robot_type.is_charger else "worker"
        kind = "a charger, which charges" if robot_type.is_charger else \
            "a worker, which changes tools and processes"
        what = kind if robot_type.name == role else f"{robot_type.name}: {kind}"
        if {CHANGE_TOOL, PROCESS} <= BACKEND_ACTIONS[hardware]:
            instead = "a worker type (one whose `can` lists stages)"
        else:
            instead = "a charger type (can: [charge]), which only moves and charges"
        machine = BACKEND_NAMES[hardware]
        self.fail(path, f"{name} is {_article(what)}, but {_article(machine)} cannot (its driver "
                  f"refuses {_actions_text(missing)} with INVALID_GOAL)",
                  f"use hardware: {' or '.join(backends_for(needed))} (or mock) for a {role}, "
                  f"or give the {machine} {instead}")


def untagged_robots(scenario: Scenario) -> List[str]:
    """Robots without a `tag:`, in scenario order."""
    return [r.name for t in scenario.teams for r in t.robots if r.tag is None]


def camera_needs_tags(untagged: Sequence[str]) -> str:
    """The camera-localisation rule on tags and its fix, for `check_localization` and the
    bring-up's check of its options (factory_bringup), which have the same facts."""
    verb = "has" if len(untagged) == 1 else "have"
    return (f"localization:=camera needs a `tag:` on every robot; {', '.join(untagged)} {verb} "
            f"none (the overhead cameras localise robots by their AprilTags); add tag: ID "
            f"(a tag36h11 id, 0..{TAG_IDS - 1}, not used by another robot) to each in the "
            "scenario, or use localization:=ground_truth")


def check_localization(scenario: Scenario, localization: str) -> None:
    """The rules that `localization` (LOCALIZATIONS) puts on a valid scenario; raises
    ScenarioError naming the first robot that breaks one. Tags are unique in every mode
    (parse_scenario); camera localisation needs one on every robot."""
    if localization not in LOCALIZATIONS:
        raise ScenarioError(f"localization {localization!r} is unknown; use one of: "
                            f"{', '.join(LOCALIZATIONS)}")
    untagged = untagged_robots(scenario)
    if localization != "camera" or not untagged:
        return
    first = untagged[0]
    path = next(f"teams[{i}].robots[{j}].tag" for i, t in enumerate(scenario.teams)
                for j, r in enumerate(t.robots) if r.name == first)
    raise ScenarioError(f"{scenario.source}: {path}: {camera_needs_tags(untagged)}")


# -- floor geometry ---------------------------------------------------------------------------

def workspace_corners(ws: Workspace) -> List[Point]:
    """The four corners [m] of a workspace's floor in map, counter-clockwise."""
    width_m, height_m = ws.width * ws.cell_size, ws.height * ws.cell_size
    return [ws.to_map(p) for p in ((0.0, 0.0), (width_m, 0.0), (width_m, height_m),
                                   (0.0, height_m))]


def overlap_depth(a: Sequence[Point], b: Sequence[Point]) -> float:
    """How far [m] two convex polygons overlap: the smallest overlap of their projections on
    the polygons' edge normals (separating axes); <= 0 when they are apart or only touch."""
    depth = math.inf
    for polygon in (a, b):
        for k, (x0, y0) in enumerate(polygon):
            x1, y1 = polygon[(k + 1) % len(polygon)]
            nx, ny = y0 - y1, x1 - x0
            norm = math.hypot(nx, ny)
            if norm == 0.0:
                continue
            nx, ny = nx / norm, ny / norm
            pa = [nx * x + ny * y for x, y in a]
            pb = [nx * x + ny * y for x, y in b]
            depth = min(depth, min(max(pa), max(pb)) - max(min(pa), min(pb)))
    return depth


def _clear_origin_hint(first: Team, second: Team, index: int) -> str:
    """For two unturned workspaces, an origin of the second that clears the first."""
    a, b = first.workspace, second.workspace
    if a.origin[2] != 0.0 or b.origin[2] != 0.0:
        return ""
    east = a.origin[0] + a.width * a.cell_size
    north = a.origin[1] + a.height * a.cell_size
    return (f" (e.g. teams[{index}].workspace.origin x >= {east:g} or y >= {north:g})")


def _article(text: str) -> str:
    return text if text.startswith(("a ", "an ")) else \
        ("an " if text[0] in "aeiouAEIOU" or text.startswith("NXT") else "a ") + text


def _actions_text(actions: Sequence[str]) -> str:
    return " and ".join(actions) if len(actions) <= 2 else \
        ", ".join(actions[:-1]) + " and " + actions[-1]


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _key(key: Any) -> str:
    """A mapping key as it appears in a YAML path: names as written, anything else described."""
    if isinstance(key, str) and len(key) <= limits.MAX_NAME_LENGTH and NAME_RE.match(key):
        return key
    return describe(key, 40)
