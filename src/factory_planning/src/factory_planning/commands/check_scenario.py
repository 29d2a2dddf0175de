"""`cogfactory check-scenario FILE`: validate a scenario and print a summary."""
from __future__ import annotations

import argparse

from factory_planning.scenario import Scenario, load_scenario


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("check-scenario", help="validate a scenario file (DESIGN §3)")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    print(summary(load_scenario(args.scenario)))
    return 0


def summary(scenario: Scenario) -> str:
    lines = [f"{scenario.source}: valid scenario {scenario.name}: {len(scenario.teams)} teams, "
             f"max makespan {scenario.max_makespan}, step {scenario.step_duration:g} s"]
    bounds = ", ".join(f"{x} <= {m}" for x, m in scenario.transfer.max_robots.items()) or "none"
    lines.append(f"  transfers: {bounds}; default delay {scenario.transfer.delay} steps")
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
