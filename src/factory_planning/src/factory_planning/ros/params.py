"""Reading a node's share of the scenario from its parameters."""
from __future__ import annotations

import sys

import rospy

from factory_planning.scenario import Scenario, ScenarioError, parse_scenario_text


def scenario_from_param(name: str = "~scenario_yaml") -> Scenario:
    """Parse the team's share of the scenario a launch file put in `name`; log FATAL once and
    exit on error, before the node advertises anything (STYLE §7). A share holds exactly one
    team: a document with several (a whole scenario given by mistake) is refused, and its
    parameter deleted, so that no team node holds another team's data."""
    node = rospy.get_name()
    if not rospy.has_param(name):
        rospy.logfatal(f"{node}: parameter {rospy.resolve_name(name)} is not set; launch the node "
                       "with factory_bringup (it passes `cogfactory view SCENARIO --team TEAM`)")
        sys.exit(2)
    try:
        scenario = parse_scenario_text(rospy.get_param(name), rospy.resolve_name(name))
        if len(scenario.teams) != 1:
            raise ScenarioError(f"{rospy.resolve_name(name)}: {len(scenario.teams)} teams; a team "
                                "node is given its own team only: pass `cogfactory view SCENARIO "
                                "--team TEAM`")
    except ScenarioError as err:
        rospy.logfatal(f"{node}: {err}")
        rospy.delete_param(name)
        sys.exit(2)
    return scenario
