"""Benchmark `table2`: T_coord, the time to solve FINDCOLLABORATION_n (seed Table II).

Cells: 2/4/8/16 teams x m̄ = 2/4 x n = 1, 2, 4 robot types; n = 2 and n = 4 are also pooled
into the seed's "n > 1" column. Each cell solves 4·m̄·n generated instances (the seed asks for at
least m̄·n) with fixed seeds. T_coord is the CPU time of one `collaboration.solve` call:
translation, grounding and solving.

Two instance families: "generated" (bench.generators.generate_instance, shaped like real query
answers) and "tight" (bench.generators.generate_tight_instance: time never binds and total supply
equals total demand, so only the split among types decides; the hard core of the problem).

Past the seed's 16 teams: 64, 256 and 1024 teams with m̄ = 4 and n = 4 (`LARGE_TEAMS`), m̄·n =
16 instances per cell (the seed's minimum), each generated and solved in a child process of its
own that reports its CPU seconds and its peak resident memory (instance included); every answer
is checked against Definition 1 by `collaboration_check` (the "verified" column).

    python -m factory_planning.bench.table2 [--json FILE] [--png FILE]
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import resource
import statistics
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, TextIO, Tuple

from factory_planning.bench import context
from factory_planning.bench.generators import generate_instance, generate_tight_instance
from factory_planning.collaboration import solve
from factory_planning.collaboration_check import check_collaboration

TEAMS = (2, 4, 8, 16)
MAX_ROBOTS = (2, 4)
TYPES = (1, 2, 4)
INSTANCES_PER_MN = 4          # instances per cell = 4·m̄·n
FAMILIES = {"generated": generate_instance, "tight": generate_tight_instance}
LARGE_TEAMS = (64, 256, 1024)  # with m̄ = 4 and n = 4 only, m̄·n instances per cell
LARGE_MAX_ROBOTS = 4
LARGE_TYPES = 4

# Seed Table II, CPU seconds on a 16-core server: (teams, m̄) -> (n = 1, n > 1).
# 0.0 stands for the seed's "< 1e-6".
SEED_TABLE2: Dict[Tuple[int, int], Tuple[float, float]] = {
    (2, 2): (0.0, 0.0), (2, 4): (0.0, 0.005),
    (4, 2): (0.0, 0.014), (4, 4): (0.023, 0.245),
    (8, 2): (0.005, 0.061), (8, 4): (2.92, 3.61),
    (16, 2): (0.080, 0.432), (16, 4): (6.63, 14.9),
}


def instance_seed(teams: int, max_robots: int, types: int, k: int) -> int:
    """Fixed, distinct seed per instance, so a cell can be rerun alone."""
    return teams * 100_000 + max_robots * 10_000 + types * 1_000 + k


def run_cell(teams: int, max_robots: int, types: int, instances: int,
             family: str = "generated") -> Dict[str, Any]:
    cpu: List[float] = []
    wall: List[float] = []
    found = 0
    for k in range(instances):
        inst = FAMILIES[family](teams, types, max_robots,
                                instance_seed(teams, max_robots, types, k))
        start = time.process_time()
        result = solve(inst)
        cpu.append(time.process_time() - start)
        wall.append(result.seconds)
        found += result.exists
    return _record(family, teams, max_robots, str(types), cpu, wall, found)


def _large_instance(family: str, teams: int, k: int, connection: Any) -> None:
    """Child process: generate and solve one instance, send back what it measured."""
    inst = FAMILIES[family](teams, LARGE_TYPES, LARGE_MAX_ROBOTS,
                            instance_seed(teams, LARGE_MAX_ROBOTS, LARGE_TYPES, k))
    start = time.process_time()
    result = solve(inst)
    cpu = time.process_time() - start
    verified = not result.exists or check_collaboration(inst, result.f) == []
    connection.send((cpu, result.seconds, result.exists, verified, result.rounds, result.cuts,
                     resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024))
    connection.close()


def run_large_cell(teams: int, family: str = "generated",
                   instances: int = LARGE_MAX_ROBOTS * LARGE_TYPES) -> Dict[str, Any]:
    cpu: List[float] = []
    wall: List[float] = []
    found = rounds = cuts = 0
    rss: List[float] = []
    verified = True
    fork = multiprocessing.get_context("fork")
    for k in range(instances):
        parent, child = fork.Pipe(duplex=False)
        process = fork.Process(target=_large_instance, args=(family, teams, k, child))
        process.start()
        child.close()
        c, w, exists, ok, r, n_cuts, peak = parent.recv()
        process.join()
        cpu.append(c)
        wall.append(w)
        found += exists
        verified = verified and ok
        rounds = max(rounds, r)
        cuts += n_cuts
        rss.append(peak)
    record = _record(family, teams, LARGE_MAX_ROBOTS, str(LARGE_TYPES), cpu, wall, found)
    record.update(peak_rss_mb=round(max(rss), 1), max_rounds=rounds, hall_cuts=cuts,
                  verified=verified)
    return record


def _record(family: str, teams: int, max_robots: int, n: str, cpu: Sequence[float],
            wall: Sequence[float], found: int) -> Dict[str, Any]:
    seed = SEED_TABLE2.get((teams, max_robots))
    seed_s = None if seed is None or n not in ("1", ">1") else seed[0 if n == "1" else 1]
    return {"family": family, "teams": teams, "max_robots": max_robots, "n": n,
            "instances": len(cpu),
            "collaborations": found,
            "mean_s": statistics.fmean(cpu), "max_s": max(cpu),
            "mean_wall_s": statistics.fmean(wall), "max_wall_s": max(wall),
            "seed_mean_s": seed_s}


def run_table2(json_path: Optional[str] = None, progress: TextIO = sys.stderr,
               png_path: Optional[str] = None, teams: Sequence[int] = TEAMS,
               max_robots: Sequence[int] = MAX_ROBOTS,
               families: Sequence[str] = tuple(FAMILIES),
               large_teams: Sequence[int] = LARGE_TEAMS,
               large_instances: int = LARGE_MAX_ROBOTS * LARGE_TYPES) -> List[Dict[str, Any]]:
    """Run every cell, print the tables to stdout, write JSON (and the PNG chart) if asked.

    Returns one record per cell: n is "1", "2", "4", or ">1" (n = 2 and 4 pooled); the large
    cells (n = 4, m̄ = 4) also carry peak_rss_mb, max_rounds, hall_cuts and verified.
    """
    load_before = context.load_average()
    print("table2: " + context.describe({"instances per cell": f"{INSTANCES_PER_MN}·m̄·n "
                                         f"(large cells m̄·n)", "T_coord": "CPU s of solve"}),
          flush=True)
    records: List[Dict[str, Any]] = []
    for family in families:
        for t in teams:
            for mb in max_robots:
                pooled: List[Dict[str, Any]] = []
                for n in TYPES:
                    count = INSTANCES_PER_MN * mb * n
                    rec = run_cell(t, mb, n, count, family)
                    records.append(rec)
                    if n > 1:
                        pooled.append(rec)
                    print(f"table2 {family}: teams {t:2d}, m̄ {mb}, n {n}: {count} instances, "
                          f"mean {rec['mean_s']:.4f} s, max {rec['max_s']:.4f} s, "
                          f"{rec['collaborations']} with a collaboration", file=progress,
                          flush=True)
                records.append(_pool(family, t, mb, pooled))
        for t in large_teams:
            rec = run_large_cell(t, family, large_instances)
            records.append(rec)
            print(f"table2 {family}: teams {t:4d}, m̄ {LARGE_MAX_ROBOTS}, n {LARGE_TYPES}: "
                  f"{rec['instances']} instances, mean {rec['mean_s']:.4f} s, max "
                  f"{rec['max_s']:.4f} s, peak {rec['peak_rss_mb']:.0f} MB, "
                  f"{rec['collaborations']} with a collaboration"
                  f"{'' if rec['verified'] else ', SOME FAIL THE CHECK'}", file=progress,
                  flush=True)
    for family in families:
        seed_cells = [r for r in records if r["family"] == family and "peak_rss_mb" not in r]
        if seed_cells:
            print(f"\nT_coord [CPU s], {family} instances\n")
            print(format_table(seed_cells))
        large = [r for r in records if r["family"] == family and "peak_rss_mb" in r]
        if large:
            print(f"\nPast the seed: m̄ = {LARGE_MAX_ROBOTS}, n = {LARGE_TYPES}, {family} "
                  "instances\n")
            print(format_large_table(large))
    print(f"\ntable2: load average {load_before} before, {context.load_average()} after")
    if json_path:
        with open(json_path, "w", encoding="utf-8") as stream:
            json.dump({"benchmark": "table2", "machine": context.machine(),
                       "load_before": load_before, "load_after": context.load_average(),
                       "cells": records}, stream, indent=1)
        print(f"table2: wrote {json_path}", file=progress)
        png_path = png_path or os.path.splitext(json_path)[0] + ".png"
    if png_path:
        plot(records, png_path)
        print(f"table2: wrote {png_path}", file=progress)
    return records


def _pool(family: str, teams: int, max_robots: int,
          cells: List[Dict[str, Any]]) -> Dict[str, Any]:
    """The seed's n > 1 column: n = 2 and n = 4 instances together."""
    total = sum(c["instances"] for c in cells)
    mean = sum(c["mean_s"] * c["instances"] for c in cells) / total
    mean_wall = sum(c["mean_wall_s"] * c["instances"] for c in cells) / total
    rec = _record(family, teams, max_robots, ">1", [0.0], [0.0], 0)
    rec.update(instances=total, collaborations=sum(c["collaborations"] for c in cells),
               mean_s=mean, max_s=max(c["max_s"] for c in cells), mean_wall_s=mean_wall,
               max_wall_s=max(c["max_wall_s"] for c in cells))
    return rec


