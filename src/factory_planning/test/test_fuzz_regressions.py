"""Every input that once broke a parser is kept (tests/fuzz_regressions/, manifest.json): it is
replayed through its fuzz harness and must get the outcome recorded there (accepted with the
same verdict, or refused with the same one-line reason), never again a crash or a silently
wrong answer."""
from __future__ import annotations

import json

import pytest

import fuzzers

FIXTURES = fuzzers.REPO / "tests" / "fuzz_regressions"
MANIFEST = json.loads((FIXTURES / "manifest.json").read_text(encoding="utf-8"))["inputs"]


@pytest.fixture(scope="module")
def harnesses():
    made = {}
    for name in {entry["harness"] for entry in MANIFEST}:
        made[name] = fuzzers.HARNESSES[name]()
        made[name].setup()
    yield made
    for harness in made.values():
        harness.teardown()


@pytest.mark.parametrize("entry", MANIFEST, ids=[entry["file"] for entry in MANIFEST])
def test_input_that_once_broke_a_parser(harnesses, entry):
    data = (FIXTURES / entry["file"]).read_bytes()
    item = (data, entry.get("verdict")) if entry["harness"] == "plan" else data
    outcome, detail = harnesses[entry["harness"]].judge(item)
    assert outcome == entry["expect"], f"{entry['before']} -> now {outcome}: {detail}"
    assert detail.startswith(entry["message"]), detail


def test_every_fixture_is_listed():
    listed = {entry["file"] for entry in MANIFEST}
    on_disk = {str(p.relative_to(FIXTURES)) for p in FIXTURES.rglob("*.*")
               if p.name != "manifest.json"}
    assert on_disk == listed
