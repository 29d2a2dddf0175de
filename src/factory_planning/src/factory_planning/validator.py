"""Independent plan checker: simulates DESIGN section 4 step by step in plain Python.

It never uses the planner's encodings, so a bug in one cannot hide in the other. Each violation
names the rule, the team, the step and the robot, e.g.
``corner-cut: team1 step 3 w1: (1,1)->(2,2) cuts obstacle (2,1)``.

Borrowed robots of a team plan are named ``borrowed:<type>:<k>`` (k = 1, 2, ... per type, in the
order of the borrow commitments' steps, `plan_schema.borrowed_arrivals`); in a global plan a
transfer may list the real robots it carries (``"robots": [...]``), and the borrower's actions
then use those names. The plan's shape is checked by `plan_schema` (the format of DESIGN §5,
shared with plan I/O); the rules below are this module's alone.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Set, Tuple

from factory_planning import limits
from factory_planning.inputs import describe, one_line
from factory_planning.plan_schema import (Arrival, PlanFormatError, borrowed_arrivals, is_name,
                                          is_step, parse_actions, parse_makespan,
                                          parse_transfer)
from factory_planning.protocol import Commitment
from factory_planning.scenario import NO_TOOL, Cell, Scenario, Team, delay_table

__all__ = ["Violation", "PlanFormatError", "validate_plan", "validate_team_plan"]

BATTERY_ACTIONS = ("move", "change_tool", "process")


@dataclass(frozen=True)
class Violation:
    rule: str
    team: str
    step: Optional[int]
    robot: Optional[str]
    detail: str

    def __str__(self) -> str:
        where = self.team
        if self.step is not None:
            where += f" step {self.step}"
        if self.robot:
            where += f" {self.robot}"
        return one_line(f"{self.rule}: {where}: {self.detail}")


def _fmt(cell: Cell) -> str:
    return f"({cell[0]},{cell[1]})"


class _TeamSimulation:
    """State of one team's workspace while its plan is replayed."""

    def __init__(self, scenario: Scenario, team: Team, arrivals: Sequence[Arrival]):
        self.scenario = scenario
        self.team = team
        self.ws = team.workspace
        self.violations: List[Violation] = []
        self.type_of: Dict[str, str] = {r.name: r.type for r in team.robots}
        self.pos: Dict[str, Optional[Cell]] = {r.name: r.start for r in team.robots}
        self.tool: Dict[str, str] = {r.name: r.tool for r in team.robots}
        self.battery: Dict[str, Optional[int]] = {r.name: r.battery for r in team.robots}
        self.capacity: Dict[str, Optional[int]] = dict(self.battery)
        self.arrivals = {a.robot: a for a in arrivals}
        self.arriving: Dict[int, List[Arrival]] = {}
        for arrival in arrivals:
            self.arriving.setdefault(arrival.step, []).append(arrival)
        for arrival in arrivals:
            self.type_of[arrival.robot] = arrival.robot_type
            self.pos[arrival.robot] = None
            self.tool[arrival.robot] = NO_TOOL
            # A borrowed robot arrives fully charged; its capacity is that of the team's own
            # robots of the type (the borrower knows no more), or unmodelled if it has none.
            same_type = [r.battery for r in team.robots
                         if r.type == arrival.robot_type and r.battery is not None]
            self.capacity[arrival.robot] = max(same_type) if same_type else None
            self.battery[arrival.robot] = self.capacity[arrival.robot]
        self.stage_index = {stage: i for i, stage in enumerate(team.stages)}
        self.done: Dict[str, int] = {toy.id: 0 for toy in team.toys}
        self.lent: Dict[str, int] = {}        # robot -> lend step

    def fail(self, rule: str, step: Optional[int], robot: Optional[str], detail: str) -> None:
        self.violations.append(Violation(rule, self.team.name, step, robot, detail))

    def present(self, robot: str, t: int) -> bool:
        if robot in self.lent and t > self.lent[robot]:
            return False
        arrival = self.arrivals.get(robot)
        if arrival is not None and t < arrival.step:
            return False
        return True

    def run(self, actions: Sequence[Dict[str, Any]], makespan: int) -> List[Violation]:
        """Replays the steps where something happens (an action or an arrival), in order: in
        between, no state changes, so the time is proportional to the actions, not to the
        largest step number."""
        by_step: Dict[int, List[Dict[str, Any]]] = {}
        for action in actions:
            by_step.setdefault(action["t"], []).append(action)
        for t in sorted(set(by_step) | set(self.arriving)):
            self.arrive(t)
            self.step(t, by_step.get(t, []), makespan)
            if self.violations:
                return self.violations
        self.check_goal(makespan)
        return self.violations

    def arrive(self, t: int) -> None:
        for arrival in self.arriving.get(t, ()):
            self.pos[arrival.robot] = self.ws.pit_stop

    # -- one step -----------------------------------------------------------------------------

    def step(self, t: int, actions: List[Dict[str, Any]], makespan: int) -> None:
        acting: Dict[str, Dict[str, Any]] = {}
        for action in actions:
            robot = action["robot"]
            if robot not in self.type_of:
                self.fail("unknown-robot", t, robot, "the robot is not in this team's plan")
                return
            if not self.present(robot, t) or self.pos[robot] is None:
                self.fail("absent-robot", t, robot,
                          "the robot is not in the workspace at this step (lent or not arrived)")
                return
            if robot in acting:
                self.fail("one-action", t, robot, "a robot does at most one action per step")
                return
            if t >= makespan:
                self.fail("after-makespan", t, robot,
                          f"action after the plan's makespan {makespan}")
                return
            acting[robot] = action
        charged = {a["target"] for a in acting.values() if a["action"] == "charge"}
        for robot, action in acting.items():
            self.check_action(t, robot, action, acting, charged)
            if self.violations:
                return
        self.check_collisions(t, acting)
        if self.violations:
            return
        self.apply(t, acting)

    def check_action(self, t: int, robot: str, action: Dict[str, Any],
                     acting: Dict[str, Dict[str, Any]], charged: Set[str]) -> None:
        kind = action["action"]
        robot_type = self.scenario.robot_types[self.type_of[robot]]
        here = self.pos[robot]
        if robot in charged and kind != "charge":
            self.fail("charge-busy", t, robot, f"the robot is charged and cannot {kind}")
            return
        if kind in BATTERY_ACTIONS and self.battery[robot] is not None and self.battery[robot] <= 0:
            self.fail("battery-empty", t, robot, f"battery is empty, cannot {kind}")
            return
        if kind == "move":
            self.check_move(t, robot, here, action["to"])
        elif kind == "change_tool":
            if robot_type.is_charger:
                self.fail("tool-charger", t, robot, "chargers do not change tools")
            elif here != self.ws.pit_stop:
                self.fail("tool-pit-stop", t, robot,
                          f"tools are changed at the pit stop {_fmt(self.ws.pit_stop)}, "
                          f"robot is at {_fmt(here)}")
            elif action["tool"] != NO_TOOL and action["tool"] not in self.team.stages:
                self.fail("tool-unknown", t, robot, f"{action['tool']} is not a stage of the team")
        elif kind == "process":
            self.check_process(t, robot, here, action, acting)
        elif kind == "charge":
            target = action["target"]
            if not robot_type.is_charger:
                self.fail("charge-not-charger", t, robot, "only chargers charge")
            elif target not in self.type_of or not self.present(target, t) or \
                    self.pos[target] is None:
                self.fail("charge-target", t, robot, f"{target} is not in the workspace")
            elif self.scenario.robot_types[self.type_of[target]].is_charger:
                self.fail("charge-target", t, robot, f"{target} is a charger, not a worker")
            elif max(abs(here[0] - self.pos[target][0]), abs(here[1] - self.pos[target][1])) > 1:
                self.fail("charge-distance", t, robot,
                          f"{target} at {_fmt(self.pos[target])} is not in the same or a "
                          f"neighbouring cell of {_fmt(here)}")
        elif kind == "lend":
            if robot_type.is_charger or not robot_type.exchangeable:
                self.fail("lend-type", t, robot, f"{robot_type.name} robots are not exchanged")
            elif here != self.ws.pit_stop:
                self.fail("lend-position", t, robot,
                          f"lent robots leave from the pit stop {_fmt(self.ws.pit_stop)}, "
                          f"robot is at {_fmt(here)}")

    def check_move(self, t: int, robot: str, here: Cell, to: Cell) -> None:
        dx, dy = to[0] - here[0], to[1] - here[1]
        if max(abs(dx), abs(dy)) != 1:
            self.fail("move-adjacent", t, robot,
                      f"{_fmt(here)}->{_fmt(to)} is not a move to a neighbouring cell")
        elif not self.ws.inside(to):
            self.fail("move-outside", t, robot, f"{_fmt(to)} is outside the "
                      f"{self.ws.width}x{self.ws.height} grid")
        elif to in self.ws.obstacles:
            self.fail("move-obstacle", t, robot, f"{_fmt(to)} is an obstacle")
        elif dx and dy:
            for corner in ((here[0] + dx, here[1]), (here[0], here[1] + dy)):
                if corner in self.ws.obstacles:
                    self.fail("corner-cut", t, robot,
                              f"{_fmt(here)}->{_fmt(to)} cuts obstacle {_fmt(corner)}")
                    return

    def check_process(self, t: int, robot: str, here: Cell, action: Dict[str, Any],
                      acting: Dict[str, Dict[str, Any]]) -> None:
        toy_id, stage = action["toy"], action["stage"]
        robot_type = self.scenario.robot_types[self.type_of[robot]]
        if toy_id not in self.done:
            self.fail("unknown-toy", t, robot, f"{toy_id} is not a toy of the team")
            return
        if stage not in robot_type.stages:
            self.fail("process-capability", t, robot, f"a {robot_type.name} cannot {stage}")
            return
        line_cell = self.ws.line_cell(self.team.toy(toy_id).slot)
        if here != line_cell:
            self.fail("process-position", t, robot,
                      f"{toy_id} is processed from {_fmt(line_cell)}, robot is at {_fmt(here)}")
            return
        if self.tool[robot] != stage:
            self.fail("process-tool", t, robot, f"{stage} needs tool {stage}, robot holds "
                      f"{self.tool[robot]}")
            return
        expected = self.done[toy_id]
        if expected >= len(self.team.stages) or self.team.stages[expected] != stage:
            nxt = self.team.stages[expected] if expected < len(self.team.stages) else "nothing"
            self.fail("process-order", t, robot, f"next stage of {toy_id} is {nxt}, not {stage}")
            return
        others = [r for r, a in acting.items()
                  if r != robot and a["action"] == "process" and a["toy"] == toy_id]
        if others:
            self.fail("process-concurrent", t, robot,
                      f"{toy_id} is also processed by {others[0]} at this step")

    def check_collisions(self, t: int, acting: Dict[str, Dict[str, Any]]) -> None:
        nxt: Dict[str, Cell] = {}
        for robot, cell in self.pos.items():
            if cell is None or not self.present(robot, t):
                continue
            action = acting.get(robot)
            nxt[robot] = tuple(action["to"]) if action and action["action"] == "move" else cell
        occupied: Dict[Cell, str] = {}
        for robot in sorted(nxt):
            cell = nxt[robot]
            if robot in self.lent or (robot in acting and acting[robot]["action"] == "lend"):
                continue            # gone from the workspace after this step
            if cell != self.ws.pit_stop and cell in occupied:
                self.fail("vertex-collision", t, robot,
                          f"{robot} and {occupied[cell]} are both at {_fmt(cell)} at step {t + 1}")
                return
            occupied[cell] = robot
        moves = {r: (self.pos[r], tuple(a["to"])) for r, a in acting.items()
                 if a["action"] == "move"}
        names = sorted(moves)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                (a0, a1), (b0, b1) = moves[a], moves[b]
                if a0 == b1 and a1 == b0:
                    self.fail("edge-swap", t, a, f"{a} and {b} swap {_fmt(a0)}<->{_fmt(a1)}")
                    return
                if _crossing_diagonals(a0, a1, b0, b1):
                    self.fail("diagonal-cross", t, a, f"{a} {_fmt(a0)}->{_fmt(a1)} crosses "
                              f"{b} {_fmt(b0)}->{_fmt(b1)} in one 2x2 block")
                    return

    def apply(self, t: int, acting: Dict[str, Dict[str, Any]]) -> None:
        for robot, action in acting.items():
            kind = action["action"]
            if kind in BATTERY_ACTIONS and self.battery[robot] is not None:
                self.battery[robot] -= 1
            if kind == "move":
                self.pos[robot] = tuple(action["to"])
            elif kind == "change_tool":
                self.tool[robot] = action["tool"]
            elif kind == "process":
                self.done[action["toy"]] += 1
            elif kind == "charge":
                self.battery[action["target"]] = self.capacity[action["target"]]
            elif kind == "lend":
                self.lent[robot] = t

    def check_goal(self, makespan: int) -> None:
        for toy in self.team.toys:
            if self.done[toy.id] < len(self.team.stages):
                missing = self.team.stages[self.done[toy.id]]
                self.fail("goal-incomplete", makespan, None,
                          f"{toy.id} still needs {missing} at the makespan {makespan}")
                return


