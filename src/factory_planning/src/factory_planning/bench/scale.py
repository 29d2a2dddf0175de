"""Benchmark `scale`: the whole pipeline (every team's queries, the coordination and the local
plans) for a large factory: 16 teams of 9 robots of 4 exchangeable types on 8x3 grids, k = 29,
at most 2 robots of a type between two teams, so up to 32 transfers.

The factory is generated deterministically. Teams alternate between the two seed workflows
(cut > carve > assemble; paint_black > paint_color > stamp). Every 4th team is loaded with many
toys and robots that suit its stages badly (a borrower); the others have few toys (lenders).
The seed projects about 57 s for such a factory on 16 team computers (its Table I 9-robot
figure plus its Table II 16-team figure); here all 16 teams share this machine.
"""
from __future__ import annotations

import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning.bench import context
from factory_planning.scenario import Scenario, parse_scenario

TYPES = {
    "wet_worker": ["cut", "carve", "assemble", "paint_black", "paint_color", "stamp"],
    "dry_worker": ["carve", "assemble", "stamp"],
    "cutter": ["cut", "carve"],
    "painter": ["paint_black", "paint_color"],
}
WORKFLOWS = (["cut", "carve", "assemble"], ["paint_black", "paint_color", "stamp"])
WIDTH, HEIGHT, HORIZON = 8, 3, 29
OBSTACLES = ([3, 2], [6, 2])
# Robot mixes: a lender's 9 robots suit its stages; a borrower's do not all.
LENDER_MIX = {0: ["wet_worker"] * 3 + ["dry_worker"] * 2 + ["cutter"] * 2 + ["painter"] * 2,
              1: ["wet_worker"] * 3 + ["dry_worker"] * 2 + ["painter"] * 2 + ["cutter"] * 2}
BORROWER_MIX = {0: ["painter"] * 5 + ["dry_worker"] * 3 + ["wet_worker"],
                1: ["cutter"] * 5 + ["dry_worker"] * 3 + ["wet_worker"]}
SEED_PROJECTION_S = 57.0


def scale_document(teams: int = 16, robots: int = 9) -> Dict[str, Any]:
    starts = [(x, y) for y in (1, 2, 3) for x in range(WIDTH, 0, -1)
              if [x, y] not in OBSTACLES and (x, y) not in {(1, 1), (1, 2), (2, 1), (2, 2)}]
    team_docs = []
    for index in range(teams):
        workflow = index % 2
        borrower = index % 4 == 3
        mix = (BORROWER_MIX if borrower else LENDER_MIX)[workflow][:robots]
        toys = 6 if borrower else 2
        team_docs.append({
            "name": f"team{index + 1:02d}",
            "stages": WORKFLOWS[workflow],
            # side by side along x (0.5 m cells, 0.5 m apart): floors may not overlap
            "workspace": {"size": [WIDTH, HEIGHT], "pit_stop": [1, 1],
                          "obstacles": [list(c) for c in OBSTACLES],
                          "origin": [index * (WIDTH + 1) * 0.5, 0.0, 0.0]},
            "toys": [{"id": f"t{i + 1}", "slot": WIDTH - i % WIDTH} for i in range(toys)],
            "robots": [{"name": f"r{index + 1:02d}_{i + 1}", "type": kind,
                        "start": list(starts[i])} for i, kind in enumerate(mix)],
        })
    return {
        "factory": {"name": f"scale_{teams}x{robots}", "max_makespan": HORIZON,
                    "transfer": {"max_robots": {x: 2 for x in TYPES}, "delay": 2}},
        "robot_types": {x: {"exchangeable": True, "can": list(can)} for x, can in TYPES.items()},
        "teams": team_docs,
    }


def scale_scenario(teams: int = 16, robots: int = 9) -> Scenario:
    return parse_scenario(scale_document(teams, robots), f"scale_{teams}x{robots}")


def run_scale(teams: int = 16, robots: int = 9, jobs: int = 1, optimize: Optional[str] = None,
              log: Callable[[str], None] = print, timeout_s: float = 60.0
              ) -> List[Dict[str, Any]]:
    from factory_planning.commands.plan import global_plan
    from factory_planning.validator import validate_plan
    scenario = scale_scenario(teams, robots)
    log(f"scale: {teams} teams x {robots} robots, {len(TYPES)} exchangeable types, "
        f"k = {HORIZON}")
    load_before = context.load_average()
    started = time.perf_counter()
    plan = global_plan(scenario, jobs=jobs, optimize=optimize, timeout_s=timeout_s)
    seconds = time.perf_counter() - started
    violations = validate_plan(scenario, plan)
    own = plan["stats"]["own_makespans"]
    stats = plan["stats"]
    not_proven = sorted(team for team, entry in plan["teams"].items()
                        if not entry.get("optimal", True))
    parts = [stats.get("distributed_setup_s"), stats.get("distributed_query_s"),
             stats.get("t_coord_s"), distributed_local_s(stats.get("distributed_local_s"),
                                                         bool(not_proven), timeout_s)]
    record = {
        "teams": teams, "robots_per_team": robots, "types": len(TYPES), "k": HORIZON,
        "optimize": optimize or "each team's own",
        "transfers": len(plan["transfers"]),
        "robots_moved": sum(t["count"] for t in plan["transfers"]),
        "global_makespan": plan["makespan"],
        "worst_alone": None if None in own.values() else max(own.values()),
        "queries": plan["stats"]["queries"], "t_query_s": plan["stats"]["t_query_s"],
        "t_coord_s": plan["stats"]["t_coord_s"], "t_local_s": plan["stats"]["t_local_s"],
        "seconds": round(seconds, 2), "valid": not violations,
        "cost_cap_s": timeout_s, "all_proven_optimal": not not_proven,
        "not_proven_optimal": not_proven,
        "costs": {team: entry.get("cost", {}) for team, entry in plan["teams"].items()},
        "cost_bounds": {team: entry["cost_bound"] for team, entry in plan["teams"].items()
                        if "cost_bound" in entry},
        # one computer per team: the slowest team's grounding, per round of questions the
        # slowest team (CPU seconds in its own process), the coordination and the slowest
        # local plan
        "distributed_setup_s": parts[0], "distributed_query_s": parts[1],
        "distributed_local_s": parts[3],
        "distributed_s": None if None in parts else round(sum(parts), 2),
        "rounds": stats.get("rounds"),
        "seed_projection_s": SEED_PROJECTION_S,
        "machine": context.machine(), "load_before": load_before,
        "load_after": context.load_average(),
    }
    return [record]


