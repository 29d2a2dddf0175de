"""factory_planning.coordination_status: the mediator's typed state, its run-store form and the
reading of an old bag's String status."""
import pytest

from factory_planning import coordination_status as cs
from factory_planning.coordination_status import Status, status_fields

SUMMARY = {"makespan": 9, "transfers": [{"from": "a", "to": "b"}],
           "teams": {"a": {"makespan": 9}, "b": {"makespan": 7}, "c": {"makespan": 3}},
           "recoordinated": {"from_step": 4, "kept_transfers": 0, "assigned": ["b", "a"]}}


def test_done_assigns_every_team_under_the_assignment_stamp():
    status = cs.done(SUMMARY, "done: global makespan 9, 1 transfer(s)", (12, 5))
    assert (status.state, status.assigned, status.makespan, status.assignment) == \
        (cs.DONE, ["a", "b", "c"], 9, (12, 5))


def test_recoordinated_names_the_reporters_and_only_the_teams_it_assigned():
    status = cs.recoordinated(SUMMARY, ["b"], (20, 0))
    assert (status.state, status.from_step, status.teams, status.assigned) == \
        (cs.RECOORDINATED, 4, ["b"], ["b", "a"])
    assert status.detail.startswith("recoordinated from step 4: global makespan 9")


def test_recoordinating_keeps_the_assignment_in_force():
    status = cs.recoordinating(4, ["b", "c"], "team b cannot keep …", (12, 5))
    assert (status.teams, status.from_step, status.assignment) == (["b", "c"], 4, (12, 5))


def test_a_status_survives_the_run_store():
    status = cs.recoordinated(SUMMARY, ["b"], (20, 7))
    assert Status.from_dict(status.to_dict()) == status
    with pytest.raises(ValueError):
        Status.from_dict(dict(status.to_dict(), state="resting"))


@pytest.mark.parametrize("text, state, step", [
    ("coordinating", cs.COORDINATING, 0),
    ("done: global makespan 5, 1 transfer(s)", cs.DONE, 0),
    ("recoordinating from step 3: team a cannot keep lend 1 w at step 3: …", cs.RECOORDINATING, 3),
    ("recoordinated from step 12: global makespan 14, …", cs.RECOORDINATED, 12),
    ("error: team idle does not answer", cs.ERROR, 0),
])
def test_an_old_bags_string_status_is_read(text, state, step):
    class OldString:
        data = text
    status = status_fields(OldString())
    assert (status.state, status.from_step, status.detail) == (state, step, text)
