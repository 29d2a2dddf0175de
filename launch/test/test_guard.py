"""factory_bringup.guard: what the launch guard stops when roslaunch dies (no ROS)."""
import os
import subprocess
import sys
import time

from factory_bringup.guard import children_of, read_proc, still_there, stop_all


def fake_proc(tmp_path, procs):
    """procs: (pid, comm, ppid, pgid, sid, start) -> /proc/<pid>/stat files."""
    for pid, comm, ppid, pgid, sid, start in procs:
        (tmp_path / str(pid)).mkdir()
        rest = ["S", ppid, pgid, sid] + [0] * 15 + [start] + [0] * 10
        (tmp_path / str(pid) / "stat").write_text(f"{pid} ({comm}) " + " ".join(map(str, rest)))
    return str(tmp_path)


def test_stat_is_read_with_any_command_name(tmp_path):
    proc = fake_proc(tmp_path, [(42, "a) b (c", 7, 42, 42, 12345)])
    info = read_proc(42, proc)
    assert (info.ppid, info.pgid, info.sid, info.start) == (7, 42, 42, 12345)
    assert read_proc(43, proc) is None


def test_only_sessions_a_child_of_roslaunch_leads_are_stopped(tmp_path):
    proc = fake_proc(tmp_path, [
        (50, "bash", 1, 50, 50, 1),              # the operator's shell
        (60, "roslaunch", 50, 60, 50, 2),        # roslaunch, in the shell's session
        (100, "team_planner", 60, 100, 100, 3),  # a node: setsid by roslaunch
        (101, "worker", 100, 100, 100, 4),       # its solver worker
        (200, "odd", 60, 60, 50, 5),             # a child that did not setsid
        (300, "other", 1, 300, 300, 6)])         # unrelated
    from factory_bringup import guard
    known = children_of(60, guard.all_procs(proc), skip=999)
    assert sorted(known) == [100, 200]
    alive = sorted(p.pid for p in still_there(known, proc))
    # the shell (50) and roslaunch's own session are never touched; 200 is, being known
    assert alive == [100, 101, 200]


def test_a_reused_pid_is_not_the_known_process(tmp_path):
    proc = fake_proc(tmp_path, [(100, "new", 1, 1, 1, 999)])
    known = {100: read_proc(100, proc)}
    known[100] = known[100].__class__(pid=100, ppid=60, pgid=100, sid=100, start=3)
    assert still_there(known, proc) == []


def test_stop_all_ends_a_session_and_its_children():
    child = subprocess.Popen([sys.executable, "-c",
                              "import subprocess, time; subprocess.Popen(['sleep', '60']); "
                              "time.sleep(60)"], start_new_session=True)
    try:
        time.sleep(0.5)
        known = {child.pid: read_proc(child.pid)}
        before = still_there(known)
        assert len(before) == 2                 # the child and its sleep
        said = []
        left = stop_all(known, grace_s=5.0, me=os.getpid(), say=said.append)
        assert left == [] and said[0].startswith("sending SIGINT to 2 process(es)")
    finally:
        if child.poll() is None:
            os.killpg(child.pid, 9)
        child.wait()
