"""The full global plan of DESIGN §5, assembled from what its owners hold: the mediator's
summary (transfers and makespans, `Mediator.assign_all`, the `/mediator/plan` message) and each
team's own local plan (its `<team>/plan`).

Only an operator who owns every team can do this: `cogfactory plan` (all teams in one process
tree), `rosrun factory_planning assemble_plan` (reads the team topics) and `factory_report` (a
bag). The mediator itself never sees a team's actions, cells or robots (docs/security.md).

Borrowed robots are bound here too. A transfer's borrowed names follow from the transfers
alone (`borrowed_slots`): numbered per borrower and type by arrival step, then type, then
lender, the numbering of `plan_schema.borrowed_arrivals`. The real robots of a transfer are the
lender's `lend` actions at its step, taken in robot-name order, transfers of one lender and
step in the summary's order; the mediator's run-time relay binds the lender's `transfer_out`
events in the same order, so the assembled plan names the robots the transport carries.
"""
from __future__ import annotations

import copy
from typing import Any, Dict, List, Mapping, Sequence

from factory_planning.plan_io import cost_gap
from factory_planning.plan_schema import PlanFormatError, borrowed_arrivals
from factory_planning.protocol import BORROW, Commitment

TRANSFER_KEYS = ("from", "to", "type", "count", "lend_step", "arrive_step")


class AssemblyError(PlanFormatError):
    """The summary and the team plans do not fit together (one line)."""


def borrowed_slots(transfers: Sequence[Mapping[str, Any]]) -> List[List[str]]:
    """For each transfer (same order), the `borrowed:<type>:<k>` names its robots take in the
    borrower's local plan."""
    slots: List[List[str]] = [[] for _ in transfers]
    by_borrower: Dict[str, List[int]] = {}
    for index, transfer in enumerate(transfers):
        by_borrower.setdefault(transfer["to"], []).append(index)
    for indices in by_borrower.values():
        ordered = sorted(indices, key=lambda i: (transfers[i]["arrive_step"],
                                                 transfers[i]["type"], transfers[i]["from"]))
        names = iter(a.robot for a in borrowed_arrivals(
            [Commitment(BORROW, transfers[i]["type"], transfers[i]["count"],
                        transfers[i]["arrive_step"]) for i in ordered]))
        for i in ordered:
            slots[i] = [next(names) for _ in range(transfers[i]["count"])]
    return slots


def transfer_bindings(transfers: Sequence[Mapping[str, Any]]) -> Dict[str, Dict[str, str]]:
    """For each borrower, its real incoming robots (a transfer's `"robots"`) -> their
    `borrowed:<type>:<k>` names."""
    bindings: Dict[str, Dict[str, str]] = {}
    for transfer, names in zip(transfers, borrowed_slots(transfers)):
        bindings.setdefault(transfer["to"], {}).update(zip(transfer.get("robots", []), names))
    return bindings


def bind_transfers(transfers: Sequence[Mapping[str, Any]],
                   plans: Dict[str, Dict[str, Any]]) -> List[Dict[str, Any]]:
    """The transfers with the lenders' real robots (`"robots"`); the lenders' `lend` actions
    get the borrower (`"to"`) and the borrowers' actions the real names, in `plans`."""
    leaving: Dict[tuple, List[Dict[str, Any]]] = {}
    for team, plan in plans.items():
        for action in plan["actions"]:
            if action["action"] == "lend":
                leaving.setdefault((team, action["t"]), []).append(action)
    for actions in leaving.values():
        actions.sort(key=lambda a: a["robot"])
    bound: List[Dict[str, Any]] = []
    for transfer in transfers:
        lender, step, count = transfer["from"], transfer["lend_step"], transfer["count"]
        if lender not in plans or transfer["to"] not in plans:
            raise AssemblyError(f"transfer {lender} -> {transfer['to']}: no plan of "
                                f"{lender if lender not in plans else transfer['to']}")
        actions = leaving.get((lender, step), [])
        if len(actions) < count:
            raise AssemblyError(f"team {lender} plans {len(actions)} lend(s) at step {step}, "
                                f"the global plan has it lend {count}")
        chosen, leaving[(lender, step)] = actions[:count], actions[count:]
        for action in chosen:
            action["to"] = transfer["to"]
        bound.append({**{k: transfer[k] for k in TRANSFER_KEYS},
                      "robots": [a["robot"] for a in chosen]})
    for borrower, names in transfer_bindings(bound).items():
        renames = {name: robot for robot, name in names.items()}
        for action in plans[borrower]["actions"]:
            for key in ("robot", "target"):
                if action.get(key) in renames:
                    action[key] = renames[action[key]]
    return bound


