"""`cogfactory validate SCENARIO PLAN`: check a plan against DESIGN §4 with the independent
simulator; exit 1 with the first violated rule."""
from __future__ import annotations

import argparse

from factory_planning.cli import EXIT_CHECK_FAILED, CommandError
from factory_planning.plan_io import load_plan
from factory_planning.scenario import load_scenario
from factory_planning.validator import PlanFormatError, validate_plan


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("validate", help="check a plan JSON against the domain rules")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("plan", help="plan JSON file (DESIGN §5)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    plan = load_plan(args.plan)
    try:
        violations = validate_plan(scenario, plan)
    except PlanFormatError as err:
        raise CommandError(f"{args.plan}: {err}") from None
    if violations:
        print(str(violations[0]))
        return EXIT_CHECK_FAILED
    print(f"valid: {len(plan['teams'])} team plan(s), makespan {plan['makespan']}, "
          f"{len(plan.get('transfers', []))} transfer(s)")
    return 0
