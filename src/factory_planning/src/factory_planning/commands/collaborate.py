"""`cogfactory collaborate INPUT.json`: solve one FINDCOLLABORATION_n instance, print JSON.

Prints {"exists": bool, "f": [[lender, borrower, l, u, type], ...], "seconds": s} on stdout.
Exit 0 for an answer (also when no collaboration exists), 2 for bad input.
"""
from __future__ import annotations

import argparse
import json

from factory_planning.cli import EXIT_OK, CommandError
from factory_planning.collaboration import CollaborationInputError, load_instance, solve


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "collaborate", help="solve FINDCOLLABORATION_n for one JSON instance (mediator)")
    parser.add_argument("input", metavar="INPUT.json",
                        help="instance: types, max_robots, horizon, delay, lend_earliest, "
                             "borrow_latest (see docs/coordination.md)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    try:
        instance = load_instance(args.input)
    except CollaborationInputError as err:
        raise CommandError(str(err)) from None
    print(json.dumps(solve(instance).to_dict()))
    return EXIT_OK
