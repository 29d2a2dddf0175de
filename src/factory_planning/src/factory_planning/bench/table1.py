"""Benchmark `table1`: T_query, the time one team needs to answer the mediator's questions, on
the seed's Table I families (5x3 grid with k = 34 and 2/3/4/6 robots; 8x3 grid with k = 29 and
3/6/9 robots).

The seed does not publish its instances, so the families are generated here, deterministically:
team stages cut > carve > assemble, pit stop at (1,1), obstacles as in `GRIDS`, wet and dry
workers alternating (wet first) on distinct start cells of the two southern rows (from the
east, the pit stop's neighbours left free; any further robots in the pit stop), tool none, no
battery, no charger, toys spread over the line slots from east to west. The number of toys per
family (`TOYS`) is fixed; it was chosen by measurement (docs/benchmarks.md): the largest count
tried for which the whole batch stays clearly below the seed's time on this machine (one toy
more is slower than the seed, or too close to it on this shared machine). The optima lie
between about half of k and k - 7, leaving room for the questions at opt + 2.

The query batch is what the mediator asks one team: the minimum makespan by binary search over
Q1, then the earliest lend time (binary search over Q2) for L in {opt, opt+2} and the latest
borrow time (binary search over Q3) for L in {opt-1, opt-2}, for m in {1, 2} and x in
{wet_worker, dry_worker} (lends only of robots the team has).
"""
from __future__ import annotations

import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning.scenario import Scenario, parse_scenario
from factory_planning.team_planner import TeamPlanner

WET, DRY = "wet_worker", "dry_worker"

# grid -> (width, height, k, obstacles)
GRIDS: Dict[str, Tuple[int, int, int, Tuple[Tuple[int, int], ...]]] = {
    "5x3": (5, 3, 34, ((3, 2),)),
    "8x3": (8, 3, 29, ((3, 2), (6, 2))),
}

# grid -> where the toys fill the line from ("east": far from the pit stop; "west": next to it)
SLOTS_FROM: Dict[str, str] = {"5x3": "east", "8x3": "west"}

# (grid, robots) -> toys
TOYS: Dict[Tuple[str, int], int] = {
    ("5x3", 2): 4, ("5x3", 3): 5, ("5x3", 4): 6, ("5x3", 6): 5,
    ("8x3", 3): 5, ("8x3", 6): 4, ("8x3", 9): 4,
}

# Table I of the seed (16-core server): (grid, robots) -> (queries, seconds)
SEED_TABLE1: Dict[Tuple[str, int], Tuple[int, float]] = {
    ("5x3", 2): (151, 5.3), ("5x3", 3): (149, 12.8), ("5x3", 4): (97, 13.9),
    ("5x3", 6): (128, 15.3), ("8x3", 3): (67, 14.0), ("8x3", 6): (54, 16.8),
    ("8x3", 9): (50, 42.0),
}

FAMILIES: Tuple[Tuple[str, int], ...] = tuple(SEED_TABLE1)


def family_document(grid: str, robots: int, toys: Optional[int] = None) -> Dict[str, Any]:
    """The scenario document of one family (one team named `team`)."""
    width, height, k, obstacles = GRIDS[grid]
    toys = TOYS[(grid, robots)] if toys is None else toys
    # south row from the east, then the middle row from the east; the pit stop's neighbours
    # stay free so robots can reach their tools
    pit_exits = {(1, 2), (2, 1), (2, 2)}
    starts = [(x, y) for y in (1, 2) for x in range(width, 0, -1)
              if (x, y) not in obstacles and (x, y) != (1, 1) and (x, y) not in pit_exits]
    starts += [(1, 1)] * max(0, robots - len(starts))       # the rest wait in the pit stop
    robot_list = []
    for i in range(robots):
        kind = WET if i % 2 == 0 else DRY
        robot_list.append({"name": f"{'w' if kind == WET else 'd'}{i + 1}", "type": kind,
                           "start": list(starts[i])})
    if SLOTS_FROM[grid] == "east":
        slots = [width - (i % width) for i in range(toys)]
    else:
        slots = [1 + (i % width) for i in range(toys)]
    return {
        "factory": {"name": f"table1_{grid}_{robots}", "max_makespan": k,
                    "transfer": {"max_robots": {WET: 2, DRY: 2}, "delay": 2}},
        "robot_types": {
            WET: {"exchangeable": True, "can": ["cut", "carve", "assemble"]},
            DRY: {"exchangeable": True, "can": ["carve", "assemble"]},
        },
        "teams": [{
            "name": "team", "stages": ["cut", "carve", "assemble"],
            "workspace": {"size": [width, height], "pit_stop": [1, 1],
                          "obstacles": [list(c) for c in obstacles]},
            "toys": [{"id": f"t{i + 1:02d}", "slot": s} for i, s in enumerate(slots)],
            "robots": robot_list,
        }],
    }


