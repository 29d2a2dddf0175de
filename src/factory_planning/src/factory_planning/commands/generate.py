"""`cogfactory generate --seed N [--teams K] [--out FILE]`: a seeded factory for soak runs
(factory_planning.generate): the same seed always gives the same YAML, which validates and has
a plan within its max_makespan."""
from __future__ import annotations

import argparse
import functools

from factory_planning import generate
from factory_planning.cli import CommandError
from factory_planning.commands import arguments
from factory_planning.inputs import check_writable

seed = arguments.bounded_int(0, 10 ** 12 - 1, "a seed")
teams = arguments.bounded_int(generate.MIN_TEAMS, generate.MAX_TEAMS, "a number of teams")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "generate", help="write a seeded, solvable factory scenario (for soak runs)",
        description="Write the scenario of a seeded random factory: 2-5 teams, 3x3 to 8x5 "
                    "workspaces of 0.3-1.0 m cells, youBot workers and NXT chargers, static "
                    "obstacles, crowded pit stops, teams that need help, unique tags, "
                    "workspaces apart on the floor. The same seed gives the same file.")
    parser.add_argument("--seed", type=seed, required=True, help="whole number 0..10^12-1")
    parser.add_argument("--teams", type=teams,
                        help=f"number of teams, {generate.MIN_TEAMS}..{generate.MAX_TEAMS} "
                             "(default: drawn from the seed)")
    parser.add_argument("--out", metavar="FILE", help="scenario YAML (default: standard output)")
    parser.add_argument("--perception", action="store_true",
                        help="only factories that `factory.launch perception:=true "
                             "localization:=camera` runs on mock hardware: every floor seen "
                             "whole by its mock Kinect, every pit stop large enough to show "
                             "the tags of all robots that may stand in it")
    parser.set_defaults(func=run)


def mock_perception_fit() -> generate.Fit:
    """The bring-up's own rules (the mock Kinect's mounting search, the pit stops' parking
    spots), from the packages that own them."""
    try:
        from factory_bringup.factory_launch import min_cell_for
        from factory_hardware_mocks.kinect_sim import default_body_pose
    except ImportError as err:
        raise CommandError(f"--perception: {err}; source catkin_ws/devel/setup.bash (the rules "
                           "live in factory_bringup and factory_hardware_mocks)") from None

    @functools.lru_cache(maxsize=None)       # the mounting search takes ~0.1 s a floor
    def floor_seen(width_m: float, height_m: float) -> bool:
        try:
            default_body_pose(width_m, height_m)
        except ValueError:
            return False
        return True
    return generate.Fit(floor_seen=floor_seen, min_cell=min_cell_for, option="--perception")


def run(args: argparse.Namespace) -> int:
    if args.out:
        check_writable(args.out, "--out", CommandError)
    fit = mock_perception_fit() if args.perception else generate.Fit()
    try:
        text = generate.generate(args.seed, args.teams, fit)
    except generate.GeneratorError as err:
        raise CommandError(str(err)) from None
    if not args.out:
        print(text, end="")
        return 0
    with open(args.out, "w", encoding="utf-8") as stream:
        stream.write(text)
    return 0
