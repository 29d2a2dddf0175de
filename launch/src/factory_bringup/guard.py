"""The launch guard's core, ROS-free: no process of a factory outlives its roslaunch.

roslaunch starts every node in a session of its own (setsid), so a SIGKILL of roslaunch (the
one signal it cannot pass on) leaves them all running. The guard is a process roslaunch starts
like a node. It notes the processes roslaunch started (its parent's children) every
`period_s`, and when its parent dies (the kernel's parent-death signal, PR_SET_PDEATHSIG, and a
check of getppid) it stops the sessions of those processes the way roslaunch would have:
SIGINT (rosbag closes its bag, nodes shut down), then SIGTERM, then SIGKILL, each after
`grace_s`. A normal stop of the launch (Ctrl-C: its parent is still there) just ends it.

Linux only (/proc)."""
from __future__ import annotations

import ctypes
import os
import signal
import time
from dataclasses import dataclass
from typing import Callable, Dict, Iterable, List, Optional

PR_SET_PDEATHSIG = 1


@dataclass(frozen=True)
class ProcInfo:
    pid: int
    ppid: int
    pgid: int
    sid: int
    start: int          # clock ticks since boot: a pid reused later has another start


def read_proc(pid: int, proc: str = "/proc") -> Optional[ProcInfo]:
    """A process's parent, group, session and start time from /proc/<pid>/stat, or None (no
    such process, or a zombie)."""
    try:
        with open(f"{proc}/{pid}/stat", "rb") as f:
            text = f.read().decode("ascii", "replace")
    except OSError:
        return None
    # the command name is in parentheses and may hold anything; the rest follows its last ')'
    fields = text[text.rfind(")") + 2:].split()
    if fields and fields[0] in ("Z", "X"):
        return None          # a zombie is gone: only its parent's wait is left
    try:
        return ProcInfo(pid=pid, ppid=int(fields[1]), pgid=int(fields[2]), sid=int(fields[3]),
                        start=int(fields[19]))
    except (IndexError, ValueError):
        return None


def all_procs(proc: str = "/proc") -> List[ProcInfo]:
    out = []
    for name in os.listdir(proc):
        if name.isdigit():
            info = read_proc(int(name), proc)
            if info is not None:
                out.append(info)
    return out


def children_of(parent: int, procs: Iterable[ProcInfo], skip: int) -> Dict[int, ProcInfo]:
    return {p.pid: p for p in procs if p.ppid == parent and p.pid != skip}


def set_parent_death_signal(sig: int = signal.SIGTERM) -> bool:
    """Ask the kernel to send `sig` when the parent dies (Linux); False where unavailable."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def still_there(known: Dict[int, ProcInfo], proc: str = "/proc") -> List[ProcInfo]:
    """The processes of the sessions of `known` (their children included) still alive."""
    # only groups and sessions a known process leads (roslaunch's setsid): never the
    # terminal's session that roslaunch itself may share
    sessions = {p.pid for p in known.values() if p.sid == p.pid or p.pgid == p.pid}
    alive = []
    for p in all_procs(proc):
        same = known.get(p.pid)
        if (same is not None and same.start == p.start) or (
                same is None and (p.sid in sessions or p.pgid in sessions)):
            alive.append(p)
    return alive


def stop_all(known: Dict[int, ProcInfo], grace_s: float, me: int,
             say: Callable[[str], None], proc: str = "/proc",
             sleep: Callable[[float], None] = time.sleep) -> List[int]:
    """SIGINT, SIGTERM, SIGKILL to every process of `known`'s sessions, `grace_s` apart; the
    pids still alive at the end (none unless SIGKILL failed)."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        alive = [p for p in still_there(known, proc) if p.pid != me]
        if not alive:
            return []
        say(f"sending {signal.Signals(sig).name} to {len(alive)} process(es) left by the launch")
        for p in alive:
            try:
                os.kill(p.pid, sig)
            except (ProcessLookupError, PermissionError):
                pass
        deadline = time.monotonic() + grace_s
        while time.monotonic() < deadline and any(p.pid != me for p in still_there(known, proc)):
            sleep(0.2)
    return [p.pid for p in still_there(known, proc) if p.pid != me]
