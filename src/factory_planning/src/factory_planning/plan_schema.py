"""The plan format of DESIGN §5, checked in one place: the action objects of a team plan, its
makespan, and the names of borrowed robots (DESIGN §4).

Used by `plan_io` (reading and writing team plans), by the independent `validator` and by the
planner's translator. It holds the *shape* of a plan only, never a domain rule, so the
validator stays independent of the planner (STYLE §13).

Action objects: every one has "t" (step >= 0), "robot" and "action"; then move {"to": [x, y]},
change_tool {"tool"}, process {"toy", "stage"}, charge {"target"}, lend {"to": team or null,
optional: a team plan does not know the borrower, the global plan names it}.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from factory_planning import limits
from factory_planning.inputs import InputError, describe
from factory_planning.protocol import BORROW, Commitment
from factory_planning.scenario import BORROWED_PREFIX, NAME_RE, Cell

ACTIONS = ("move", "change_tool", "process", "charge", "lend")
# Required fields per action (besides t, robot, action).
ACTION_FIELDS: Dict[str, Tuple[str, ...]] = {
    "move": ("to",), "change_tool": ("tool",), "process": ("toy", "stage"),
    "charge": ("target",), "lend": ()}
# Optional fields per action; written as null when absent.
OPTIONAL_FIELDS: Dict[str, Tuple[str, ...]] = {"lend": ("to",)}
COMMON_FIELDS = ("t", "robot", "action")


class PlanFormatError(InputError, ValueError):
    """The plan document does not have the shape of DESIGN section 5 (one line)."""


# Names in a plan are scenario names (decisions.md) or `borrowed:<type>:<k>`.
BORROWED_RE = re.compile(r"borrowed:[a-z][a-z0-9_]*:[1-9][0-9]{0,3}")
MAX_PLAN_NAME = 2 * limits.MAX_NAME_LENGTH


def is_step(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def is_name(value: Any, borrowed: bool = False) -> bool:
    """A scenario name, or (borrowed=True) also a `borrowed:<type>:<k>` robot."""
    return (isinstance(value, str) and len(value) <= MAX_PLAN_NAME
            and (NAME_RE.match(value) is not None
                 or (borrowed and BORROWED_RE.fullmatch(value) is not None)))


def parse_cell(value: Any, where: str) -> Cell:
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise PlanFormatError(f"{where}: expected a cell [x, y], found {describe(value)}")
    return (value[0], value[1])


def parse_action(action: Any, where: str) -> Dict[str, Any]:
    """A checked copy of one action object (a move's "to" as a (x, y) tuple); raises
    PlanFormatError naming the field."""
    if not isinstance(action, dict):
        raise PlanFormatError(f"{where}: expected an object")
    for key in COMMON_FIELDS:
        if key not in action:
            raise PlanFormatError(f"{where}: missing {key!r}")
    if not is_step(action["t"]):
        raise PlanFormatError(f"{where}.t: expected a step >= 0, found {describe(action['t'])}")
    kind = action["action"]
    if not isinstance(kind, str) or kind not in ACTIONS:
        raise PlanFormatError(f"{where}.action: unknown action {describe(kind)}; expected one "
                              f"of {', '.join(ACTIONS)}")
    if not is_name(action["robot"], borrowed=True):
        raise PlanFormatError(f"{where}.robot: expected a robot name, found "
                              f"{describe(action['robot'])}")
    for key in ACTION_FIELDS[kind]:
        if key not in action:
            raise PlanFormatError(f"{where}: {kind} needs {key!r}")
    item = dict(action)
    if kind == "move":
        item["to"] = parse_cell(action["to"], f"{where}.to")
    else:
        for key in ACTION_FIELDS[kind]:
            if not is_name(action[key], borrowed=key == "target"):
                raise PlanFormatError(f"{where}.{key}: expected a name, found "
                                      f"{describe(action[key])}")
        for key in OPTIONAL_FIELDS.get(kind, ()):
            if action.get(key) is not None and not is_name(action[key]):
                raise PlanFormatError(f"{where}.{key}: expected a name or null, found "
                                      f"{describe(action[key])}")
    return item


def parse_actions(team_plan: Mapping[str, Any], team_name: str) -> List[Dict[str, Any]]:
    """The checked actions of a `teams.<name>` entry, in the order given."""
    actions = team_plan.get("actions")
    if not isinstance(actions, list):
        raise PlanFormatError(f"teams.{team_name}.actions: expected a list of actions")
    return [parse_action(action, f"teams.{team_name}.actions[{i}]")
            for i, action in enumerate(actions)]


def parse_makespan(team_plan: Mapping[str, Any], team_name: str) -> int:
    makespan = team_plan.get("makespan")
    if not is_step(makespan):
        raise PlanFormatError(f"teams.{team_name}.makespan: expected a step count >= 0, "
                              f"found {describe(makespan)}")
    return makespan


TRANSFER_FIELDS = ("from", "to", "type", "count", "lend_step", "arrive_step")


def parse_transfer(transfer: Any, where: str) -> Tuple[str, str, str, int, int, int]:
    """(from, to, type, count, lend_step, arrive_step) of one `transfers` entry."""
    if not isinstance(transfer, dict) or any(key not in transfer for key in TRANSFER_FIELDS):
        raise PlanFormatError(f"{where}: needs {', '.join(TRANSFER_FIELDS)}")
    for key in ("from", "to", "type"):
        if not is_name(transfer[key]):
            raise PlanFormatError(f"{where}.{key}: expected a name, found "
                                  f"{describe(transfer[key])}")
    for key in ("count", "lend_step", "arrive_step"):
        if not is_step(transfer[key]):
            raise PlanFormatError(f"{where}.{key}: expected a whole number >= 0, found "
                                  f"{describe(transfer[key])}")
    return (transfer["from"], transfer["to"], transfer["type"], transfer["count"],
            transfer["lend_step"], transfer["arrive_step"])


def action_json(action: Mapping[str, Any]) -> Dict[str, Any]:
    """An action object with exactly the fields of its kind, cells as lists."""
    kind = action["action"]
    item = {"t": action["t"], "robot": action["robot"], "action": kind}
    for key in ACTION_FIELDS[kind] + OPTIONAL_FIELDS.get(kind, ()):
        value = action.get(key)
        item[key] = list(value) if isinstance(value, tuple) else value
    return item


# ---------------------------------------------------------------------------------------------
# Borrowed robots (DESIGN §4): `borrowed:<type>:<k>` in the borrower's local plan
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Arrival:
    robot: str
    robot_type: str
    step: int


def borrowed_name(robot_type: str, index: int) -> str:
    return f"{BORROWED_PREFIX}:{robot_type}:{index}"


def parse_borrowed(name: str) -> Optional[Tuple[str, int]]:
    """('wet_worker', 2) for 'borrowed:wet_worker:2', None for other names."""
    parts = name.split(":")
    if (len(parts) == 3 and parts[0] == BORROWED_PREFIX and parts[2].isascii()
            and parts[2].isdigit() and len(parts[2]) <= 6):
        return parts[1], int(parts[2])
    return None


def borrowed_arrivals(commitments: Sequence[Commitment],
                      numbered: Optional[Mapping[str, int]] = None) -> List[Arrival]:
    """Names and arrival steps of the robots a team borrows: numbered per type in the order of
    the borrow commitments' steps (then type), after the `numbered[type]` robots of that type
    already named (a replan keeps the names of robots that have arrived)."""
    arrivals: List[Arrival] = []
    counters: Dict[str, int] = dict(numbered or {})
    for commitment in sorted((c for c in commitments if c.kind == BORROW),
                             key=lambda c: (c.step, c.robot_type)):
        for _ in range(commitment.count):
            counters[commitment.robot_type] = counters.get(commitment.robot_type, 0) + 1
            arrivals.append(Arrival(borrowed_name(commitment.robot_type,
                                                  counters[commitment.robot_type]),
                                    commitment.robot_type, commitment.step))
    return arrivals