def _crossing_diagonals(a0: Cell, a1: Cell, b0: Cell, b1: Cell) -> bool:
    """True if two diagonal moves are the two diagonals of one 2x2 block."""
    def diagonal(p: Cell, q: Cell) -> bool:
        return abs(p[0] - q[0]) == 1 and abs(p[1] - q[1]) == 1
    if not (diagonal(a0, a1) and diagonal(b0, b1)):
        return False
    block_a = {a0, a1, (a0[0], a1[1]), (a1[0], a0[1])}
    return {b0, b1} == block_a - {a0, a1}


def validate_team_plan(scenario: Scenario, team_name: str, team_plan: Dict[str, Any],
                       commitments: Sequence[Commitment] = (),
                       arrivals: Optional[Sequence[Arrival]] = None) -> List[Violation]:
    """Replays one team's plan (the `teams.<name>` entry of DESIGN §5 JSON).

    Returns the violations found, the first one first; empty if the plan is valid. `arrivals`
    overrides the borrowed robots' names (a global plan binds them to real robots).
    """
    team = scenario.team(team_name)
    if not isinstance(team_plan, dict):
        raise PlanFormatError(f"teams.{team_name}: expected an object")
    makespan = parse_makespan(team_plan, team_name)
    if makespan > scenario.max_makespan:
        return [Violation("makespan-limit", team_name, None, None,
                          f"makespan {makespan} is above the scenario's max_makespan "
                          f"{scenario.max_makespan}")]
    if arrivals is None:
        arrivals = borrowed_arrivals(commitments)
    actions = sorted(parse_actions(team_plan, team_name), key=lambda a: (a["t"], a["robot"]))
    simulation = _TeamSimulation(scenario, team, arrivals)
    violations = simulation.run(actions, makespan)
    if violations:
        return violations
    return _check_lends(team_name, actions, simulation.type_of, commitments)


