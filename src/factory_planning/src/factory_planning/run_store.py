"""What a node keeps so that a restart of it (launch `respawn`) resumes the run it was part
of, ROS-free: one JSON file per node and run, on the node's own computer.

Why a file and not the parameter server or a latched topic: a team node's share of the
scenario, its commitments and its last plan are the team's own (docs/security.md). On the
parameter server or on a topic every process of the ROS graph could read them; a file under
ROS_HOME, readable by its user only (0600 in a 0700 folder), never leaves the computer the node
runs on, and a respawn happens on that same computer. A latched topic would also die with its
publisher. The file is keyed by the run (`/run_id`, one per master), so a node of a later run
never reads an earlier run's state. Folders of runs older than `STALE_S` are removed.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
import time
from typing import Any, Dict, Optional

STALE_S = 7 * 24 * 3600.0     # [s] run folders older than this are removed
MAX_BYTES = 16 * 1024 * 1024  # a state file larger than this is not read
_SAFE = re.compile(r"[^A-Za-z0-9_.-]")


class RunStoreError(RuntimeError):
    """A state file that cannot be written or read (one line)."""


class RunStore:
    """`save(state)` and `load()` for one node in one run."""

    def __init__(self, root: str, run_id: str, node: str):
        if not run_id:
            raise RunStoreError("no run id (/run_id is set by roslaunch and roscore)")
        self.folder = os.path.join(root, _SAFE.sub("_", run_id))
        self.path = os.path.join(self.folder, _SAFE.sub("_", node.strip("/")) + ".json")
        os.makedirs(self.folder, mode=0o700, exist_ok=True)
        os.chmod(self.folder, 0o700)
        _remove_stale(root, keep=self.folder)

    def save(self, state: Dict[str, Any]) -> None:
        """Atomically: a reader sees the old state or the new one, never half of it."""
        text = json.dumps(state, sort_keys=True)
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".state-")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.chmod(tmp, 0o600)
            os.replace(tmp, self.path)
        except OSError as err:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise RunStoreError(f"{self.path}: cannot write the node's state ({err})") from None

    def update(self, **entries: Any) -> None:
        """Saves the stored state with `entries` replaced."""
        state = self.load() or {}
        state.update(entries)
        self.save(state)

    def load(self) -> Optional[Dict[str, Any]]:
        """The state a previous process of this node saved in this run, or None."""
        try:
            if os.path.getsize(self.path) > MAX_BYTES:
                raise RunStoreError(f"{self.path}: larger than {MAX_BYTES} bytes; not read")
            with open(self.path, encoding="utf-8") as f:
                state = json.load(f)
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as err:
            raise RunStoreError(f"{self.path}: unreadable state ({err}); remove it") from None
        if not isinstance(state, dict):
            raise RunStoreError(f"{self.path}: not a JSON object; remove it")
        return state


def _remove_stale(root: str, keep: str) -> None:
    now = time.time()
    try:
        names = os.listdir(root)
    except OSError:
        return
    for name in names:
        path = os.path.join(root, name)
        try:
            if path != keep and os.path.isdir(path) and now - os.path.getmtime(path) > STALE_S:
                shutil.rmtree(path, ignore_errors=True)
        except OSError:
            pass
