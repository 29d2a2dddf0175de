"""`cogfactory plan SCENARIO`: the whole pipeline in one process tree. Each team's planner runs
in its own worker process with only its share of the scenario; the mediator sees only the
public part; the global plan is checked by the independent validator before it is written."""
from __future__ import annotations

import argparse
import sys
import time
from typing import Any, Dict, List, Optional

from factory_planning.assembly import AssemblyError, assemble
from factory_planning.cli import EXIT_CHECK_FAILED, EXIT_NO_SOLUTION, CommandError
from factory_planning.commands import arguments
from factory_planning.inputs import check_writable
from factory_planning.local_teams import ProcessTeamClient, TeamWorkerError
from factory_planning.mediator import Mediator, MediatorError, NoCollaboration, PublicFactory
from factory_planning.plan_io import write_json
from factory_planning.scenario import SECONDARY_COSTS, Scenario, load_scenario, public_view
from factory_planning.team_planner import DEFAULT_OPTIMIZE_TIMEOUT_S
from factory_planning.validator import validate_plan


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("plan", help="global plan: queries, coordination, local plans")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("--out", metavar="FILE", help="plan JSON (default: <factory>-plan.json)")
    parser.add_argument("--jobs", type=arguments.jobs, default=1, metavar="N",
                        help="solver processes per team for query batches (default 1)")
    parser.add_argument("--optimize", choices=("makespan",) + SECONDARY_COSTS,
                        help="secondary cost for every team (default: each team's own)")
    parser.add_argument("--gantt", metavar="FILE.png", help="also draw the plan as a Gantt chart")
    parser.add_argument("--timeout", type=arguments.cost_cap_s, default=DEFAULT_OPTIMIZE_TIMEOUT_S,
                        metavar="S", help="[s] cap on each team's secondary-cost optimisation "
                        f"(default {DEFAULT_OPTIMIZE_TIMEOUT_S:g}; 0: the first plan); a capped "
                        "cost is reported with its lower bound")
    parser.set_defaults(func=run)


def progress(message: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {message}", file=sys.stderr, flush=True)


def global_plan(scenario: Scenario, jobs: int = 1, optimize: Optional[str] = None,
                timeout_s: float = DEFAULT_OPTIMIZE_TIMEOUT_S) -> Dict[str, Any]:
    """Plan the whole factory; raises NoCollaboration, MediatorError or TeamWorkerError.

    The mediator gets only answers and makespans; this function owns every team (their
    worker processes), so it assembles the full plan from the mediator's summary and the
    teams' own plans, as an operator's `assemble_plan` does over ROS."""
    started = time.monotonic()
    progress(f"grounding {len(scenario.teams)} team planner(s)")
    clients: List[ProcessTeamClient] = []
    try:
        for team in scenario.team_names:
            clients.append(ProcessTeamClient(scenario, team, jobs=jobs, optimize=optimize,
                                             timeout_s=timeout_s))
        setup = [client.last_cpu_s for client in clients]     # each team's grounding
        setup_s = time.monotonic() - started
        mediator = Mediator(PublicFactory.from_view(public_view(scenario)), clients,
                            progress=progress)
        try:
            coordination = mediator.coordinate()
            progress(f"{mediator.stats.to_dict()['queries']} questions answered, "
                     f"{mediator.stats.inferred} inferred; global makespan "
                     f"{coordination.makespan}")
            summary = mediator.assign_all(coordination)
            plan = assemble(summary, {client.name: client.plan for client in clients})
            plan["stats"]["own_makespans"] = coordination.own
            plan["stats"]["distributed_setup_s"] = (None if None in setup
                                                    else round(max(setup), 3))
            # wall clock from the start, the team processes' start-up included (they ground
            # lazily, with their first questions)
            plan["stats"]["setup_s"] = round(setup_s, 3)
            plan["stats"]["total_s"] = round(time.monotonic() - started, 3)
            return plan
        finally:
            mediator.close()
    finally:
        for client in clients:
            client.close()


def optimality(entry: Dict[str, Any]) -> str:
    """'proven optimal', or what a time cap left open: the lower bound and the gap."""
    if entry.get("optimal", True):
        return "proven optimal"
    bounds = ", ".join(f"{k} >= {v:g} (gap {entry.get('cost_gap', {}).get(k, 0) * 100:.0f} %)"
                       for k, v in entry.get("cost_bound", {}).items())
    cap = entry.get("cost_cap_s")
    return (f"NOT proven optimal (cost search capped at {cap:g} s" if cap is not None
            else "NOT proven optimal (") + (f"; lower bound {bounds})" if bounds else ")")


def summary(plan: Dict[str, Any]) -> str:
    own = plan["stats"]["own_makespans"]
    stuck = [team for team, m in own.items() if m is None]
    worst = f"{', '.join(stuck)} cannot finish alone" if stuck else \
        f"worst team alone: {max(own.values())}"
    lines = [f"{plan['scenario']}: global makespan {plan['makespan']} ({worst})"]
    for t in plan["transfers"]:
        lines.append(f"  transfer: {t['from']} lends {t['count']} {t['type']} "
                     f"({', '.join(t['robots'])}) at step {t['lend_step']}, arriving at "
                     f"{t['to']} at step {t['arrive_step']}")
    if not plan["transfers"]:
        lines.append("  no transfer: no team can help another within fewer steps")
    for team, entry in plan["teams"].items():
        alone = own.get(team)
        costs = ", ".join(f"{k} {v:g}" for k, v in entry.get("cost", {}).items())
        lines.append(f"  {team}: makespan {entry['makespan']} (alone: "
                     f"{alone if alone is not None else 'impossible'}), "
                     f"{len(entry['actions'])} actions" + (f", {costs}" if costs else "")
                     + f"; {optimality(entry)}")
    stats = plan["stats"]
    lines.append(f"  {stats['queries']} questions, T_query {stats['t_query_s']:.2f} s, "
                 f"T_coord {stats['t_coord_s']:.2f} s, local plans {stats['t_local_s']:.2f} s"
                 + (f"; end to end {stats['total_s']:.2f} s (team planners' start-up "
                    f"{stats['setup_s']:.2f} s)" if "total_s" in stats else ""))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    out = args.out or f"{scenario.name}-plan.json"
    check_writable(out, "--out", CommandError)          # before any planning, not after it
    if args.gantt:
        check_writable(args.gantt, "--gantt", CommandError)
    try:
        plan = global_plan(scenario, jobs=args.jobs, optimize=args.optimize,
                           timeout_s=args.timeout)
    except NoCollaboration as err:
        print(f"cogfactory: {scenario.source}: {err}", file=sys.stderr)
        return EXIT_NO_SOLUTION
    except (MediatorError, TeamWorkerError, AssemblyError) as err:
        raise CommandError(f"{scenario.source}: {err}", code=EXIT_CHECK_FAILED) from None
    violations = validate_plan(scenario, plan)
    if violations:
        raise CommandError(f"{scenario.source}: the global plan fails validation: "
                           f"{violations[0]}", code=EXIT_CHECK_FAILED)
    write_json(out, plan)
    print(summary(plan))
    print(f"  plan written to {out}")
    if args.gantt:
        from factory_planning.gantt import draw_gantt
        draw_gantt(plan, args.gantt)
        print(f"  Gantt chart written to {args.gantt}")
    return 0