def _seed_text(value: Optional[float]) -> str:
    if value is None:
        return ""
    return "< 1e-6" if value == 0.0 else f"{value:g}"


def format_table(records: List[Dict[str, Any]]) -> str:
    """Markdown: per (teams, m̄), mean / max CPU seconds for n = 1, 2, 4, > 1, and the seed's."""
    by_key = {(r["teams"], r["max_robots"], r["n"]): r for r in records}
    lines = ["| teams | m̄ | n = 1 mean / max | n = 2 mean / max | n = 4 mean / max "
             "| n > 1 mean / max | seed n = 1 | seed n > 1 | with collaboration |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for t, mb in sorted({(r["teams"], r["max_robots"]) for r in records}):
        cells = [by_key.get((t, mb, n)) for n in ("1", "2", "4", ">1")]
        shown = [f"{c['mean_s']:.4f} / {c['max_s']:.4f}" if c else "" for c in cells]
        seed = SEED_TABLE2.get((t, mb), (None, None))
        sat = " + ".join(f"{c['collaborations']}/{c['instances']}" for c in cells[:3] if c)
        lines.append(f"| {t} | {mb} | " + " | ".join(shown) +
                     f" | {_seed_text(seed[0])} | {_seed_text(seed[1])} | {sat} |")
    return "\n".join(lines)


def format_large_table(records: List[Dict[str, Any]]) -> str:
    """Markdown: per team count, mean / max CPU seconds, peak memory, Hall cuts, answers."""
    lines = ["| teams | instances | mean / max CPU s | mean / max wall s | peak MB | max rounds "
             "| Hall cuts | with collaboration | verified |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|:---|"]
    for r in sorted(records, key=lambda r: r["teams"]):
        lines.append(f"| {r['teams']} | {r['instances']} | {r['mean_s']:.3f} / {r['max_s']:.3f} "
                     f"| {r['mean_wall_s']:.3f} / {r['max_wall_s']:.3f} | {r['peak_rss_mb']:.0f} "
                     f"| {r['max_rounds']} | {r['hall_cuts']} | {r['collaborations']}/"
                     f"{r['instances']} | {'yes' if r['verified'] else 'NO'} |")
    return "\n".join(lines)


def plot(records: List[Dict[str, Any]], png_path: str) -> None:
    """Mean T_coord against teams, ours (solid) and the seed's (dashed), one panel per m̄.

    Generated instances are drawn in full; tight ones as their n > 1 mean (green)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    floor = 1e-6        # the seed's "< 1e-6" and zero times are drawn here on the log axis
    panels = sorted({r["max_robots"] for r in records})
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    for ax, mb in zip(axes[0], panels):
        for n, colour in (("1", "tab:blue"), (">1", "tab:red")):
            mine = sorted((r["teams"], r["mean_s"], r["max_s"]) for r in records
                          if r["max_robots"] == mb and r["n"] == n
                          and r["family"] == "generated" and "peak_rss_mb" not in r)
            if not mine:
                continue
            xs = [m[0] for m in mine]
            ax.plot(xs, [max(m[1], floor) for m in mine], "o-", color=colour,
                    label=f"this machine, n {'= 1' if n == '1' else '> 1'} (mean)")
            ax.plot(xs, [max(m[2], floor) for m in mine], "v:", color=colour, alpha=0.6,
                    label=f"this machine, n {'= 1' if n == '1' else '> 1'} (max)")
            seed = [(t, SEED_TABLE2[(t, mb)][0 if n == "1" else 1]) for t in xs
                    if (t, mb) in SEED_TABLE2]
            ax.plot([s[0] for s in seed], [max(s[1], floor) for s in seed], "s--",
                    color=colour, alpha=0.5, label=f"seed, n {'= 1' if n == '1' else '> 1'}")
        tight = sorted((r["teams"], r["mean_s"]) for r in records
                       if r["max_robots"] == mb and r["n"] == ">1" and r["family"] == "tight")
        if tight:
            ax.plot([t[0] for t in tight], [max(t[1], floor) for t in tight], "D-",
                    color="tab:green", label="this machine, tight, n > 1 (mean)")
        large = sorted((r["teams"], r["mean_s"], r["max_s"]) for r in records
                       if r["max_robots"] == mb and "peak_rss_mb" in r
                       and r["family"] == "generated")
        if large:
            ax.plot([r[0] for r in large], [max(r[1], floor) for r in large], "o-",
                    color="tab:purple", label="this machine, n = 4, past the seed (mean)")
            ax.plot([r[0] for r in large], [max(r[2], floor) for r in large], "v:",
                    color="tab:purple", alpha=0.6, label="this machine, n = 4 (max)")
        ticks = sorted({r["teams"] for r in records})
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(ticks)
        ax.set_xticklabels([str(t) for t in ticks])
        ax.set_xlabel("teams")
        ax.set_ylabel("T_coord [s, CPU]")
        ax.set_title(f"FINDCOLLABORATION_n, m̄ = {mb}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)
    plt.close(fig)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write one record per cell to this file")
    parser.add_argument("--png", help="chart path (default: next to --json)")
    parser.add_argument("--no-large", action="store_true",
                        help="only the seed's cells (2-16 teams), not 64/256/1024")
    args = parser.parse_args(argv)
    run_table2(args.json, png_path=args.png, large_teams=() if args.no_large else LARGE_TEAMS)
    return 0


if __name__ == "__main__":
    sys.exit(main())
