"""`cogfactory`: command-line entry point. Each sub-command lives in its own module that exposes
``register(subparsers)``; the registered handler returns the process exit code.

Exit codes: 0 ok, 1 a check failed (e.g. an invalid plan), 2 bad input (scenario, file, arguments),
3 no solution (e.g. no plan within the horizon).
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

from factory_planning.logs import to_stderr
from factory_planning.scenario import ScenarioError

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_NO_SOLUTION = 0, 1, 2, 3

# Sub-command modules, in the order `cogfactory --help` lists them.
COMMAND_MODULES = (
    "factory_planning.commands.check_scenario",
    "factory_planning.commands.collaborate",
    "factory_planning.commands.plan",
    "factory_planning.commands.validate",
    "factory_planning.commands.view",
    "factory_planning.commands.plan_team",
    "factory_planning.commands.bench",
)


class CommandError(Exception):
    """An error for the operator: printed as one line, exits with `code`."""

    def __init__(self, message: str, code: int = EXIT_BAD_INPUT):
        super().__init__(message)
        self.code = code


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cogfactory",
                                     description="Cognitive factory planning tools.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for module_name in COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    to_stderr("cogfactory")
    try:
        return args.func(args)
    except ScenarioError as err:
        print(f"cogfactory: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except CommandError as err:
        print(f"cogfactory: {err}", file=sys.stderr)
        return err.code
    except KeyboardInterrupt:
        print("cogfactory: interrupted", file=sys.stderr)
        return 130
