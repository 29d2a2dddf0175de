"""Reading the global plan from a running factory: the mediator's GlobalPlan on
`mediator/plan` and, for an operator who owns every team, the full DESIGN §5 plan assembled
with each team's latched `<team>/plan` (`factory_planning.assembly`). Used by the
`assemble_plan` tool, `wait_for_factory` and the integration tests."""
from __future__ import annotations

from typing import Any, Dict, Tuple

import rospy

from factory_msgs.msg import GlobalPlan, Plan
from factory_planning.assembly import AssemblyError, assemble
from factory_planning.ros.convert import global_plan_from_msg, plan_from_msg


class PlanUnavailable(Exception):
    """No global plan, or a team plan missing or published after it (one line)."""


def wait_for_summary(timeout_s: float) -> Tuple[Dict[str, Any], GlobalPlan]:
    """The mediator's summary (and its message), waiting up to `timeout_s` for the latch."""
    try:
        msg = rospy.wait_for_message("mediator/plan", GlobalPlan, timeout=timeout_s)
    except rospy.ROSException:
        raise PlanUnavailable(f"no global plan on {rospy.resolve_name('mediator/plan')} within "
                              f"{timeout_s:g} s; has the mediator finished "
                              "(mediator/status)?") from None
    return global_plan_from_msg(msg), msg


def team_plans(summary: Dict[str, Any], stamp: rospy.Time,
               timeout_s: float) -> Dict[str, Dict[str, Any]]:
    """Each team's latched plan, which must be the one it published for the global plan
    (stamped no later than the mediator's message; a later one is a replan)."""
    plans = {}
    for team in summary["teams"]:
        topic = rospy.resolve_name(f"{team}/plan")
        try:
            msg = rospy.wait_for_message(f"{team}/plan", Plan, timeout=timeout_s)
        except rospy.ROSException:
            raise PlanUnavailable(f"no plan on {topic} within {timeout_s:g} s; is team "
                                  f"{team} running?") from None
        if msg.header.stamp > stamp:
            raise PlanUnavailable(f"{topic} was published after the global plan (team {team} "
                                  "replanned); the global plan no longer describes it")
        plans[team] = plan_from_msg(msg)
    return plans


def wait_for_plan(timeout_s: float) -> Dict[str, Any]:
    """The full DESIGN §5 plan of the running factory; raises PlanUnavailable or
    AssemblyError."""
    summary, msg = wait_for_summary(timeout_s)
    return assemble(summary, team_plans(summary, msg.header.stamp, timeout_s))


__all__ = ["PlanUnavailable", "AssemblyError", "wait_for_summary", "team_plans",
           "wait_for_plan"]
