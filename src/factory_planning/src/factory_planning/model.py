"""A model of the team encoding read back into Python: the shown atoms as plain tuples, and
the plan's actions as DESIGN §5 action objects."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Optional, Tuple

import clingo

from factory_planning.instance import Instance


@dataclass
class Model:
    """A plan found by a solve: the shown atoms as plain tuples and its completion step."""
    mv: List[Tuple[str, Tuple[int, int], Tuple[int, int], int]]
    chg: List[Tuple[str, str, int]]
    proc: List[Tuple[str, str, int, int]]
    charge: List[Tuple[str, str, int]]
    leave: List[Tuple[str, int]]
    completion: int
    cost: Optional[List[int]] = None
    optimal: bool = False


def _cell_of(sym: clingo.Symbol) -> Tuple[int, int]:
    return (sym.arguments[0].number, sym.arguments[1].number)


def read_model(symbols: Iterable[clingo.Symbol]) -> Model:
    model = Model([], [], [], [], [], 0)
    last = -1
    for sym in symbols:
        args = sym.arguments
        if sym.name == "mv":
            t = args[3].number
            model.mv.append((str(args[0]), _cell_of(args[1]), _cell_of(args[2]), t))
        elif sym.name == "chg":
            t = args[2].number
            model.chg.append((str(args[0]), args[1].name, t))
        elif sym.name == "proc":
            t = args[3].number
            model.proc.append((str(args[0]), args[1].name, args[2].number, t))
        elif sym.name == "charge":
            t = args[2].number
            model.charge.append((str(args[0]), str(args[1]), t))
        elif sym.name == "leave":
            t = args[1].number
            model.leave.append((str(args[0]), t))
        else:
            continue
        last = max(last, t)
    model.completion = last + 1
    return model


def plan_actions(model: Model, instance: Instance) -> List[Dict[str, Any]]:
    """The model's actions as DESIGN §5 action objects, sorted by step and robot."""
    name = instance.name_of
    actions: List[Dict[str, Any]] = []
    for robot, _c1, c2, t in model.mv:
        actions.append({"t": t, "robot": name[robot], "action": "move", "to": [c2[0], c2[1]]})
    for robot, tool, t in model.chg:
        actions.append({"t": t, "robot": name[robot], "action": "change_tool", "tool": tool})
    for robot, toy, j, t in model.proc:
        actions.append({"t": t, "robot": name[robot], "action": "process", "toy": toy,
                        "stage": instance.stages[j - 1]})
    for robot, target, t in model.charge:
        actions.append({"t": t, "robot": name[robot], "action": "charge",
                        "target": name[target]})
    for robot, t in model.leave:
        actions.append({"t": t, "robot": name[robot], "action": "lend", "to": None})
    actions.sort(key=lambda a: (a["t"], a["robot"], a["action"]))
    return actions
