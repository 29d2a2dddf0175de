"""Reading a node's share of the scenario from its parameters."""
from __future__ import annotations

import sys

import rospy

from factory_planning.scenario import Scenario, ScenarioError, parse_scenario_text


def scenario_from_param(name: str = "~scenario_yaml") -> Scenario:
    """Parse the scenario text a launch file put in `name`; log FATAL once and exit on error,
    before the node advertises anything (STYLE §7)."""
    node = rospy.get_name()
    if not rospy.has_param(name):
        rospy.logfatal(f"{node}: parameter {rospy.resolve_name(name)} is not set; launch the node "
                       "with factory_bringup (it passes `cogfactory view SCENARIO --team TEAM`)")
        sys.exit(2)
    try:
        return parse_scenario_text(rospy.get_param(name), rospy.resolve_name(name))
    except ScenarioError as err:
        rospy.logfatal(f"{node}: {err}")
        sys.exit(2)
