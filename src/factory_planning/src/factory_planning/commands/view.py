"""`cogfactory view SCENARIO (--public | --team NAME)`: print the part of a scenario that the
mediator (public) or one team may see, as YAML. Launch files pass it to nodes as a parameter, so
no node is ever given more than its share."""
from __future__ import annotations

import argparse

import yaml

from factory_planning.cli import CommandError
from factory_planning.inputs import describe
from factory_planning.scenario import load_scenario, public_view, team_view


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
    print(yaml.safe_dump(view, sort_keys=False, default_flow_style=None, width=100), end="")
    return 0
