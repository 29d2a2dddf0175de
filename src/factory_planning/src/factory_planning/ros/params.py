"""Reading a node's share of the scenario from its parameters, and the node's run store."""
from __future__ import annotations

import os
import sys
from typing import Optional

import rospkg
import rospy

from factory_planning.run_store import RunStore, RunStoreError
from factory_planning.scenario import Scenario, ScenarioError, parse_scenario_text

SHARE = "share"          # the run store's entry for the node's share of the scenario


def node_store() -> Optional[RunStore]:
    """This node's state for a restart in this run (factory_planning.run_store), or None with
    a warning when it cannot be kept (the node then starts afresh if restarted)."""
    root = os.path.join(rospkg.get_ros_home(), "cogfactory", "run_state")
    try:
        return RunStore(root, str(rospy.get_param("/run_id", "")), rospy.get_name())
    except (RunStoreError, OSError) as err:
        rospy.logwarn(f"{rospy.get_name()}: no state kept for a restart: {err}")
        return None


def scenario_from_param(name: str = "~scenario_yaml",
                        store: Optional[RunStore] = None) -> Scenario:
    """Parse the team's share of the scenario a launch file put in `name`; log FATAL once and
    exit on error, before the node advertises anything (STYLE §7). A share holds exactly one
    team: a document with several (a whole scenario given by mistake) is refused. The parameter
    is deleted once read, so that the parameter server holds no workspace; with a `store` the
    share is kept in the node's run store instead, and a restarted node (launch respawn: the
    parameter is gone) reads it back from there."""
    node = rospy.get_name()
    where = rospy.resolve_name(name)
    if rospy.has_param(name):
        text = rospy.get_param(name)
        rospy.delete_param(name)
    else:
        state = _load(store)
        text = state.get(SHARE) if state else None
        if text is None:
            rospy.logfatal(f"{node}: parameter {where} is not set; launch the node with "
                           "factory_bringup (it passes `cogfactory view SCENARIO --team TEAM`)")
            sys.exit(2)
        rospy.loginfo(f"{node}: restarted: its share of the scenario read back from "
                      f"{store.path}")
    try:
        scenario = parse_scenario_text(text, where)
        if len(scenario.teams) != 1:
            raise ScenarioError(f"{where}: {len(scenario.teams)} teams; a team node is given its "
                                "own team only: pass `cogfactory view SCENARIO --team TEAM`")
    except ScenarioError as err:
        rospy.logfatal(f"{node}: {err}")
        sys.exit(2)
    if store is not None:
        try:
            store.update(**{SHARE: text})
        except RunStoreError as err:
            rospy.logwarn(f"{node}: {err}; a restart of this node would have no scenario")
    return scenario


def _load(store: Optional[RunStore]) -> Optional[dict]:
    if store is None:
        return None
    try:
        return store.load()
    except RunStoreError as err:
        rospy.logerr(f"{rospy.get_name()}: {err}")
        return None
