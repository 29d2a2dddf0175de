"""Benchmark `hybrid`: PRE / INT / GREPL / REPL (factory_planning.hybrid) on the Table I
families (bench.table1), with footprints that make the geometry matter.

Geometry added to every family: wet workers are wide (radius 0.22 m, a youBot), dry workers thin
(0.15 m, an NXT) on 0.5 m cells, and a shelf 5 cm deep along the south wall in cell (2,1), one
of the pit stop's exits: a wide robot no longer fits into that cell, a thin one does. Concurrent
motions of a wide robot with any other robot collide in patterns the grid rules allow (a
diagonal past a standing robot, entering a cell from the side while its robot leaves it).

Per family and method: the minimum makespan, then the plan for it (no secondary cost), or with
`batch` the whole Table I query batch as well. Recorded: seconds, the checker's questions, memo
hits, replans, and whether the plan passes an independent geometric replay. `grid` is the
baseline without checks (its plans may be geometrically infeasible).
"""
from __future__ import annotations

import time
from typing import Any, Callable, Dict, List, Sequence, Tuple

from factory_planning.bench import table1
from factory_planning.hybrid import HybridError, geometric_violations
from factory_planning.scenario import parse_scenario
from factory_planning.team_planner import PlanningError, TeamPlanner

RADIUS_M = {table1.WET: 0.22, table1.DRY: 0.15}
SHELF = [0.5, 0.0, 1.0, 0.05]          # [m] min_x, min_y, max_x, max_y: in cell (2,1)
MAX_REPLANS = 100
METHODS: Dict[str, Dict[str, str]] = {
    "grid": {"moves": "grid", "collisions": "none"},
    "PRE": {"moves": "pre", "collisions": "grepl"},
    "INT": {"moves": "int", "collisions": "grepl"},
    "GREPL": {"moves": "grepl", "collisions": "grepl"},
    "REPL": {"moves": "repl", "collisions": "repl"},
}


def hybrid_document(grid: str, robots: int, method: str) -> Dict[str, Any]:
    document = table1.family_document(grid, robots)
    for x, radius in RADIUS_M.items():
        document["robot_types"][x]["radius"] = radius
    document["factory"]["name"] = f"hybrid_{grid}_{robots}"
    document["teams"][0]["feasibility"] = {**METHODS[method], "boxes": [list(SHELF)],
                                           "max_replans": MAX_REPLANS}
    return document


def run_one(grid: str, robots: int, method: str, batch: bool = False,
            log: Callable[[str], None] = lambda s: None) -> Dict[str, Any]:
    document = hybrid_document(grid, robots, method)
    scenario = parse_scenario(document, document["factory"]["name"])
    record: Dict[str, Any] = {"grid": grid, "robots": robots, "method": method,
                              "toys": table1.TOYS[(grid, robots)], "batch": batch}
    started = time.perf_counter()
    with TeamPlanner(scenario, "team") as planner:
        try:
            opt = planner.min_makespan()
            plan = planner.plan(optimize="makespan") if opt is not None else None
            if batch and opt is not None:
                planner.run(table1.query_batch(planner, opt))
            record["status"] = "ok" if plan is not None else "no plan"
        except (HybridError, PlanningError) as err:
            opt, plan = None, None
            record["status"] = f"gave up: {err}"
        record["seconds"] = round(time.perf_counter() - started, 2)
        record["queries"] = planner.stats.asked
        record["solver_calls"] = planner.stats.solved
        record["feasibility"] = planner.hybrid.report() if planner.hybrid else {}
    record["makespan"] = plan.makespan if plan is not None else None
    if plan is not None:
        record["geometric_violations"] = len(geometric_violations(
            scenario, "team", plan.actions, plan.makespan))
    log(f"  {grid} {robots} robots {method}: makespan {record['makespan']}, "
        f"{record['seconds']} s, {record['status'][:60]}")
    return record


def run_hybrid(families: Sequence[Tuple[str, int]] = table1.FAMILIES,
               methods: Sequence[str] = tuple(METHODS), batch: bool = False,
               log: Callable[[str], None] = lambda s: None) -> List[Dict[str, Any]]:
    records = []
    for grid, robots in families:
        log(f"hybrid: {grid} grid, {robots} robots")
        for method in methods:
            records.append(run_one(grid, robots, method, batch=batch, log=log))
    return records


def format_table(records: Sequence[Dict[str, Any]]) -> str:
    lines = ["grid  robots  method  opt  seconds  checks  hits  replans  constraints  "
             "excluded  infeasible",
             "----  ------  ------  ---  -------  ------  ----  -------  -----------  "
             "--------  ----------"]
    for r in records:
        f = r["feasibility"]
        constraints = f.get("move_constraints", 0) + f.get("collision_constraints", 0)
        lines.append(f"{r['grid']:<4}  {r['robots']:>6}  {r['method']:<6}  "
                     f"{str(r['makespan']):>3}  {r['seconds']:>7.2f}  {f.get('checks', 0):>6}  "
                     f"{f.get('cache_hits', 0):>4}  {f.get('replans', 0):>7}  "
                     f"{constraints:>11}  {f.get('excluded_plans', 0):>8}  "
                     f"{str(r.get('geometric_violations', '-')):>10}")
    return "\n".join(lines)
