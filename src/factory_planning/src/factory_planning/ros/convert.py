"""Conversions between factory_msgs and the ROS-free planning types. Requests are checked
field by field on the way in (kinds, name lengths, list sizes, sentinel values), so the host's
handlers see only well-typed values; every refusal is a one-line MessageError."""
from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import rospy

from factory_msgs.msg import Cell, Commitment as CommitmentMsg, Plan, Query as QueryMsg
from factory_msgs.msg import GlobalPlan, TeamOutcome, TimedAction, Transfer
from factory_planning import limits
from factory_planning.assembly import summary_from_fields, team_entry_from_fields
from factory_planning.inputs import describe
from factory_planning.protocol import Commitment, Query
from factory_planning.team_host import ReplanRobot

KIND_NAMES = {QueryMsg.Q1: "Q1", QueryMsg.Q2: "Q2", QueryMsg.Q3: "Q3"}
KIND_CODES = {name: code for code, name in KIND_NAMES.items()}


class MessageError(ValueError):
    """A request that cannot be turned into a planning question (one line)."""


def _name(value: Any, what: str) -> str:
    if not isinstance(value, str) or len(value) > 2 * limits.MAX_NAME_LENGTH:
        raise MessageError(f"{what} {describe(value)} is not a name (at most "
                           f"{2 * limits.MAX_NAME_LENGTH} characters)")
    return value


def _count(items: Sequence[Any], limit: int, what: str) -> None:
    if len(items) > limit:
        raise MessageError(f"{len(items)} {what} (limit {limit})")


def query_from_msg(msg: QueryMsg) -> Query:
    if msg.kind not in KIND_NAMES:
        raise MessageError(f"query kind {describe(msg.kind)} is not Q1 (1), Q2 (2) or Q3 (3)")
    kind = KIND_NAMES[msg.kind]
    if msg.from_step < 0:
        raise MessageError(f"query from_step {msg.from_step} is negative; 0 = from the start")
    if kind == "Q1":
        return Query(kind, msg.horizon, from_step=msg.from_step)
    return Query(kind, msg.horizon, _name(msg.robot_type, "robot_type"), msg.count, msg.step,
                 msg.from_step)


def queries_from_msgs(msgs: Sequence[QueryMsg]) -> List[Query]:
    _count(msgs, limits.MAX_QUERIES_PER_BATCH, "questions in one batch")
    return [query_from_msg(m) for m in msgs]


def query_to_msg(query: Query) -> QueryMsg:
    return QueryMsg(kind=KIND_CODES[query.kind], horizon=query.horizon,
                    robot_type=query.robot_type or "", count=query.count, step=query.step,
                    from_step=query.from_step)


def commitment_from_msg(msg: CommitmentMsg) -> Commitment:
    if msg.kind not in (CommitmentMsg.LEND, CommitmentMsg.BORROW):
        raise MessageError(f"commitment kind {describe(msg.kind)} is not lend or borrow")
    return Commitment(msg.kind, _name(msg.robot_type, "robot_type"), msg.count, msg.step)


def commitments_from_msgs(msgs: Sequence[CommitmentMsg]) -> List[Commitment]:
    _count(msgs, limits.MAX_COMMITMENTS, "commitments")
    return [commitment_from_msg(m) for m in msgs]


def optional_text(value: Any, what: str) -> Optional[str]:
    """A string field where empty means 'not given' (Assign.optimize)."""
    return _name(value, what) or None


def replan_request(request: Any) -> tuple:
    """(from_step, robots, done, extra_obstacles) of a Replan request, typed for
    TeamPlannerHost.handle_replan; RobotState.battery -1 means 'no battery model'."""
    _count(request.robots, limits.MAX_ROBOTS_PER_TEAM + limits.MAX_COMMITMENTS
           * limits.MAX_TRANSFER_ROBOTS, "robots")
    _count(request.done, limits.MAX_TOYS_PER_TEAM * limits.MAX_STAGES, "done stages")
    _count(request.extra_obstacles, limits.MAX_GRID_CELLS, "extra obstacles")
    robots = []
    for r in request.robots:
        if r.battery < -1:
            raise MessageError(f"robot {describe(r.robot)}: battery {r.battery}; send -1 for a "
                               "robot without battery model")
        robots.append(ReplanRobot(robot=_name(r.robot, "robot"), cell=(r.cell.x, r.cell.y),
                                  tool=_name(r.tool, "tool") or "none",
                                  battery=None if r.battery == -1 else r.battery))
    done = [_name(item, "done stage") for item in request.done]
    return (request.from_step, robots, done, [(c.x, c.y) for c in request.extra_obstacles])