def distributed_local_s(slowest_cpu_s: Optional[float], capped: bool,
                        timeout_s: float) -> Optional[float]:
    """The local-plan step on one computer per team: the slowest team's CPU seconds, but a
    capped cost search runs until its cap on a computer of its own, whatever CPU share it got
    on this machine, so then at least the cap."""
    if slowest_cpu_s is None or not capped:
        return slowest_cpu_s
    return max(slowest_cpu_s, timeout_s)


def format_record(record: Dict[str, Any]) -> str:
    worst = record["worst_alone"] if record["worst_alone"] is not None else "impossible"
    lines = [f"{record['teams']} teams x {record['robots_per_team']} robots: global makespan "
             f"{record['global_makespan']} (worst alone {worst}), {record['transfers']} "
             f"transfers moving {record['robots_moved']} robots, {record['queries']} questions "
             f"in {record['rounds']} rounds; plan {'valid' if record['valid'] else 'INVALID'}",
             f"  one machine ({record['machine']['cores']} cores): T_query "
             f"{record['t_query_s']:.1f} s, T_coord {record['t_coord_s']:.2f} s, local plans "
             f"{record['t_local_s']:.1f} s, total {record['seconds']:.1f} s (wall)"]
    if record["distributed_s"] is not None:
        lines.append(f"  one computer per team (CPU s of the slowest team per step): grounding "
                     f"{record['distributed_setup_s']:.1f} s, queries "
                     f"{record['distributed_query_s']:.1f} s, T_coord {record['t_coord_s']:.2f} "
                     f"s, local plan {record['distributed_local_s']:.1f} s"
                     f"{' (a capped search: its cap)' if record['not_proven_optimal'] else ''}"
                     f", total "
                     f"{record['distributed_s']:.1f} s (seed projection "
                     f"{record['seed_projection_s']:.0f} s on 16 computers)")
    if record["all_proven_optimal"]:
        lines.append(f"  every local plan's cost proven optimal (cap {record['cost_cap_s']:g} s)")
    else:
        lines.append(f"  NOT proven optimal within the cap of {record['cost_cap_s']:g} s: "
                     + ", ".join(f"{team} (lower bound {record['cost_bounds'].get(team)})"
                                 for team in record["not_proven_optimal"]))
    lines.append(f"  load average {record['load_before']} before, {record['load_after']} after")
    return "\n".join(lines)


def draw_scale(records: Sequence[Dict[str, Any]], path: str, target_s: float = 60.0) -> None:
    """Stacked bars per record: the pipeline's steps on one machine and on one computer per
    team, beside the seed's projection and the target."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    steps = (("grounding and the rest", "#adb5bd"), ("queries", "#219ebc"),
             ("coordination", "#8ecae6"), ("local plans", "#ffb703"))
    bars: List[Tuple[str, Sequence[float]]] = []
    for r in records:
        label = f"{r['optimize']}"
        timed = r["t_query_s"] + r["t_coord_s"] + r["t_local_s"]
        bars.append((f"one machine\n{label}", (max(0.0, r["seconds"] - timed), r["t_query_s"],
                                                 r["t_coord_s"], r["t_local_s"])))
        if r.get("distributed_s") is not None:
            bars.append((f"one computer per team\n{label}",
                         (r["distributed_setup_s"], r["distributed_query_s"], r["t_coord_s"],
                          r["distributed_local_s"])))
    figure, axes = plt.subplots(figsize=(10.0, 1.6 + 0.7 * len(bars)))
    for row, (_, parts) in enumerate(bars):
        left = 0.0
        for (name, colour), width in zip(steps, parts):
            axes.barh(row, width, left=left, color=colour, label=name if row == 0 else None)
            left += width
        axes.text(left, row, f" {left:.1f} s", va="center", fontsize=8)
    if records:
        axes.axvline(records[0]["seed_projection_s"], color="#6c757d", linestyle=":",
                     label="seed's projection (16 computers)")
    axes.axvline(target_s, color="#d62828", linestyle="--", label=f"target {target_s:g} s")
    ends = [sum(parts) for _, parts in bars] + [target_s]
    ends += [r["seed_projection_s"] for r in records[:1]]
    axes.set_xlim(0, 1.15 * max(ends))         # room for the totals' labels
    axes.set_yticks(range(len(bars)))
    axes.set_yticklabels([name for name, _ in bars], fontsize=8)
    axes.invert_yaxis()
    axes.set_xlabel("seconds")
    teams = records[0]["teams"] if records else 0
    axes.set_title(f"Scale: {teams} teams, whole pipeline "
                   "(capped cost searches count at their cap)", fontsize=9)
    axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
