"""factory_planning.run_store: a node's state for a restart, one private file per run."""
import os
import stat
import time

import pytest

from factory_planning.run_store import STALE_S, RunStore, RunStoreError


def test_a_restart_in_the_same_run_reads_what_was_saved(tmp_path):
    RunStore(str(tmp_path), "run-1", "/team1/team_planner").update(share="team: 1")
    store = RunStore(str(tmp_path), "run-1", "/team1/team_planner")
    store.update(commitments=[{"kind": "lend", "robot_type": "w", "count": 1, "step": 4}])
    assert store.load() == {"share": "team: 1", "commitments": [
        {"kind": "lend", "robot_type": "w", "count": 1, "step": 4}]}


def test_another_run_or_node_sees_nothing(tmp_path):
    RunStore(str(tmp_path), "run-1", "/team1/team_planner").update(share="x")
    assert RunStore(str(tmp_path), "run-2", "/team1/team_planner").load() is None
    assert RunStore(str(tmp_path), "run-1", "/team2/team_planner").load() is None


def test_the_files_are_private_to_the_user(tmp_path):
    store = RunStore(str(tmp_path), "run-1", "/mediator")
    store.save({"summary": {}})
    assert stat.S_IMODE(os.stat(store.folder).st_mode) == 0o700
    assert stat.S_IMODE(os.stat(store.path).st_mode) == 0o600


def test_names_cannot_leave_the_folder(tmp_path):
    store = RunStore(str(tmp_path / "root"), "../../evil", "/../../x")
    assert os.path.dirname(store.path) == store.folder
    assert os.path.commonpath([store.folder, str(tmp_path / "root")]) == str(tmp_path / "root")


def test_a_damaged_file_is_refused_on_one_line(tmp_path):
    store = RunStore(str(tmp_path), "run-1", "/mediator")
    with open(store.path, "w", encoding="utf-8") as f:
        f.write("{not json")
    with pytest.raises(RunStoreError, match="unreadable state .*remove it"):
        store.load()
    with open(store.path, "w", encoding="utf-8") as f:
        f.write("[1, 2]")
    with pytest.raises(RunStoreError, match="not a JSON object"):
        store.load()


def test_no_run_id_is_refused(tmp_path):
    with pytest.raises(RunStoreError, match="no run id"):
        RunStore(str(tmp_path), "", "/mediator")


def test_old_runs_are_removed(tmp_path):
    old = RunStore(str(tmp_path), "old-run", "/mediator")
    old.save({})
    past = time.time() - STALE_S - 60
    os.utime(old.folder, (past, past))
    RunStore(str(tmp_path), "new-run", "/mediator")
    assert sorted(os.listdir(tmp_path)) == ["new-run"]
