#!/usr/bin/env python3
"""`make fuzz`: every fuzz harness of `fuzzers.py` with many inputs (default 10^6 each).

    .venv/bin/python src/factory_planning/test/fuzz_main.py [--count N] [--seed S]
        [--harness NAME ...] [--json FILE]

Prints a line per harness every 10^4 inputs and a table at the end (tried / accepted /
refused / crashed / wrong / hung); the first failures of each harness are printed with their
input, so they can be kept as regression fixtures (tests/fuzz_regressions/). Exit 1 if any
input crashed, hung or got a wrong answer. Deterministic: the same seed gives the same inputs.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import fuzzers  # noqa: E402  (the harnesses live next to this file)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1_000_000, help="inputs per harness")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--harness", nargs="*", choices=sorted(fuzzers.HARNESSES),
                        help="default: all")
    parser.add_argument("--json", metavar="FILE", help="write the tallies as JSON")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    print(f"fuzz: {args.count} inputs per harness, seed {args.seed}, {platform.node()}, "
          f"{os.cpu_count()} cores, load {load:.2f}, {time.strftime('%Y-%m-%d %H:%M')}",
          flush=True)
    tallies = []
    for harness in fuzzers.harnesses(args.harness):
        tally = fuzzers.run(harness, args.count, args.seed,
                            progress=lambda t: print(f"  {t.line()}", flush=True))
        tallies.append(tally)
        print(tally.line(), flush=True)
        for failure in tally.failures:
            print(f"    {failure['outcome']} #{failure['index']}: {failure['detail']}\n"
                  f"      input: {failure['input'][:400]}", flush=True)
    print("\nharness          tried  accepted   refused  crashed  wrong  hung  seconds")
    for t in tallies:
        print(f"{t.harness:<14} {t.tried:>7} {t.accepted:>9} {t.refused:>9} {t.crashed:>8} "
              f"{t.wrong:>6} {t.hung:>5} {t.seconds:>8.1f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as stream:
            json.dump({"seed": args.seed, "count": args.count, "load": load,
                       "tallies": [t.__dict__ for t in tallies]}, stream, indent=2)
    return 1 if any(t.bad for t in tallies) else 0


if __name__ == "__main__":
    sys.exit(main())
