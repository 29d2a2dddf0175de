"""`cogfactory generate --seed N [--teams K] [--out FILE]`: a seeded factory for soak runs
(factory_planning.generate): the same seed always gives the same YAML, which validates and has
a plan within its max_makespan."""
from __future__ import annotations

import argparse

from factory_planning import generate
from factory_planning.cli import CommandError
from factory_planning.commands import arguments
from factory_planning.inputs import check_writable

seed = arguments.bounded_int(0, 10 ** 12 - 1, "a seed")
teams = arguments.bounded_int(generate.MIN_TEAMS, generate.MAX_TEAMS, "a number of teams")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "generate", help="write a seeded, solvable factory scenario (for soak runs)",
        description="Write the scenario of a seeded random factory: 2-5 teams, 3x3 to 8x5 "
                    "workspaces of 0.3-1.0 m cells, youBot workers and NXT chargers, static "
                    "obstacles, crowded pit stops, teams that need help, unique tags, "
                    "workspaces apart on the floor. The same seed gives the same file.")
    parser.add_argument("--seed", type=seed, required=True, help="whole number 0..10^12-1")
    parser.add_argument("--teams", type=teams,
                        help=f"number of teams, {generate.MIN_TEAMS}..{generate.MAX_TEAMS} "
                             "(default: drawn from the seed)")
    parser.add_argument("--out", metavar="FILE", help="scenario YAML (default: standard output)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.out:
        check_writable(args.out, "--out", CommandError)
    text = generate.generate(args.seed, args.teams)
    if not args.out:
        print(text, end="")
        return 0
    with open(args.out, "w", encoding="utf-8") as stream:
        stream.write(text)
    return 0