def assemble(summary: Mapping[str, Any], team_plans: Mapping[str, Mapping[str, Any]]
             ) -> Dict[str, Any]:
    """The DESIGN §5 document from the mediator's summary and every team's `teams.<name>`
    entry (copied; the inputs are left alone). Raises AssemblyError if a team is missing or a
    makespan disagrees."""
    teams = summary["teams"]
    missing = [team for team in teams if team not in team_plans]
    if missing:
        raise AssemblyError(f"no plan of team(s) {', '.join(missing)}; the global plan has "
                            f"{', '.join(teams)}")
    plans = {team: copy.deepcopy(dict(team_plans[team])) for team in teams}
    for team, plan in plans.items():
        if plan["makespan"] != teams[team]["makespan"]:
            raise AssemblyError(f"team {team}: its plan has makespan {plan['makespan']}, the "
                                f"global plan {teams[team]['makespan']}; is it a later replan?")
        plan["optimal"] = bool(teams[team].get("optimal", plan.get("optimal", True)))
    transfers = bind_transfers(summary["transfers"], plans)
    return {"scenario": summary["scenario"], "makespan": summary["makespan"],
            "transfers": transfers, "teams": plans, "stats": dict(summary.get("stats", {}))}


# -- messages (duck-typed: works on factory_msgs classes and on messages read from a bag) ----

def summary_from_fields(msg: Any) -> Dict[str, Any]:
    """The summary dict of a factory_msgs/GlobalPlan (the form `assemble` takes)."""
    return {
        "scenario": msg.scenario, "makespan": msg.makespan,
        "makespan_optimal": bool(msg.makespan_optimal),
        **({"from_step": int(msg.from_step)} if getattr(msg, "from_step", 0) else {}),
        "teams": {t.team: {"makespan": t.makespan,
                           "own_makespan": None if t.own_makespan < 0 else t.own_makespan,
                           "optimal": bool(t.optimal)} for t in msg.teams},
        "transfers": [{"from": t.from_team, "to": t.to_team, "type": t.robot_type,
                       "count": t.count, "lend_step": t.lend_step,
                       "arrive_step": t.arrive_step} for t in msg.transfers],
        "stats": {"queries": msg.queries, "inferred": msg.inferred,
                  "t_query_s": msg.t_query_s, "t_coord_s": msg.t_coord_s,
                  "t_local_s": msg.t_local_s}}


def team_entry_from_fields(msg: Any) -> Dict[str, Any]:
    """The `teams.<name>` entry of DESIGN §5 of a factory_msgs/Plan."""
    actions: List[Dict[str, Any]] = []
    for a in msg.actions:
        item: Dict[str, Any] = {"t": a.t, "robot": a.robot, "action": a.action}
        if a.action == "move":
            item["to"] = [a.to.x, a.to.y]
        elif a.action == "change_tool":
            item["tool"] = a.tool
        elif a.action == "process":
            item.update(toy=a.toy, stage=a.stage)
        elif a.action == "charge":
            item["target"] = a.target
        elif a.action == "lend":
            item["to"] = a.team or None
        actions.append(item)
    entry: Dict[str, Any] = {"makespan": msg.makespan,
                             "cost": dict(zip(msg.cost_names, msg.cost_values)),
                             "optimal": bool(getattr(msg, "optimal", True))}
    bounds = list(getattr(msg, "cost_bounds", []))
    if not entry["optimal"] and len(bounds) == len(msg.cost_names):
        entry["cost_bound"] = dict(zip(msg.cost_names, bounds))
        entry["cost_gap"] = {k: cost_gap(v, entry["cost_bound"][k])
                             for k, v in entry["cost"].items()}
        entry["cost_cap_s"] = float(msg.cost_cap_s) or None
    entry["actions"] = actions
    return entry
