"""`cogfactory check-scenario FILE [--localization ground_truth|camera]`: validate a scenario,
with the rules the run's localisation adds, and print a summary."""
from __future__ import annotations

import argparse

from factory_planning.scenario import (LOCALIZATIONS, Scenario, check_localization,
                                       load_scenario)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("check-scenario", help="validate a scenario file (DESIGN §3)")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("--localization", choices=LOCALIZATIONS, default=LOCALIZATIONS[0],
                        help="how the run localises the robots, as factory.launch's "
                             "localization:= (default %(default)s): camera also needs a tag on "
                             "every robot")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    check_localization(scenario, args.localization)
    print(summary(scenario, args.localization))
    return 0


def summary(scenario: Scenario, localization: str = LOCALIZATIONS[0]) -> str:
    lines = [f"{scenario.source}: valid scenario {scenario.name}: {len(scenario.teams)} teams, "
             f"max makespan {scenario.max_makespan}, step {scenario.step_duration:g} s, "
             f"localization {localization}"]
    bounds = ", ".join(f"{x} <= {m}" for x, m in scenario.transfer.max_robots.items()) or "none"
    lines.append(f"  transfers: {bounds}; default delay {scenario.transfer.delay} steps")
    if scenario.shared_floor:
        pairs = ", ".join(" + ".join(p) for p in sorted(sorted(p) for p in scenario.shared_floor))
        lines.append(f"  shared floor: {pairs}")
    for team in scenario.teams:
        ws = team.workspace
        by_type: dict = {}
        for robot in team.robots:
            by_type.setdefault(robot.type, []).append(robot.name)
        robots = "; ".join(f"{t}: {', '.join(names)}" for t, names in by_type.items())
        lines.append(f"  {team.name}: {ws.width}x{ws.height} grid, {len(ws.obstacles)} obstacles, "
                     f"pit stop {list(ws.pit_stop)}, stages {' > '.join(team.stages)}, "
                     f"{len(team.toys)} toys, optimise {' then '.join(team.optimize)}")
        lines.append(f"    robots {robots}")
    return "\n".join(lines)
