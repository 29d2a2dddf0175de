"""Typed, bounded command-line arguments shared by the `cogfactory` sub-commands.

Each function is an argparse `type=`: it returns the checked value or raises
`argparse.ArgumentTypeError`, which `cli.OneLineParser` turns into one line and exit 2. Numbers
are matched by a strict pattern first (ASCII digits only, bounded length), so `²`, `1e9999`,
`nan` or a 100-digit count never reach `int()` or the planner.
"""
from __future__ import annotations

import argparse
import math
import re
from typing import Callable

from factory_planning import limits
from factory_planning.protocol import BORROW, LEND, Commitment

_UINT = re.compile(r"[0-9]{1,12}")
_NUMBER = re.compile(r"[0-9]{1,9}(\.[0-9]{1,9})?")
_COMMITMENT = re.compile(r"([a-z][a-z0-9_]*):([0-9]{1,12}):([0-9]{1,12})")


def bounded_int(lowest: int, highest: int, what: str) -> Callable[[str], int]:
    """A whole number in lowest..highest, written in ASCII digits."""
    def parse(text: str) -> int:
        if not _UINT.fullmatch(text) or not lowest <= int(text) <= highest:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not {what}; use a whole number in {lowest}..{highest}")
        return int(text)
    parse.__name__ = what          # argparse names the type in its messages
    return parse


def bounded_seconds(lowest: float, highest: float) -> Callable[[str], float]:
    """A duration in seconds, lowest < value <= highest, plain decimal notation."""
    def parse(text: str) -> float:
        value = float(text) if _NUMBER.fullmatch(text) else math.nan
        if not lowest < value <= highest:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not a duration; use seconds in ({lowest:g}, {highest:g}], "
                "e.g. 60 or 2.5")
        return value
    parse.__name__ = "seconds"
    return parse


def cap_seconds(highest: float) -> Callable[[str], float]:
    """A time cap in seconds, 0 <= value <= highest, plain decimal notation (0: no search)."""
    def parse(text: str) -> float:
        value = float(text) if _NUMBER.fullmatch(text) else math.nan
        if not 0.0 <= value <= highest:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not a time cap; use seconds in [0, {highest:g}], e.g. 60 or 2.5 "
                "(0: the first plan, no cost search)")
        return value
    parse.__name__ = "seconds"
    return parse


jobs = bounded_int(1, limits.MAX_JOBS, "a number of solver processes")
timeout_s = bounded_seconds(0.0, limits.MAX_TIMEOUT_S)
cost_cap_s = cap_seconds(limits.MAX_TIMEOUT_S)


def commitment(kind: str) -> Callable[[str], Commitment]:
    """TYPE:COUNT:STEP, e.g. wet_worker:1:5 (range checks against the scenario come later,
    in `plan_team`, where the team is known)."""
    def parse(text: str) -> Commitment:
        match = _COMMITMENT.fullmatch(text)
        if match is None or len(match.group(1)) > limits.MAX_NAME_LENGTH:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not TYPE:COUNT:STEP; write e.g. wet_worker:1:5 (a robot type, "
                "then whole numbers)")
        count, step = int(match.group(2)), int(match.group(3))
        if not 1 <= count <= limits.MAX_TRANSFER_ROBOTS:
            raise argparse.ArgumentTypeError(
                f"{text!r}: count {count} is outside 1..{limits.MAX_TRANSFER_ROBOTS} (limit)")
        if step > limits.MAX_MAKESPAN:
            raise argparse.ArgumentTypeError(
                f"{text!r}: step {step} is above {limits.MAX_MAKESPAN} (limit)")
        return Commitment(kind, match.group(1), count, step)
    parse.__name__ = f"{kind} commitment"
    return parse


lend = commitment(LEND)
borrow = commitment(BORROW)
