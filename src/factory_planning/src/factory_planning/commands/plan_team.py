"""`cogfactory plan-team SCENARIO TEAM`: an optimal plan for one team under given commitments.

Writes the DESIGN §5 JSON (scenario, makespan, transfers [], teams {TEAM: ...}, stats), prints a
short summary on stdout and progress on stderr.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from typing import List

from factory_planning import limits
from factory_planning.inputs import describe

from factory_planning.cli import EXIT_NO_SOLUTION, CommandError
from factory_planning.commands import arguments
from factory_planning.hybrid import HybridError
from factory_planning.inputs import check_writable
from factory_planning.commands.plan import optimality
from factory_planning.plan_io import plan_document, team_plan_to_json, write_json
from factory_planning.scenario import SECONDARY_COSTS, Scenario, load_scenario
from factory_planning.team_planner import Commitment, NoPlanError, PlanningError, TeamPlanner


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("plan-team", help="optimal plan for one team (DESIGN §4-5)")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("team", help="team name")
    parser.add_argument("--lend", action="append", default=[], metavar="TYPE:COUNT:STEP",
                        type=arguments.lend,
                        help="commitment: lend COUNT robots of TYPE at STEP (repeatable)")
    parser.add_argument("--borrow", action="append", default=[], metavar="TYPE:COUNT:STEP",
                        type=arguments.borrow,
                        help="commitment: borrow COUNT robots of TYPE arriving at STEP")
    parser.add_argument("--optimize", choices=("makespan",) + SECONDARY_COSTS,
                        help="secondary cost (default: the team's optimize: entry)")
    parser.add_argument("--out", help="write the plan JSON here (default: stdout summary only)")
    parser.add_argument("--jobs", type=arguments.jobs, default=1,
                        help="solver processes (default 1)")
    parser.add_argument("--timeout", type=arguments.cost_cap_s, default=60.0,
                        help="[s] cap on proving the secondary cost optimal (default 60; 0: "
                             "the first plan); a capped cost is reported with its lower bound")
    parser.set_defaults(func=run)


@dataclass
class Job:
    """A checked plan-team request: everything is validated before any planning starts."""
    scenario: Scenario
    team: str
    commitments: List[Commitment]


def prepare(args: argparse.Namespace) -> Job:
    """Load and check everything the command needs (scenario, team, commitments against the
    scenario's types and bounds, the output folder); raises CommandError / ScenarioError."""
    scenario = load_scenario(args.scenario)
    if args.team not in scenario.team_names:
        raise CommandError(f"{scenario.source}: no team {describe(args.team)}; the scenario has "
                           f"{', '.join(scenario.team_names)}")
    team = scenario.team(args.team)
    if args.out:
        check_writable(args.out, "--out", CommandError)
    commitments: List[Commitment] = list(args.lend) + list(args.borrow)
    if len(commitments) > limits.MAX_COMMITMENTS:
        raise CommandError(f"--lend/--borrow: {len(commitments)} commitments (limit "
                           f"{limits.MAX_COMMITMENTS}); one per transfer")
    for c in commitments:
        option = f"--{c.kind} {c.robot_type}:{c.count}:{c.step}"
        robot_type = scenario.robot_types.get(c.robot_type)
        if robot_type is None or not robot_type.exchangeable:
            raise CommandError(f"{option}: {c.robot_type} is not an exchangeable robot type of "
                               f"{scenario.source}; use one of "
                               f"{', '.join(scenario.exchangeable_types) or 'none'}")
        if c.kind == "borrow" and c.count > scenario.transfer.max_robots.get(c.robot_type, 0):
            raise CommandError(f"{option}: count {c.count} is above the transfer bound "
                               f"max_robots.{c.robot_type} = "
                               f"{scenario.transfer.max_robots.get(c.robot_type, 0)}")
        if c.kind == "lend":
            own = sum(1 for r in team.robots if r.type == c.robot_type)
            if c.count > own:
                raise CommandError(f"{option}: team {team.name} has {own} {c.robot_type} "
                                   "robot(s) to lend")
        if c.step > scenario.max_makespan:
            raise CommandError(f"{option}: step {c.step} is after max_makespan "
                               f"{scenario.max_makespan}")
    return Job(scenario, args.team, commitments)


def run(args: argparse.Namespace) -> int:
    job = prepare(args)
    scenario, commitments = job.scenario, job.commitments
    started = time.perf_counter()
    progress = lambda message: print(message, file=sys.stderr, flush=True)  # noqa: E731
    try:
        with TeamPlanner(scenario, job.team, jobs=args.jobs, progress=progress) as planner:
            plan = planner.plan(commitments, optimize=args.optimize, timeout_s=args.timeout)
            stats = {"queries": planner.stats.asked, "solver_calls": planner.stats.solved,
                     "t_local_s": round(time.perf_counter() - started, 3),
                     "optimal": plan.optimal}
            if "feasibility" in plan.stats:            # hybrid reasoning (docs/hybrid.md)
                stats["feasibility"] = plan.stats["feasibility"]
    except NoPlanError as err:
        raise CommandError(str(err), EXIT_NO_SOLUTION) from None
    except (PlanningError, HybridError) as err:
        raise CommandError(str(err)) from None
    document = plan_document(scenario.name, {job.team: plan}, stats=stats)
    if args.out:
        write_json(args.out, document)
    transfers = ", ".join(f"{c.kind} {c.count} {c.robot_type} at {c.step}"
                          for c in commitments) or "none"
    cost = ", ".join(f"{k} {v}" for k, v in plan.cost.items())
    proven = f" ({optimality(team_plan_to_json(plan))})"
    print(f"{job.team}: makespan {plan.makespan}, {cost}{proven}, {len(plan.actions)} actions; "
          f"commitments: {transfers}" + (f"; written to {args.out}" if args.out else ""))
    return 0
