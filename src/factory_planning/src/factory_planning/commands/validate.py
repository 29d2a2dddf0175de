"""`cogfactory validate SCENARIO PLAN`: check a plan against DESIGN §4 with the independent
simulator; exit 1 with the first violated rule."""
from __future__ import annotations

import argparse
import json

from factory_planning.cli import EXIT_CHECK_FAILED, CommandError
from factory_planning.scenario import load_scenario
from factory_planning.validator import PlanFormatError, validate_plan


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("validate", help="check a plan JSON against the domain rules")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("plan", help="plan JSON file (DESIGN §5)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    try:
        with open(args.plan, encoding="utf-8") as stream:
            plan = json.load(stream)
    except OSError as err:
        raise CommandError(f"{args.plan}: cannot read the plan ({err.strerror}); "
                           "check the path") from None
    except json.JSONDecodeError as err:
        raise CommandError(f"{args.plan}: line {err.lineno}: malformed JSON ({err.msg})") from None
    try:
        violations = validate_plan(scenario, plan)
    except PlanFormatError as err:
        raise CommandError(f"{args.plan}: {err}") from None
    if violations:
        print(str(violations[0]))
        return EXIT_CHECK_FAILED
    teams = plan["teams"]
    print(f"valid: {len(teams)} team plan(s), makespan "
          f"{plan.get('makespan', max(t['makespan'] for t in teams.values()))}, "
          f"{len(plan.get('transfers', []))} transfer(s)")
    return 0
