"""`cogfactory bench KIND [--json FILE] [--jobs N]`: benchmarks (DESIGN §8); `cogfactory bench
queries SCENARIO TEAM` runs table1's query batch for one team of any scenario.

Each kind is a runner in RUNNERS: ``runner(args) -> list of records`` (dicts). A runner prints
its human table on stdout and progress on stderr; `--json` writes the records (for `all`, an
object KIND -> records). To add a kind, add one entry to RUNNERS and, if it needs options of its
own, a function to OPTION_ADDERS that adds them to the parser.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any, Callable, Dict, List

from factory_planning import limits
from factory_planning.cli import CommandError
from factory_planning.commands import arguments
from factory_planning.inputs import describe
from factory_planning.scenario import load_scenario

DEFAULT_BATCH_CAP_S = 600.0     # [s] a team's query batch (table1, queries) is stopped after it

Runner = Callable[[argparse.Namespace], List[Dict[str, Any]]]


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def run_table1(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import context, table1
    families = table1.FAMILIES
    if args.family:
        wanted = set(args.family)
        families = tuple(f for f in families if f"{f[0]}:{f[1]}" in wanted)
        if not families:
            known = ", ".join(f"{g}:{r}" for g, r in table1.FAMILIES)
            raise CommandError(f"--family {' '.join(args.family)}: no such family; use {known}")
    toys = ("--toys " + str(args.toys) if args.toys else "harder rows (--hard)" if args.hard
            else "default")
    print("table1: " + context.describe({"jobs": args.jobs, "toys": toys, "cap": f"{args.cap:g} s",
                                         "solver": " ".join(_solver_options())}), flush=True)
    records = table1.run_table1(families, jobs=args.jobs, log=_log, toys=args.toys,
                                hard=args.hard, cap_s=args.cap)
    print("Table I (T_query per team, this machine vs the seed's 16-core server)")
    print(table1.format_table(records))
    print(f"table1: load average {context.load_average()} after the run")
    if args.json:      # the chart goes next to the JSON
        png = os.path.splitext(args.json)[0] + (".png" if args.kind == "table1" else "-table1.png")
        table1.draw_table1(records, png)
        _log(f"table1: chart written to {png}")
    return records


def _solver_options() -> List[str]:
    from factory_planning.solver import DEFAULT_OPTIONS
    return list(DEFAULT_OPTIONS)


def run_queries(args: argparse.Namespace) -> List[Dict[str, Any]]:
    """table1's batch (minimum makespan, earliest lends, latest borrows) for one team."""
    from factory_planning.bench import context, table1
    scenario, team = args.bench_scenario, args.bench_team
    print("queries: " + context.describe({"scenario": scenario.source, "team": team,
                                          "jobs": args.jobs, "cap": f"{args.cap:g} s",
                                          "solver": " ".join(_solver_options())}), flush=True)
    state = table1.run_capped(scenario, team, args.jobs, args.cap)
    record = table1.team_record(scenario, team, state, args.jobs, args.cap)
    print(f"Query batch of {team} ({scenario.source})")
    print(table1.format_table([record]))
    for task, value in record["answers"].items():
        print(f"  {task}: {value}")
    return [record]


