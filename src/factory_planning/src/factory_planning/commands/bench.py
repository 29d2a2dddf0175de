"""`cogfactory bench KIND [--json FILE] [--jobs N]`: benchmarks (DESIGN §8).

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

from factory_planning.cli import CommandError
from factory_planning.commands import arguments

Runner = Callable[[argparse.Namespace], List[Dict[str, Any]]]


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def run_table1(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import table1
    families = table1.FAMILIES
    if args.family:
        wanted = set(args.family)
        families = tuple(f for f in families if f"{f[0]}:{f[1]}" in wanted)
        if not families:
            known = ", ".join(f"{g}:{r}" for g, r in table1.FAMILIES)
            raise CommandError(f"--family {' '.join(args.family)}: no such family; use {known}")
    records = table1.run_table1(families, jobs=args.jobs, log=_log)
    print("Table I (T_query per team, this machine vs the seed's 16-core server)")
    print(table1.format_table(records))
    if args.json:      # the chart goes next to the JSON
        png = os.path.splitext(args.json)[0] + (".png" if args.kind == "table1" else "-table1.png")
        table1.draw_table1(records, png)
        _log(f"table1: chart written to {png}")
    return records


def run_table2(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import table2
    png = None
    if args.json:      # the chart goes next to the JSON
        png = os.path.splitext(args.json)[0] + (".png" if args.kind == "table2" else "-table2.png")
    return table2.run_table2(png_path=png, progress=sys.stderr)


def run_scale(args: argparse.Namespace) -> List[Dict[str, Any]]:
    from factory_planning.bench import scale
    records = scale.run_scale(jobs=args.jobs, optimize=args.optimize, log=_log)
    print("Scale (16 teams x 9 robots of 4 types, whole pipeline)")
    for record in records:
        print(scale.format_record(record))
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
    "scale": run_scale,
    "table1": run_table1,
    "table2": run_table2,
}

OPTION_ADDERS: List[Callable[[argparse.ArgumentParser], None]] = []


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (DESIGN §8)")
    parser.add_argument("kind", choices=sorted(RUNNERS) + ["all"], help="benchmark to run")
    parser.add_argument("--json", metavar="FILE", help="write the records as JSON")
    parser.add_argument("--jobs", type=arguments.jobs, default=1,
                        help="solver processes per team")
    parser.add_argument("--family", nargs="*", metavar="GRID:ROBOTS",
                        help="table1 and hybrid only: run these families (e.g. 8x3:9)")
    parser.add_argument("--optimize", choices=("makespan", "actions", "early", "fuel", "time"),
                        help="scale only: secondary cost of every team's local plan "
                             "(default: each team's own)")
    for add in OPTION_ADDERS:
        add(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.jobs < 1:
        raise CommandError(f"--jobs {args.jobs}: use at least 1")
    kinds = sorted(RUNNERS) if args.kind == "all" else [args.kind]
    results = {kind: RUNNERS[kind](args) for kind in kinds}
    if args.json:
        document: Any = results if args.kind == "all" else results[args.kind]
        with open(args.json, "w", encoding="utf-8") as stream:
            json.dump(document, stream, indent=2)
            stream.write("\n")
        _log(f"bench: records written to {args.json}")
    return 0