def commitment_to_msg(commitment: Commitment) -> CommitmentMsg:
    return CommitmentMsg(kind=commitment.kind, robot_type=commitment.robot_type,
                         count=commitment.count, step=commitment.step)


def plan_to_msg(scenario: str, team: str, entry: Dict[str, Any],
                commitments: Sequence[Commitment], stamp: Optional[rospy.Time] = None) -> Plan:
    """A `teams.<name>` JSON entry of DESIGN §5 as a Plan message (stamped now by default)."""
    msg = Plan(scenario=scenario, team=team, makespan=entry["makespan"])
    msg.header.stamp = stamp if stamp is not None else rospy.Time.now()
    msg.commitments = [commitment_to_msg(c) for c in commitments]
    for action in entry["actions"]:
        item = TimedAction(t=action["t"], robot=action["robot"], action=action["action"])
        if action["action"] == "move":
            item.to = Cell(x=action["to"][0], y=action["to"][1])
        elif action["action"] == "lend":
            item.team = action.get("to") or ""
        item.tool = action.get("tool", "")
        item.toy = action.get("toy", "")
        item.stage = action.get("stage", "")
        item.target = action.get("target", "")
        msg.actions.append(item)
    msg.cost_names = list(entry.get("cost", {}))
    msg.cost_values = [float(v) for v in entry.get("cost", {}).values()]
    msg.optimal = bool(entry.get("optimal", True))
    bounds = entry.get("cost_bound", {})
    msg.cost_bounds = [float(bounds[k]) for k in msg.cost_names if k in bounds]
    msg.cost_cap_s = float(entry.get("cost_cap_s") or 0.0)
    return msg


def plan_from_msg(msg: Plan) -> Dict[str, Any]:
    """The `teams.<name>` JSON entry of DESIGN §5 from a Plan message."""
    return team_entry_from_fields(msg)


def global_plan_to_msg(summary: Dict[str, Any], stamp: Optional[rospy.Time] = None
                       ) -> GlobalPlan:
    """The mediator's summary (`Mediator.assign_all`) as the GlobalPlan of /mediator/plan."""
    msg = GlobalPlan(scenario=summary["scenario"], makespan=summary["makespan"],
                     makespan_optimal=bool(summary.get("makespan_optimal", False)),
                     from_step=int(summary.get("from_step", 0)))
    msg.header.stamp = stamp if stamp is not None else rospy.Time.now()
    for team, entry in summary["teams"].items():
        own = entry.get("own_makespan")
        msg.teams.append(TeamOutcome(team=team, makespan=entry["makespan"],
                                     own_makespan=-1 if own is None else own,
                                     optimal=bool(entry.get("optimal", False))))
    for t in summary["transfers"]:
        msg.transfers.append(Transfer(from_team=t["from"], to_team=t["to"],
                                      robot_type=t["type"], count=t["count"],
                                      lend_step=t["lend_step"], arrive_step=t["arrive_step"]))
    stats = summary.get("stats", {})
    msg.queries = int(stats.get("queries", 0))
    msg.inferred = int(stats.get("inferred", 0))
    msg.t_query_s = float(stats.get("t_query_s", 0.0))
    msg.t_coord_s = float(stats.get("t_coord_s", 0.0))
    msg.t_local_s = float(stats.get("t_local_s", 0.0))
    return msg


def global_plan_from_msg(msg: Any) -> Dict[str, Any]:
    """The summary dict (the form `assembly.assemble` takes) of a GlobalPlan message."""
    return summary_from_fields(msg)