def run_table2(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import table2
    png = None
    if args.json:      # the chart goes next to the JSON
        png = os.path.splitext(args.json)[0] + (".png" if args.kind == "table2" else "-table2.png")
    return table2.run_table2(png_path=png, progress=sys.stderr)


def run_scale(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import context, scale
    print("scale: " + context.describe({"jobs": args.jobs, "optimize": args.optimize or
                                        "each team's own", "cost cap": f"{args.timeout:g} s",
                                        "solver": " ".join(_solver_options())}), flush=True)
    records = scale.run_scale(jobs=args.jobs, optimize=args.optimize, log=_log,
                              timeout_s=args.timeout)
    print("Scale (16 teams x 9 robots of 4 types, whole pipeline)")
    for record in records:
        print(scale.format_record(record))
    if args.json:      # the chart goes next to the JSON
        png = os.path.splitext(args.json)[0] + (".png" if args.kind == "scale" else "-scale.png")
        # the product's targets (docs/benchmarks.md): 30 s makespan only, 60 s with own costs
        scale.draw_scale(records, png, target_s=30.0 if args.optimize == "makespan" else 60.0)
        _log(f"scale: chart written to {png}")
    return records


def run_hybrid(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import hybrid
    from factory_planning.bench import table1
    families = table1.FAMILIES
    if args.family:
        families = tuple(f for f in families if f"{f[0]}:{f[1]}" in set(args.family))
        if not families:
            known = ", ".join(f"{g}:{r}" for g, r in table1.FAMILIES)
            raise CommandError(f"--family {' '.join(args.family)}: no such family; use {known}")
    records = hybrid.run_hybrid(families, log=_log)
    print("Hybrid reasoning (min makespan + plan per method; docs/hybrid.md)")
    print(hybrid.format_table(records))
    return records


RUNNERS: Dict[str, Runner] = {
    "hybrid": run_hybrid,
    "queries": run_queries,
    "scale": run_scale,
    "table1": run_table1,
    "table2": run_table2,
}

OPTION_ADDERS: List[Callable[[argparse.ArgumentParser], None]] = []


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (DESIGN §8)")
    parser.add_argument("kind", choices=sorted(RUNNERS) + ["all"], help="benchmark to run")
    parser.add_argument("target", nargs="*", metavar="SCENARIO TEAM",
                        help="queries only: the scenario file and the team whose batch to run")
    parser.add_argument("--json", metavar="FILE", help="write the records as JSON")
    parser.add_argument("--jobs", type=arguments.jobs, default=1,
                        help="solver processes per team")
    parser.add_argument("--family", nargs="*", metavar="GRID:ROBOTS",
                        help="table1 and hybrid only: run these families (e.g. 8x3:9)")
    parser.add_argument("--optimize", choices=("makespan", "actions", "early", "fuel", "time"),
                        help="scale only: secondary cost of every team's local plan "
                             "(default: each team's own)")
    parser.add_argument("--toys", type=arguments.bounded_int(1, limits.MAX_TOYS_PER_TEAM,
                                                             "a number of toys"),
                        help="table1 only: this many toys in every family")
    parser.add_argument("--hard", action="store_true",
                        help="table1 only: the harder rows (more toys, optima near k)")
    parser.add_argument("--cap", type=arguments.timeout_s, default=DEFAULT_BATCH_CAP_S,
                        metavar="S", help="table1 and queries: stop a team's batch after S "
                        f"seconds and report it as capped (default {DEFAULT_BATCH_CAP_S:g})")
    parser.add_argument("--answers-from", metavar="FILE",
                        help="table1 and queries: compare the optimum and every answer with "
                             "an earlier run's --json FILE (exit 1 on a difference)")
    parser.add_argument("--timeout", type=arguments.cost_cap_s, default=60.0, metavar="S",
                        help="scale only: cap on each local plan's cost optimisation "
                             "(default 60; 0: the first plan)")
    for add in OPTION_ADDERS:
        add(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.jobs < 1:
        raise CommandError(f"--jobs {args.jobs}: use at least 1")
    if args.kind == "queries":
        if len(args.target) != 2:
            raise CommandError(f"bench queries: {len(args.target)} argument(s) after queries; "
                               "give SCENARIO TEAM, e.g. bench queries factory.yaml team1")
        args.bench_scenario = load_scenario(args.target[0])
        if args.target[1] not in args.bench_scenario.team_names:
            raise CommandError(f"{args.bench_scenario.source}: no team "
                               f"{describe(args.target[1])}; the scenario has "
                               f"{', '.join(args.bench_scenario.team_names)}")
        args.bench_team = args.target[1]
    elif args.target:
        raise CommandError(f"bench {args.kind}: unexpected argument(s) "
                           f"{describe(' '.join(args.target))}; only `bench queries` takes "
                           "SCENARIO TEAM")
    if (args.toys or args.hard) and args.kind not in ("table1", "all"):
        raise CommandError(f"--toys/--hard: only for bench table1, not {args.kind}")
    if args.toys and args.hard:
        raise CommandError("--toys and --hard: give one of them")
    reference = _reference_records(args)
    kinds = ([k for k in sorted(RUNNERS) if k != "queries"] if args.kind == "all"
             else [args.kind])
    results = {kind: RUNNERS[kind](args) for kind in kinds}
    if args.json:
        document: Any = results if args.kind == "all" else results[args.kind]
        with open(args.json, "w", encoding="utf-8") as stream:
            json.dump(document, stream, indent=2)
            stream.write("\n")
        _log(f"bench: records written to {args.json}")
    if reference is not None:
        return _compare_answers(results[args.kind], reference, args.answers_from)
    return 0


def _reference_records(args: argparse.Namespace) -> Any:
    """The records of --answers-from FILE (table1 / queries JSON), read before the run."""
    if args.answers_from is None:
        return None
    if args.kind not in ("table1", "queries"):
        raise CommandError(f"--answers-from: only for bench table1 and queries, not {args.kind}")
    try:
        with open(args.answers_from, encoding="utf-8") as stream:
            records = json.load(stream)
    except (OSError, ValueError) as err:
        raise CommandError(f"--answers-from {args.answers_from}: cannot read it as JSON "
                           f"({str(err).splitlines()[0]}); give the --json FILE of an earlier "
                           "bench table1 or queries run") from None
    if not isinstance(records, list):
        raise CommandError(f"--answers-from {args.answers_from}: not a list of records; give "
                           "the --json FILE of an earlier bench table1 or queries run")
    return records


def _compare_answers(records: List[Dict[str, Any]], reference: List[Any], source: str) -> int:
    from factory_planning.bench import table1
    compared, differences = table1.answer_differences(records, reference)
    for line in differences:
        print(f"answers: {line}")
    if differences:
        print(f"answers: {len(differences)} difference(s) from {source} "
              f"({compared} batch(es) compared)")
        return 1
    print(f"answers: identical to {source} ({compared} batch(es) compared)")
    return 0
