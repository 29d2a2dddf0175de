"""`cogfactory`: command-line entry point. Each sub-command lives in its own module that exposes
``register(subparsers)``; the registered handler returns the process exit code.

Exit codes: 0 ok, 1 a check failed (e.g. an invalid plan), 2 bad input (scenario, file, arguments),
3 no solution (e.g. no plan within the horizon), 70 internal error (a bug: an exception nothing
expected; one line, and the traceback with COGFACTORY_TRACEBACK=1). A refusal of bad input is
one line on stderr naming the file, the YAML/JSON path or the argument, the rule, what was found
and the fix.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback
from typing import List, NoReturn, Optional

from factory_planning.inputs import InputError, one_line
from factory_planning.logs import to_stderr

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_NO_SOLUTION = 0, 1, 2, 3
EXIT_INTERNAL = 70          # sysexits EX_SOFTWARE: never 1, so a crash never reads "check failed"

# Sub-command modules, in the order `cogfactory --help` lists them.
COMMAND_MODULES = (
    "factory_planning.commands.check_scenario",
    "factory_planning.commands.collaborate",
    "factory_planning.commands.plan",
    "factory_planning.commands.validate",
    "factory_planning.commands.view",
    "factory_planning.commands.plan_team",
    "factory_planning.commands.bench",
    "factory_planning.commands.generate",
)


class CommandError(Exception):
    """An error for the operator: printed as one line, exits with `code`."""

    def __init__(self, message: str, code: int = EXIT_BAD_INPUT):
        super().__init__(one_line(message))
        self.code = code


class OneLineParser(argparse.ArgumentParser):
    """argparse with one-line refusals (`cogfactory plan-team: argument --jobs: ...; see
    cogfactory plan-team --help`), exit 2; sub-command parsers are of this class too."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {one_line(message)}; see `{self.prog} "
                                  "--help`\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="cogfactory", description="Cognitive factory planning tools.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for module_name in COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exit_:          # --help (0) or a refused argument (2)
        return exit_.code if isinstance(exit_.code, int) else EXIT_BAD_INPUT
    to_stderr("cogfactory")
    try:
        return args.func(args)
    except InputError as err:            # scenario, plan, instance: one line, exit 2
        print(f"cogfactory: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except CommandError as err:
        print(f"cogfactory: {err}", file=sys.stderr)
        return err.code
    except KeyboardInterrupt:
        print("cogfactory: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # noqa: BLE001 - a bug: one line and exit 70, never exit 1
        if os.environ.get("COGFACTORY_TRACEBACK"):
            traceback.print_exc()
        print(f"cogfactory: internal error ({type(err).__name__}: {one_line(err, 200)}); this "
              "is a bug, please report it with the input (COGFACTORY_TRACEBACK=1 shows the "
              "traceback)", file=sys.stderr)
        return EXIT_INTERNAL
