"""Team plans to and from the JSON of DESIGN §5, and assembly of the whole plan document.

A team entry is ``{"makespan": L, "cost": {<criterion>: value}, "optimal": bool, "actions":
[...]}`` (plus `cost_bound`, `cost_gap` and `cost_cap_s` when a time cap stopped the cost search)
with the action objects of §5, whose shape `factory_planning.plan_schema` checks.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

from factory_planning import limits
from factory_planning.inputs import decode_utf8, load_json, read_bytes
from factory_planning.plan_schema import (PlanFormatError, action_json, parse_actions,
                                          parse_makespan)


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
    cost_bound: Dict[str, float] = field(default_factory=dict)  # lower bound if not optimal
    cost_cap_s: Optional[float] = None   # [s] the optimisation's time cap (None: uncapped)


def cost_gap(cost: float, bound: float) -> float:
    """Relative gap between a plan's cost and a lower bound on it: (cost - bound) / cost."""
    return round((cost - bound) / cost, 3) if cost > 0 else 0.0


def cost_text(entry: Dict[str, Any]) -> str:
    """A `teams.<name>` entry's cost for people, saying what is proven: `actions 23 (proven
    optimal)`, or when a time cap stopped the cost search `actions 66 (cost search capped at
    60 s; bound 47, gap 29 %)`. Empty when the plan has no secondary cost. The team planner's
    log, the factory report and the rviz plan label all say it this way."""
    costs = entry.get("cost") or {}
    if entry.get("optimal", True):
        return ", ".join(f"{k} {v:g}" for k, v in costs.items()) + \
            (" (proven optimal)" if costs else "")
    bounds = entry.get("cost_bound") or {}
    cap = entry.get("cost_cap_s")
    capped = f"cost search capped at {cap:g} s" if cap else "cost search stopped early"
    parts = []
    for k, v in costs.items():
        if k in bounds:
            gap = (entry.get("cost_gap") or {}).get(k, cost_gap(v, bounds[k]))
            parts.append(f"{k} {v:g} ({capped}; bound {bounds[k]:g}, gap {gap * 100:.0f} %)")
        else:
            parts.append(f"{k} {v:g} ({capped}; no bound known)")
    return ", ".join(parts)


def team_plan_to_json(plan: TeamPlan) -> Dict[str, Any]:
    """The `teams.<name>` entry of DESIGN §5: makespan, cost, `optimal` (makespan and cost
    proven optimal) and, when a time cap stopped the cost search, `cost_bound` (the best
    lower bound found), `cost_gap` and `cost_cap_s`; then the actions."""
    entry: Dict[str, Any] = {"makespan": plan.makespan, "cost": dict(plan.cost),
                             "optimal": bool(plan.optimal)}
    if not plan.optimal:
        entry["cost_bound"] = dict(plan.cost_bound)
        entry["cost_gap"] = {k: cost_gap(v, plan.cost_bound[k]) for k, v in plan.cost.items()
                             if k in plan.cost_bound}
        entry["cost_cap_s"] = plan.cost_cap_s
    entry["actions"] = [action_json(a) for a in sorted(plan.actions,
                                                       key=lambda a: (a["t"], a["robot"]))]
    return entry


def team_plan_from_json(team: str, entry: Any) -> TeamPlan:
    """Reads a `teams.<name>` entry back; raises PlanFormatError naming the bad field."""
    where = f"teams.{team}"
    if not isinstance(entry, dict):
        raise PlanFormatError(f"{where}: expected an object")
    makespan = parse_makespan(entry, team)
    cost = entry.get("cost", {})
    if not isinstance(cost, dict):
        raise PlanFormatError(f"{where}.cost: expected an object")
    actions = [action_json(a) for a in parse_actions(entry, team)]
    optimal = entry.get("optimal", True)
    if not isinstance(optimal, bool):
        raise PlanFormatError(f"{where}.optimal: expected true or false")
    bound = entry.get("cost_bound", {})
    if not isinstance(bound, dict):
        raise PlanFormatError(f"{where}.cost_bound: expected an object")
    return TeamPlan(team=team, makespan=makespan, cost=dict(cost), actions=actions,
                    optimal=optimal, cost_bound=dict(bound))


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


def load_plan(path: str) -> Any:
    """The decoded plan JSON of a file, read with the input limits (size, UTF-8, nesting,
    numbers); its shape and rules are checked by the validator. Raises PlanFormatError."""
    return load_plan_bytes(read_bytes(path, limits.MAX_PLAN_BYTES, "plan file", PlanFormatError),
                           path)


def load_plan_bytes(data: bytes, source: str) -> Any:
    return load_json(decode_utf8(data, source, PlanFormatError), source, PlanFormatError)


def write_json(path: str, document: Dict[str, Any]) -> None:
    with open(path, "w", encoding="utf-8") as stream:
        json.dump(document, stream, indent=2)
        stream.write("\n")
