"""`cogfactory plan-team SCENARIO TEAM`: an optimal plan for one team under given commitments.

Writes the DESIGN §5 JSON (scenario, makespan, transfers [], teams {TEAM: ...}, stats), prints a
short summary on stdout and progress on stderr.
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import List

from factory_planning.cli import EXIT_NO_SOLUTION, CommandError
from factory_planning.hybrid import HybridError
from factory_planning.plan_io import plan_document, write_json
from factory_planning.scenario import SECONDARY_COSTS, load_scenario
from factory_planning.team_planner import Commitment, PlanningError, TeamPlanner


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("plan-team", help="optimal plan for one team (DESIGN §4-5)")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("team", help="team name")
    parser.add_argument("--lend", action="append", default=[], metavar="TYPE:COUNT:STEP",
                        help="commitment: lend COUNT robots of TYPE at STEP (repeatable)")
    parser.add_argument("--borrow", action="append", default=[], metavar="TYPE:COUNT:STEP",
                        help="commitment: borrow COUNT robots of TYPE arriving at STEP")
    parser.add_argument("--optimize", choices=("makespan",) + SECONDARY_COSTS,
                        help="secondary cost (default: the team's optimize: entry)")
    parser.add_argument("--out", help="write the plan JSON here (default: stdout summary only)")
    parser.add_argument("--jobs", type=int, default=1, help="solver processes (default 1)")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="[s] limit for proving the secondary cost optimal (default 60)")
    parser.set_defaults(func=run)


def parse_commitment(kind: str, text: str) -> Commitment:
    parts = text.split(":")
    if len(parts) != 3 or not parts[1].isdigit() or not parts[2].isdigit():
        raise CommandError(f"--{kind} {text}: expected TYPE:COUNT:STEP, e.g. wet_worker:1:5")
    return Commitment(kind, parts[0], int(parts[1]), int(parts[2]))


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    commitments: List[Commitment] = ([parse_commitment("lend", t) for t in args.lend]
                                     + [parse_commitment("borrow", t) for t in args.borrow])
    if args.jobs < 1:
        raise CommandError(f"--jobs {args.jobs}: use at least 1")
    started = time.perf_counter()
    progress = lambda message: print(message, file=sys.stderr, flush=True)  # noqa: E731
    try:
        with TeamPlanner(scenario, args.team, jobs=args.jobs, progress=progress) as planner:
            plan = planner.plan(commitments, optimize=args.optimize, timeout_s=args.timeout)
            stats = {"queries": planner.stats.asked, "solver_calls": planner.stats.solved,
                     "t_local_s": round(time.perf_counter() - started, 3),
                     "optimal": plan.optimal}
            if "feasibility" in plan.stats:            # hybrid reasoning (docs/hybrid.md)
                stats["feasibility"] = plan.stats["feasibility"]
    except (PlanningError, HybridError) as err:
        message = str(err)
        code = EXIT_NO_SOLUTION if "no plan" in message else 2
        raise CommandError(message, code) from None
    document = plan_document(scenario.name, {args.team: plan}, stats=stats)
    if args.out:
        write_json(args.out, document)
    transfers = ", ".join(f"{c.kind} {c.count} {c.robot_type} at {c.step}"
                          for c in commitments) or "none"
    cost = ", ".join(f"{k} {v}" for k, v in plan.cost.items())
    proven = "" if plan.optimal else " (not proven optimal: timeout)"
    print(f"{args.team}: makespan {plan.makespan}, {cost}{proven}, {len(plan.actions)} actions; "
          f"commitments: {transfers}" + (f"; written to {args.out}" if args.out else ""))
    return 0