def _check_lends(team_name: str, actions: Sequence[Dict[str, Any]], type_of: Dict[str, str],
                 commitments: Sequence[Commitment]) -> List[Violation]:
    lent: Dict[Tuple[str, int], int] = {}
    for action in actions:
        if action["action"] == "lend":
            key = (type_of[action["robot"]], action["t"])
            lent[key] = lent.get(key, 0) + 1
    promised: Dict[Tuple[str, int], int] = {}
    for commitment in commitments:
        if commitment.kind == "lend":
            key = (commitment.robot_type, commitment.step)
            promised[key] = promised.get(key, 0) + commitment.count
    for key in sorted(set(lent) | set(promised)):
        if lent.get(key, 0) != promised.get(key, 0):
            robot_type, step = key
            return [Violation("commitment-lend", team_name, step, None,
                              f"lends {lent.get(key, 0)} {robot_type} at this step, committed "
                              f"to {promised.get(key, 0)}")]
    return []


def validate_plan(scenario: Scenario, plan: Dict[str, Any]) -> List[Violation]:
    """Checks a whole plan document (DESIGN §5) against the whole scenario: its name, every
    team present with a makespan within max_makespan, the global makespan the teams' maximum,
    every transfer, then every team's plan. Raises PlanFormatError for a document that does not
    have the shape of §5; returns the violations found (the first one first), empty if valid."""
    if not isinstance(plan, dict) or not isinstance(plan.get("teams"), dict):
        raise PlanFormatError("expected an object with a `teams` object (DESIGN section 5)")
    for key in ("scenario", "makespan"):
        if key not in plan:
            raise PlanFormatError(f"{key}: missing; a plan names its scenario and its global "
                                  "makespan (DESIGN section 5)")
    if not is_name(plan["scenario"]):
        raise PlanFormatError(f"scenario: expected a scenario name, found "
                              f"{describe(plan['scenario'])}")
    if not is_step(plan["makespan"]):
        raise PlanFormatError(f"makespan: expected a step count >= 0, found "
                              f"{describe(plan['makespan'])}")
    transfers = plan.get("transfers", [])
    if not isinstance(transfers, list):
        raise PlanFormatError("transfers: expected a list")
    if len(transfers) > limits.MAX_TRANSFERS:
        raise PlanFormatError(f"transfers: {len(transfers)} transfers (limit "
                              f"{limits.MAX_TRANSFERS}); one batch per pair of teams at most")
    known = set(scenario.team_names)
    for name in plan["teams"]:
        if name not in known:
            raise PlanFormatError(f"teams.{describe(name, 40)}: unknown team; the scenario has "
                                  f"{', '.join(scenario.team_names)}")
    makespans = {name: parse_makespan(entry, name) if isinstance(entry, dict) else None
                 for name, entry in plan["teams"].items()}
    if plan["scenario"] != scenario.name:
        return [Violation("scenario-name", "plan", None, None,
                          f"the plan is for {plan['scenario']}, the scenario is {scenario.name}")]
    missing = [name for name in scenario.team_names if name not in plan["teams"]]
    if missing:
        return [Violation("team-missing", missing[0], None, None,
                          f"no plan for team {missing[0]}; a global plan has every team of the "
                          "scenario")]
    for name in scenario.team_names:
        if makespans[name] is not None and makespans[name] > scenario.max_makespan:
            return [Violation("makespan-limit", name, None, None,
                              f"makespan {makespans[name]} is above the scenario's "
                              f"max_makespan {scenario.max_makespan}")]
    worst = max((m for m in makespans.values() if m is not None), default=0)
    if plan["makespan"] != worst:
        return [Violation("makespan-global", "plan", None, None,
                          f"the plan's makespan is {plan['makespan']}, its latest team finishes "
                          f"at {worst}")]
    delays = delay_table(scenario.transfer)
    commitments: Dict[str, List[Commitment]] = {name: [] for name in known}
    arrivals: Dict[str, List[Arrival]] = {name: [] for name in known}
    violations: List[Violation] = []
    for i, transfer in enumerate(transfers):
        where = f"transfers[{i}]"
        frm, to, robot_type, count, lend_step, arrive_step = parse_transfer(transfer, where)
        if frm not in known or to not in known:
            raise PlanFormatError(f"{where}: unknown team in {frm!r} -> {to!r}")
        delay = delays.get((frm, to, robot_type), scenario.transfer.delay)
        if robot_type not in scenario.transfer.max_robots:
            violations.append(Violation("transfer-type", frm, lend_step, None,
                                        f"{robot_type} robots are not exchanged"))
            continue
        if count > scenario.transfer.max_robots[robot_type] or count < 1:
            violations.append(Violation("transfer-count", frm, lend_step, None,
                                        f"{count} {robot_type} to {to}; allowed 1.."
                                        f"{scenario.transfer.max_robots[robot_type]}"))
            continue
        if arrive_step < lend_step + delay:
            violations.append(Violation("transfer-delay", to, arrive_step, None,
                                        f"robots lent by {frm} at {lend_step} cannot arrive "
                                        f"before step {lend_step + delay} (delay {delay})"))
        commitments[frm].append(Commitment("lend", robot_type, count, lend_step))
        commitments[to].append(Commitment("borrow", robot_type, count, arrive_step))
        robots = transfer.get("robots")
        if robots is not None:
            if (not isinstance(robots, list) or len(robots) != count
                    or not all(is_name(r) for r in robots)):
                raise PlanFormatError(f"{where}.robots: expected {count} robot names")
            lender = scenario.team(frm)
            for robot in robots:
                owner = next((r for r in lender.robots if r.name == robot), None)
                if owner is None or owner.type != robot_type:
                    violations.append(Violation("transfer-robot", frm, lend_step, robot,
                                                f"{robot} is not a {robot_type} of {frm}"))
                arrivals[to].append(Arrival(robot, robot_type, arrive_step))
    if violations:
        return violations
    for name in scenario.team_names:
        team_plan = plan["teams"][name]
        team_arrivals = arrivals[name] or None
        if team_arrivals is not None and any(
                c.kind == "borrow" for c in commitments[name]) and len(team_arrivals) != sum(
                c.count for c in commitments[name] if c.kind == "borrow"):
            raise PlanFormatError(f"transfers to {name}: list `robots` on all or none")
        found = validate_team_plan(scenario, name, team_plan, commitments[name], team_arrivals)
        if found:
            return found
    return []
