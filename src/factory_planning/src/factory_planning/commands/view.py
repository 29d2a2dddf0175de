"""`cogfactory view SCENARIO (--public | --team NAME)`: print the part of a scenario that the
mediator (public) or one team may see, as YAML. Launch files pass it to nodes as a parameter, so
no node is ever given more than its share (the generated factory launch file reads each share
from a file `generate_launch` wrote with `share_text`, so roslaunch starts no process per
node to get it)."""
from __future__ import annotations

import argparse
from typing import Dict, Tuple

import yaml

from factory_planning.cli import CommandError
from factory_planning.inputs import describe
from factory_planning.scenario import Scenario, load_scenario, public_view, team_view


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("view", help="print the mediator's or one team's share")
    parser.add_argument("scenario", help="scenario YAML file")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--public", action="store_true", help="factory section and team names")
    group.add_argument("--team", metavar="NAME", help="one team's own entry")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    if args.public:
        view = public_view(scenario)
    elif args.team in scenario.team_names:
        view = team_view(scenario, args.team)
    else:
        raise CommandError(f"{scenario.source}: no team {describe(args.team)}; the scenario has "
                           f"{', '.join(scenario.team_names)}")
    print(share_text(view), end="")
    return 0


def share_text(view: object) -> str:
    """A share (public_view or team_view) as the YAML text a node's parameter holds."""
    return yaml.safe_dump(view, sort_keys=False, default_flow_style=None, width=100)


def shares(scenario: Scenario) -> Tuple[str, Dict[str, str]]:
    """Every share of a scenario as text: the mediator's, and each team's by its name."""
    return share_text(public_view(scenario)), {
        team: share_text(team_view(scenario, team)) for team in scenario.team_names}