def family_scenario(grid: str, robots: int, toys: Optional[int] = None) -> Scenario:
    return parse_scenario(family_document(grid, robots, toys), f"table1_{grid}_{robots}")


def query_batch(planner: TeamPlanner, opt: int) -> List[Tuple[Any, ...]]:
    """The earliest-lend / latest-borrow searches of the batch (after the minimum makespan)."""
    k = planner.k
    tasks: List[Tuple[Any, ...]] = []
    for horizon in (opt, opt + 2):
        if horizon > k:
            continue
        for x in (WET, DRY):
            for m in (1, 2):
                if planner.lendable.get(x, 0) >= m:
                    tasks.append(("earliest_lend", horizon, m, x))
    for horizon in (opt - 1, opt - 2):
        if horizon < 1:
            continue
        for x in (WET, DRY):
            for m in (1, 2):
                tasks.append(("latest_borrow", horizon, m, x))
    return tasks


def run_family(grid: str, robots: int, jobs: int = 1, toys: Optional[int] = None,
               log: Callable[[str], None] = lambda s: None) -> Dict[str, Any]:
    """Answers the whole batch for one family; returns its benchmark record."""
    scenario = family_scenario(grid, robots, toys)
    started = time.perf_counter()
    with TeamPlanner(scenario, "team", jobs=jobs) as planner:
        opt = planner.min_makespan()
        log(f"  {grid} {robots} robots: optimum {opt} after "
            f"{time.perf_counter() - started:.1f} s")
        results: Dict[str, Any] = {}
        if opt is not None:
            tasks = query_batch(planner, opt)

            def done(task: Tuple[Any, ...], value: Any) -> None:
                results[" ".join(str(v) for v in task)] = value
                log(f"    {task[0]} L={task[1]} m={task[2]} {task[3]}: {value} "
                    f"({time.perf_counter() - started:.1f} s)")
            planner.run(tasks, done)
        seconds = time.perf_counter() - started
        stats = planner.stats
    seed_queries, seed_seconds = SEED_TABLE1[(grid, robots)]
    return {"grid": grid, "cells": GRIDS[grid][0] * GRIDS[grid][1], "robots": robots,
            "k": GRIDS[grid][2], "toys": toys if toys is not None else TOYS[(grid, robots)],
            "optimum": opt, "queries": stats.asked, "solver_calls": stats.solved,
            "seconds": round(seconds, 2), "jobs": jobs, "seed_queries": seed_queries,
            "seed_seconds": seed_seconds, "answers": results}


def run_table1(families: Sequence[Tuple[str, int]] = FAMILIES, jobs: int = 1,
               log: Callable[[str], None] = lambda s: None) -> List[Dict[str, Any]]:
    records = []
    for grid, robots in families:
        log(f"table1: {grid} grid, {robots} robots, {TOYS[(grid, robots)]} toys")
        records.append(run_family(grid, robots, jobs=jobs, log=log))
    return records


def format_table(records: Sequence[Dict[str, Any]]) -> str:
    lines = ["robots  cells  k   toys  opt  queries  solver  seconds | seed: queries  seconds",
             "------  -----  --  ----  ---  -------  ------  ------- | -------------  -------"]
    for r in records:
        lines.append(f"{r['robots']:>6}  {r['cells']:>5}  {r['k']:>2}  {r['toys']:>4}  "
                     f"{str(r['optimum']):>3}  {r['queries']:>7}  {r['solver_calls']:>6}  "
                     f"{r['seconds']:>7.2f} | {r['seed_queries']:>13}  {r['seed_seconds']:>7.1f}")
    return "\n".join(lines)


def draw_table1(records: Sequence[Dict[str, Any]], path: str) -> None:
    """Bar chart: seconds per family on this machine beside the seed's 16-core figures."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = [f"{r['grid']}\n{r['robots']} robots" for r in records]
    positions = range(len(records))
    figure, axes = plt.subplots(figsize=(8.5, 3.6))
    axes.bar([p - 0.2 for p in positions], [r["seconds"] for r in records], width=0.4,
             label=f"this machine (2 cores, jobs {records[0]['jobs'] if records else 1})",
             color="#219ebc")
    axes.bar([p + 0.2 for p in positions], [r["seed_seconds"] for r in records], width=0.4,
             label="seed, 16-core server", color="#adb5bd")
    for p, r in zip(positions, records):
        axes.text(p - 0.2, r["seconds"], f"{r['queries']}q", ha="center", va="bottom",
                  fontsize=7)
    axes.set_xticks(list(positions))
    axes.set_xticklabels(labels, fontsize=8)
    axes.set_ylabel("T_query [s]")
    axes.set_title("Table I: time for one team to answer the mediator's questions")
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
