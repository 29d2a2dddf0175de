"""Fuzzing in `make test`: every harness of `fuzzers.py` with 10^4 seeded inputs (FUZZ_COUNT
overrides; `make fuzz` runs 10^6). Each input must be accepted (and pass its oracle) or refused
with one line: zero crashes, wrong answers and hangs. Each harness must also both accept and
refuse some inputs, or it would not be exercising the parser it is named after.

About 90 s in all on the project's machine (docs/reliability.md has the counts)."""
from __future__ import annotations

import os

import pytest

import fuzzers

COUNT = int(os.environ.get("FUZZ_COUNT", "10000"))
SEED = int(os.environ.get("FUZZ_SEED", "1"))


@pytest.mark.parametrize("name", sorted(fuzzers.HARNESSES))
def test_fuzz_harness_finds_no_crash_hang_or_wrong_answer(name):
    tally = fuzzers.run(fuzzers.HARNESSES[name](), COUNT, SEED)
    print(tally.line())
    assert tally.tried == COUNT
    assert tally.bad == 0, "\n".join(f"{f['outcome']} #{f['index']}: {f['detail']}\n"
                                     f"  input: {f['input'][:600]}" for f in tally.failures)
    assert tally.accepted > 0 and tally.refused > 0, tally.line()


def test_a_crash_is_counted_not_raised():
    """The harness itself: an input whose judge raises is a crash, one that is too slow a hang."""
    class Broken(fuzzers.Harness):
        name = "broken"

        def generate(self, rng):
            return rng.randrange(3)

        def judge(self, item):
            if item == 0:
                raise KeyError("boom")
            return (fuzzers.ACCEPTED, "") if item == 1 else (fuzzers.REFUSED, "")

    tally = fuzzers.run(Broken(), 300, 7)
    assert tally.tried == 300 and tally.crashed > 0 and tally.accepted > 0
    assert tally.crashed + tally.accepted + tally.refused == 300
    assert "KeyError: 'boom'" in tally.failures[0]["detail"]


def test_one_line_refusals_are_required():
    assert fuzzers.one_line_refusal(ValueError("a.yaml: x: bad; fix"), "a.yaml")[0] == \
        fuzzers.REFUSED
    assert fuzzers.one_line_refusal(ValueError("two\nlines"))[0] == fuzzers.CRASHED
    assert fuzzers.one_line_refusal(ValueError("b.yaml: x"), "a.yaml")[0] == fuzzers.CRASHED
