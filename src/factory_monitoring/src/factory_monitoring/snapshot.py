"""A bag replayed into rviz on a virtual display, headless: Xvfb (Debian `xvfb`) on a free
display, a ROS master of its own on a free port, `replay.launch rviz:=true` on it, then a
screenshot of the screen (Pillow's X11 grab). Used by `rviz_snapshot` (operators, `make demo`)
and by the rviz rostest, which checks rviz's subscriptions through `ReplaySession`.

Not ROS-free (it starts roslaunch and asks the master), but it needs no roscore of the caller
and touches none: everything it starts runs in process groups of its own and is stopped.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from typing import Callable, Dict, List, Optional, Set

import rosgraph

SCREEN = "1280x800x24"
RVIZ = "/rviz"
PLAYER = "/factory_player"


class SnapshotError(Exception):
    """Something the snapshot needs is missing or failed (one line)."""


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("localhost", 0))
        return sock.getsockname()[1]


def _stop_group(process: subprocess.Popen, first: int = signal.SIGINT,
                grace_s: float = 20.0) -> None:
    """Stops a process started with start_new_session and whatever its group still runs."""
    if process.poll() is None:
        try:
            os.killpg(process.pid, first)
        except ProcessLookupError:
            pass
        try:
            process.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(process.pid, signal.SIGKILL)       # leftovers of the group, if any
    except ProcessLookupError:
        pass
    try:
        process.wait(timeout=5.0)
    except subprocess.TimeoutExpired:
        pass


class VirtualDisplay:
    """Xvfb on the first free display number (Xvfb picks it: -displayfd)."""

    def __init__(self, screen: str = SCREEN) -> None:
        read, write = os.pipe()
        try:
            self.process = subprocess.Popen(
                ["Xvfb", "-displayfd", str(write), "-screen", "0", screen, "-nolisten", "tcp"],
                pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                start_new_session=True)
        except FileNotFoundError:
            os.close(read)
            os.close(write)
            raise SnapshotError("Xvfb is not installed; install the Debian package xvfb "
                                "(make setup)") from None
        os.close(write)
        with os.fdopen(read) as stream:
            number = stream.readline().strip()
        if not number.isdigit():
            _stop_group(self.process, signal.SIGTERM, 5.0)
            raise SnapshotError("Xvfb did not start (no display number)")
        self.display = f":{number}"

    def stop(self) -> None:
        _stop_group(self.process, signal.SIGTERM, 5.0)


def screenshot(display: str, path: str) -> None:
    """The whole screen of an X display as a PNG."""
    from PIL import ImageGrab
    try:
        image = ImageGrab.grab(xdisplay=display)
    except OSError as err:
        raise SnapshotError(f"cannot grab display {display}: {err}") from None
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    image.save(path)


class ReplaySession:
    """`roslaunch factory_bringup replay.launch` with rviz on a display, on a master of its own.
    Use as a context manager; `stop()` ends everything it started."""

    def __init__(self, bag: str, display: str, rate: float = 1.0, config: str = "",
                 log_path: Optional[str] = None, ros_home: str = "") -> None:
        self.port = free_port()
        self.uri = f"http://localhost:{self.port}"
        env = dict(os.environ, DISPLAY=display, ROS_MASTER_URI=self.uri)
        if ros_home:                      # where replay.launch writes the rviz layout
            env["ROS_HOME"] = ros_home
        env.pop("ROS_IP", None)
        env.pop("ROS_HOSTNAME", None)
        args = ["roslaunch", "-p", str(self.port), "factory_bringup", "replay.launch",
                f"bag:={bag}", "rviz:=true", f"rate:={rate:g}"]
        if config:
            args.append(f"config:={config}")
        self.log = open(log_path or os.devnull, "w", encoding="utf-8")
        self.process = subprocess.Popen(args, env=env, stdout=self.log,
                                        stderr=subprocess.STDOUT, start_new_session=True)
        self.master = rosgraph.Master("/rviz_snapshot", master_uri=self.uri)

    def __enter__(self) -> "ReplaySession":
        return self

    def __exit__(self, *_) -> None:
        self.stop()

    def alive(self) -> bool:
        return self.process.poll() is None

    def nodes(self) -> Set[str]:
        try:
            publishers, subscribers, services = self.master.getSystemState()
        except Exception:          # the master is not up (yet, or any more)
            return set()
        return {n for _, names in publishers + subscribers + services for n in names}

    def subscriptions(self, node: str = RVIZ) -> Set[str]:
        """The topics `node` subscribes to, per the master."""
        try:
            _, subscribers, _ = self.master.getSystemState()
        except Exception:
            return set()
        return {topic for topic, names in subscribers if node in names}

    def wait_for(self, condition: Callable[[], bool], what: Callable[[], str],
                 timeout_s: float) -> None:
        """Until `condition()`; `what()` says what was awaited if it never comes."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            if not self.alive():
                raise SnapshotError(f"the replay launch ended while waiting for {what()}; see "
                                    f"{self.log.name}")
            if time.monotonic() > deadline:
                raise SnapshotError(f"gave up waiting for {what()} after {timeout_s:.0f} s")
            time.sleep(0.3)

    def stop(self) -> None:
        _stop_group(self.process)
        self.log.close()


def snapshot(bag: str, out: str, topics: List[str], rate: float = 10.0, config: str = "",
             timeout_s: float = 180.0, settle_s: float = 4.0,
             log_path: Optional[str] = None, say=lambda _: None) -> Dict[str, object]:
    """Replays `bag` into rviz headless, waits until rviz subscribes to every one of `topics`
    and the bag is played, lets rviz draw `settle_s`, saves the screen to `out`. Returns what
    it saw (subscriptions, whether rviz stayed up); raises SnapshotError."""
    display = VirtualDisplay()
    try:
        say(f"replaying {bag} into rviz on {display.display} (rate {rate:g})")
        with ReplaySession(bag, display.display, rate, config, log_path) as session:
            session.wait_for(lambda: RVIZ in session.nodes(), lambda: "rviz to start",
                             timeout_s)
            wanted = set(topics)
            session.wait_for(lambda: wanted <= session.subscriptions(),
                             lambda: "rviz to subscribe to " + ", ".join(sorted(
                                 wanted - session.subscriptions())), timeout_s)
            session.wait_for(lambda: PLAYER not in session.nodes(),
                             lambda: "the bag to be played", timeout_s)
            time.sleep(settle_s)
            if RVIZ not in session.nodes():
                raise SnapshotError("rviz ended after the bag was played; see "
                                    f"{session.log.name}")
            screenshot(display.display, out)
            return {"subscriptions": sorted(session.subscriptions()), "rviz_alive": True,
                    "display": display.display}
    finally:
        display.stop()
