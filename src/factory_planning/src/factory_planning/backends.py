"""What each robot backend can do: the one Python table of the RobotTask actions the drivers of
factory_drivers accept, and the actions of DESIGN section 4 a robot type needs.

A robot's `hardware:` in the scenario names its backend (DESIGN section 7):

- `youbot` (`YoubotDriver`): moves; changes tools and processes with its arm (the primitives
  of `~youbot/primitives`); it has no charger, `charge` is INVALID_GOAL.
- `nxt` (`NxtDriver`): moves on omniwheels and charges (a tone and a dwell); it has no
  manipulator, `change_tool` and `process` are INVALID_GOAL unless `~nxt/can_manipulate` is
  set, which the shipped `config/nxt.yaml` leaves false.
- `mock` (`MockDriver` on real hardware): everything (`~mock/can_manipulate`, `~mock/can_charge`
  default true). On mock hardware a `mock` robot drives the mock of the backend that can do its
  type's actions (`mock_stand_in`).

`test_backends.py` reads the drivers' headers and shipped YAML and fails when this table and
the C++ drift apart.
"""
from __future__ import annotations

from typing import Dict, FrozenSet, Iterable, Optional, Tuple

MOVE = "move"
CHANGE_TOOL = "change_tool"
PROCESS = "process"
CHARGE = "charge"
ACTIONS = (MOVE, CHANGE_TOOL, PROCESS, CHARGE)      # the plan actions of DESIGN section 4

# [backend] -> RobotTask actions its driver carries out with the shipped driver config
BACKEND_ACTIONS: Dict[str, FrozenSet[str]] = {
    "youbot": frozenset({MOVE, CHANGE_TOOL, PROCESS}),
    "nxt": frozenset({MOVE, CHARGE}),
    "mock": frozenset(ACTIONS),
}
# [backend] -> what operators call it
BACKEND_NAMES: Dict[str, str] = {"youbot": "youBot", "nxt": "NXT", "mock": "mock robot"}
# The hardware mocks a `mock` robot may stand in with on mock hardware, in order of preference
# (the youBot mock for workers, as before).
MOCK_STAND_INS: Tuple[str, ...] = ("youbot", "nxt")


def type_actions(can: Iterable[str]) -> FrozenSet[str]:
    """The actions of DESIGN section 4 a robot of a type with this `can` list is planned to do:
    every robot moves; a charger charges; a worker changes tools and processes."""
    if CHARGE in set(can):
        return frozenset({MOVE, CHARGE})
    return frozenset({MOVE, CHANGE_TOOL, PROCESS})


def missing_actions(backend: str, actions: Iterable[str]) -> Tuple[str, ...]:
    """The actions (in ACTIONS order) the backend cannot carry out."""
    able = BACKEND_ACTIONS[backend]
    wanted = set(actions)
    return tuple(a for a in ACTIONS if a in wanted and a not in able)


def backends_for(actions: Iterable[str]) -> Tuple[str, ...]:
    """The backends other than `mock` that can carry out all of these actions."""
    wanted = set(actions)
    return tuple(b for b in BACKEND_ACTIONS if b != "mock" and wanted <= BACKEND_ACTIONS[b])


def mock_stand_in(actions: Iterable[str]) -> Optional[str]:
    """The hardware mock a `mock` robot drives on mock hardware: the first of MOCK_STAND_INS
    that can do its actions (None: none can)."""
    wanted = set(actions)
    return next((b for b in MOCK_STAND_INS if wanted <= BACKEND_ACTIONS[b]), None)
