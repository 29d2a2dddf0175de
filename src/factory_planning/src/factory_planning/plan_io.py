"""Team plans to and from the JSON of DESIGN §5, and assembly of the whole plan document.

A team entry is ``{"makespan": L, "cost": {<criterion>: value}, "actions": [...]}`` with the
action objects of §5: move {"to": [x, y]}, change_tool {"tool"}, process {"toy", "stage"},
charge {"target"}, lend {"to": team or null}; every action has "t", "robot", "action".
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

ACTION_FIELDS = {"move": ("to",), "change_tool": ("tool",), "process": ("toy", "stage"),
                 "charge": ("target",), "lend": ("to",)}


class PlanIOError(ValueError):
    """A plan document that does not follow DESIGN §5 (one line)."""


@dataclass
class TeamPlan:
    """One team's plan: absolute steps, DESIGN §5 action objects."""
    team: str
    makespan: int
    cost: Dict[str, float] = field(default_factory=dict)    # the criterion optimised -> value
    actions: List[Dict[str, Any]] = field(default_factory=list)
    optimal: bool = True              # secondary cost proven optimal (False after a timeout)
    all_costs: Dict[str, float] = field(default_factory=dict)   # every criterion, for reports
    stats: Dict[str, Any] = field(default_factory=dict)


def _action_json(action: Dict[str, Any]) -> Dict[str, Any]:
    kind = action["action"]
    item = {"t": action["t"], "robot": action["robot"], "action": kind}
    for key in ACTION_FIELDS[kind]:
        value = action.get(key)
        item[key] = list(value) if isinstance(value, tuple) else value
    return item


def team_plan_to_json(plan: TeamPlan) -> Dict[str, Any]:
    """The `teams.<name>` entry of DESIGN §5."""
    return {"makespan": plan.makespan, "cost": dict(plan.cost),
            "actions": [_action_json(a) for a in sorted(plan.actions,
                                                        key=lambda a: (a["t"], a["robot"]))]}


def team_plan_from_json(team: str, entry: Any) -> TeamPlan:
    """Reads a `teams.<name>` entry back; raises PlanIOError naming the bad field."""
    where = f"teams.{team}"
    if not isinstance(entry, dict):
        raise PlanIOError(f"{where}: expected an object")
    makespan = entry.get("makespan")
    if not isinstance(makespan, int) or isinstance(makespan, bool) or makespan < 0:
        raise PlanIOError(f"{where}.makespan: expected a step count >= 0, found {makespan!r}")
    cost = entry.get("cost", {})
    if not isinstance(cost, dict):
        raise PlanIOError(f"{where}.cost: expected an object")
    actions_raw = entry.get("actions")
    if not isinstance(actions_raw, list):
        raise PlanIOError(f"{where}.actions: expected a list")
    actions = []
    for i, raw in enumerate(actions_raw):
        path = f"{where}.actions[{i}]"
        if not isinstance(raw, dict) or raw.get("action") not in ACTION_FIELDS:
            raise PlanIOError(f"{path}: expected an action object with action one of "
                              f"{', '.join(ACTION_FIELDS)}")
        for key in ("t", "robot") + ACTION_FIELDS[raw["action"]]:
            if key not in raw:
                raise PlanIOError(f"{path}: missing {key!r}")
        actions.append(_action_json(raw))
    return TeamPlan(team=team, makespan=makespan, cost=dict(cost), actions=actions)


def plan_document(scenario: str, teams: Dict[str, TeamPlan],
                  transfers: Sequence[Dict[str, Any]] = (),
                  stats: Optional[Dict[str, Any]] = None,
                  makespan: Optional[int] = None) -> Dict[str, Any]:
    """The whole DESIGN §5 document; the global makespan defaults to the teams' maximum."""
    if makespan is None:
        makespan = max((p.makespan for p in teams.values()), default=0)
    return {"scenario": scenario, "makespan": makespan, "transfers": [dict(t) for t in transfers],
            "teams": {name: team_plan_to_json(plan) for name, plan in teams.items()},
            "stats": dict(stats or {})}


def write_json(path: str, document: Dict[str, Any]) -> None:
    with open(path, "w", encoding="utf-8") as stream:
        json.dump(document, stream, indent=2)
        stream.write("\n")
