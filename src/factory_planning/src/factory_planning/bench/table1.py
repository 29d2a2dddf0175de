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

import multiprocessing
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning.bench import context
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

# (grid, robots) -> toys of the harder rows (`bench table1 --hard`): the toy counts of the
# calibration experiment of the planner notes, optima 5 to 12 steps below k, where the
# boundary questions get hard (docs/benchmarks.md)
HARD_TOYS: Dict[Tuple[str, int], int] = {
    ("5x3", 2): 5, ("5x3", 3): 14, ("5x3", 4): 10, ("5x3", 6): 10,
    ("8x3", 3): 8, ("8x3", 6): 11, ("8x3", 9): 8,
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
    """The earliest-lend / latest-borrow searches of the batch (after the minimum makespan):
    for every exchangeable type x with a transfer bound m̄_x and m in 1..m̄_x, the earliest lend
    for L in {opt, opt + 2} (only of robots the team has) and the latest borrow for L in
    {opt - 1, opt - 2}. On the Table I families (wet and dry workers, m̄ = 2) that is m in
    {1, 2} and x in {wet_worker, dry_worker}."""
    k = planner.k
    types = [(x, m) for x, bound in planner.max_borrow.items() for m in range(1, bound + 1)]
    tasks: List[Tuple[Any, ...]] = []
    for horizon in (opt, opt + 2):
        if horizon > k:
            continue
        tasks += [("earliest_lend", horizon, m, x) for x, m in types
                  if planner.lendable.get(x, 0) >= m]
    for horizon in (opt - 1, opt - 2):
        if horizon < 1:
            continue
        tasks += [("latest_borrow", horizon, m, x) for x, m in types]
    return tasks


def run_batch(scenario: Scenario, team: str, jobs: int = 1,
              log: Callable[[str], None] = lambda s: None,
              event: Callable[[Dict[str, Any]], None] = lambda e: None) -> Dict[str, Any]:
    """The mediator's batch for one team of a scenario: its minimum makespan, then
    `query_batch`. Returns the answers and counts; `event` gets the state after every search
    (so a capped run keeps what it found)."""
    started, cpu_started = time.perf_counter(), time.process_time()
    state: Dict[str, Any] = {"optimum": None, "answers": {}, "queries": 0, "solver_calls": 0}

    def update(planner: TeamPlanner) -> None:
        state.update(queries=planner.stats.asked, solver_calls=planner.stats.solved,
                     seconds=round(time.perf_counter() - started, 2),
                     cpu_s=round(time.process_time() - cpu_started, 2))
        event(dict(state))

    with TeamPlanner(scenario, team, jobs=jobs) as planner:
        state["optimum"] = opt = planner.min_makespan()
        update(planner)
        log(f"  {scenario.name} {team}: optimum {opt} after {state['seconds']:.1f} s")
        if opt is not None:
            def done(task: Tuple[Any, ...], value: Any) -> None:
                state["answers"][" ".join(str(v) for v in task)] = value
                update(planner)
                log(f"    {task[0]} L={task[1]} m={task[2]} {task[3]}: {value} "
                    f"({state['seconds']:.1f} s)")
            planner.run(query_batch(planner, opt), done)
        update(planner)
    return state


def _batch_child(scenario: Scenario, team: str, jobs: int, connection: Any) -> None:
    def event(state: Dict[str, Any]) -> None:
        connection.send(("event", state))
    try:
        run_batch(scenario, team, jobs, log=lambda s: print(s, file=sys.stderr, flush=True),
                  event=event)
        connection.send(("done", None))
    except Exception as err:  # noqa: BLE001 - reported to the parent as one line
        connection.send(("error", f"{type(err).__name__}: {err}".splitlines()[0]))
    connection.close()


def run_capped(scenario: Scenario, team: str, jobs: int, cap_s: Optional[float]
               ) -> Dict[str, Any]:
    """`run_batch` in a child process, stopped after `cap_s` seconds (None: no cap). Returns the
    last state, with capped True if the cap stopped it (its answers are then incomplete)."""
    fork = multiprocessing.get_context("fork")
    parent, child = fork.Pipe(duplex=False)
    process = fork.Process(target=_batch_child, args=(scenario, team, jobs, child), daemon=True)
    started = time.perf_counter()
    process.start()
    child.close()
    state: Dict[str, Any] = {"optimum": None, "answers": {}, "queries": 0, "solver_calls": 0,
                             "seconds": 0.0, "cpu_s": 0.0}
    capped = False
    try:
        while True:
            left = None if cap_s is None else cap_s - (time.perf_counter() - started)
            if left is not None and (left <= 0 or not parent.poll(left)):
                capped = True
                break
            try:
                kind, value = parent.recv()
            except EOFError:
                raise RuntimeError(f"{scenario.name} {team}: the batch process ended "
                                   f"(exit code {process.exitcode})") from None
            if kind == "event":
                state = value
            elif kind == "error":
                raise RuntimeError(f"{scenario.name} {team}: {value}")
            else:
                break
    finally:
        if process.is_alive():
            process.terminate()
        process.join()
    if capped:
        state["seconds"] = round(time.perf_counter() - started, 2)
    state["capped"] = capped
    return state


def team_record(scenario: Scenario, team: str, state: Dict[str, Any], jobs: int,
                cap_s: Optional[float]) -> Dict[str, Any]:
    """The benchmark record of one team's batch: Table I's fields for any team."""
    t = scenario.team(team)
    ws = t.workspace
    return {"scenario": scenario.name, "team": team, "grid": f"{ws.width}x{ws.height}",
            "cells": ws.width * ws.height, "robots": len(t.robots),
            "k": scenario.max_makespan, "toys": len(t.toys), "optimum": state["optimum"],
            "queries": state["queries"], "solver_calls": state["solver_calls"],
            "seconds": state["seconds"], "cpu_s": state.get("cpu_s"), "jobs": jobs,
            "capped": state["capped"], "cap_s": cap_s, "seed_queries": None,
            "seed_seconds": None, "answers": state["answers"],
            "load": context.load_average(), "machine": context.machine()}


def run_family(grid: str, robots: int, jobs: int = 1, toys: Optional[int] = None,
               log: Callable[[str], None] = lambda s: None,
               cap_s: Optional[float] = None) -> Dict[str, Any]:
    """Answers the whole batch for one family (in a child process, so that its CPU seconds
    are its own and a cap can stop it); returns its benchmark record."""
    scenario = family_scenario(grid, robots, toys)
    load = context.load_average()
    state = run_capped(scenario, "team", jobs, cap_s)
    record = team_record(scenario, "team", state, jobs, cap_s)
    seed_queries, seed_seconds = SEED_TABLE1[(grid, robots)]
    record.update(grid=grid, k=GRIDS[grid][2], seed_queries=seed_queries,
                  seed_seconds=seed_seconds, load=load)
    return record


def run_table1(families: Sequence[Tuple[str, int]] = FAMILIES, jobs: int = 1,
               log: Callable[[str], None] = lambda s: None, toys: Optional[int] = None,
               hard: bool = False, cap_s: Optional[float] = None) -> List[Dict[str, Any]]:
    """Every family's batch. `toys` sets the toy count of every family, `hard` uses HARD_TOYS
    (optima near k); `cap_s` stops a family after that many seconds (reported as capped)."""
    records = []
    for grid, robots in families:
        count = toys if toys is not None else (HARD_TOYS if hard else TOYS)[(grid, robots)]
        log(f"table1: {grid} grid, {robots} robots, {count} toys")
        records.append(run_family(grid, robots, jobs=jobs, toys=count, log=log, cap_s=cap_s))
    return records


def answer_differences(records: Sequence[Dict[str, Any]],
                       reference: Sequence[Dict[str, Any]]) -> Tuple[int, List[str]]:
    """Compares the optimum and every answer of each batch with the record of the same
    scenario, team and toy count in `reference` (an earlier run's JSON records: a speed change
    must not change an answer). Returns (batches compared, one line per difference); capped
    batches (incomplete) and batches without a reference record are not compared."""
    known = {(r.get("scenario"), r.get("team"), r.get("toys")): r for r in reference
             if isinstance(r, dict) and not r.get("capped")}
    compared, differences = 0, []
    for r in records:
        ref = known.get((r["scenario"], r["team"], r["toys"]))
        if ref is None or r.get("capped"):
            continue
        compared += 1
        name = f"{r['scenario']} {r['team']} ({r['toys']} toys)"
        if ref.get("optimum") != r["optimum"]:
            differences.append(f"{name}: optimum {r['optimum']}, reference {ref.get('optimum')}")
        answers = ref.get("answers") or {}
        for task in sorted(set(answers) | set(r["answers"])):
            if answers.get(task, "missing") != r["answers"].get(task, "missing"):
                differences.append(f"{name}: {task}: {r['answers'].get(task, 'missing')}, "
                                   f"reference {answers.get(task, 'missing')}")
    return compared, differences


def format_table(records: Sequence[Dict[str, Any]]) -> str:
    lines = ["robots  cells  k   toys  opt  queries  solver  seconds  cpu s   load | seed: "
             "queries  seconds",
             "------  -----  --  ----  ---  -------  ------  -------  -----  ----- | "
             "-------------  -------"]
    for r in records:
        seconds = (f"> {r['seconds']:5.1f}" if r.get("capped") else f"{r['seconds']:>7.2f}")
        cpu = f"{r['cpu_s']:>5.1f}" if r.get("cpu_s") is not None else "    -"
        seed = (f"{r['seed_queries']:>13}  {r['seed_seconds']:>7.1f}"
                if r.get("seed_queries") is not None else f"{'-':>13}  {'-':>7}")
        lines.append(f"{r['robots']:>6}  {r['cells']:>5}  {r['k']:>2}  {r['toys']:>4}  "
                     f"{str(r['optimum']):>3}  {r['queries']:>7}  {r['solver_calls']:>6}  "
                     f"{seconds}  {cpu}  {str(r.get('load')):>5} | {seed}")
    if any(r.get("capped") for r in records):
        lines.append("(> s: stopped at the cap; the batch is incomplete)")
    return "\n".join(lines)


def draw_table1(records: Sequence[Dict[str, Any]], path: str) -> None:
    """Bar chart: seconds per family on this machine beside the seed's 16-core figures."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = [f"{r['grid']}\n{r['robots']} robots, {r['toys']} toys" for r in records]
    positions = range(len(records))
    figure, axes = plt.subplots(figsize=(8.5, 3.6))
    axes.bar([p - 0.2 for p in positions], [r["seconds"] for r in records], width=0.4,
             label=f"this machine (2 cores, jobs {records[0]['jobs'] if records else 1})",
             color="#219ebc")
    axes.bar([p + 0.2 for p in positions], [r["seed_seconds"] for r in records], width=0.4,
             label="seed, 16-core server", color="#adb5bd")
    for p, r in zip(positions, records):
        axes.text(p - 0.2, r["seconds"], f"{'> ' if r.get('capped') else ''}{r['queries']}q",
                  ha="center", va="bottom", fontsize=7)
    axes.set_xticks(list(positions))
    axes.set_xticklabels(labels, fontsize=8)
    axes.set_ylabel("T_query [s]")
    axes.set_title("Table I: time for one team to answer the mediator's questions")
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
