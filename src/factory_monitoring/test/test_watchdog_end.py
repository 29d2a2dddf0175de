"""How the watchdog ends a completed launch: SIGINT to its parent only when the parent is a
roslaunch process (read from /proc/<pid>/cmdline), otherwise it exits as a required node."""
import os

from factory_monitoring.watchdog import roslaunch_parent


def fake_proc(tmp_path, pid, argv):
    (tmp_path / str(pid)).mkdir()
    (tmp_path / str(pid) / "cmdline").write_bytes(b"\0".join(a.encode() for a in argv) + b"\0")


def test_a_roslaunch_parent_is_found_however_it_was_started(tmp_path):
    fake_proc(tmp_path, 10, ["/usr/bin/python3", "/usr/bin/roslaunch", "factory_bringup",
                             "factory.launch", "stop_when_completed:=true"])
    fake_proc(tmp_path, 11, ["/opt/ros/bin/roslaunch", "-p", "11411", "x.launch"])
    assert roslaunch_parent(10, str(tmp_path)) == 10
    assert roslaunch_parent(11, str(tmp_path)) == 11


def test_another_parent_is_not_signalled(tmp_path):
    fake_proc(tmp_path, 20, ["/usr/bin/python3", "/usr/bin/rostest", "factory_tests",
                             "factory_end.test"])
    fake_proc(tmp_path, 21, ["bash", "-c", "roslaunch factory_bringup factory.launch"])
    fake_proc(tmp_path, 22, ["/usr/bin/python3", "/usr/bin/rosrun", "x", "roslaunch"])
    assert roslaunch_parent(20, str(tmp_path)) is None
    assert roslaunch_parent(21, str(tmp_path)) is None   # a shell: its group is not ours
    assert roslaunch_parent(22, str(tmp_path)) is None   # roslaunch as an argument only
    assert roslaunch_parent(23, str(tmp_path)) is None   # gone


def test_this_process_is_not_roslaunch():
    assert roslaunch_parent(os.getpid()) is None
