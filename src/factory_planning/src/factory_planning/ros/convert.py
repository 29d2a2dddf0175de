"""Conversions between factory_msgs and the ROS-free planning types."""
from __future__ import annotations

from typing import Any, Dict, List, Sequence

import rospy

from factory_msgs.msg import Cell, Commitment as CommitmentMsg, Plan, Query as QueryMsg
from factory_msgs.msg import TimedAction
from factory_planning.protocol import Commitment, Query

KIND_NAMES = {QueryMsg.Q1: "Q1", QueryMsg.Q2: "Q2", QueryMsg.Q3: "Q3"}
KIND_CODES = {name: code for code, name in KIND_NAMES.items()}


class MessageError(ValueError):
    """A request that cannot be turned into a planning question (one line)."""


def query_from_msg(msg: QueryMsg) -> Query:
    if msg.kind not in KIND_NAMES:
        raise MessageError(f"query kind {msg.kind} is not Q1 (1), Q2 (2) or Q3 (3)")
    kind = KIND_NAMES[msg.kind]
    if kind == "Q1":
        return Query(kind, msg.horizon)
    return Query(kind, msg.horizon, msg.robot_type, msg.count, msg.step)


def query_to_msg(query: Query) -> QueryMsg:
    return QueryMsg(kind=KIND_CODES[query.kind], horizon=query.horizon,
                    robot_type=query.robot_type or "", count=query.count, step=query.step)


def commitment_from_msg(msg: CommitmentMsg) -> Commitment:
    if msg.kind not in (CommitmentMsg.LEND, CommitmentMsg.BORROW):
        raise MessageError(f"commitment kind {msg.kind!r} is not lend or borrow")
    return Commitment(msg.kind, msg.robot_type, msg.count, msg.step)


def commitment_to_msg(commitment: Commitment) -> CommitmentMsg:
    return CommitmentMsg(kind=commitment.kind, robot_type=commitment.robot_type,
                         count=commitment.count, step=commitment.step)


def plan_to_msg(scenario: str, team: str, entry: Dict[str, Any],
                commitments: Sequence[Commitment]) -> Plan:
    """A `teams.<name>` JSON entry of DESIGN §5 as a Plan message."""
    msg = Plan(scenario=scenario, team=team, makespan=entry["makespan"])
    msg.header.stamp = rospy.Time.now()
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
    return msg


def plan_from_msg(msg: Plan) -> Dict[str, Any]:
    """The `teams.<name>` JSON entry of DESIGN §5 from a Plan message."""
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
    return {"makespan": msg.makespan, "cost": dict(zip(msg.cost_names, msg.cost_values)),
            "actions": actions}
