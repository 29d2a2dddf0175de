"""Where the ASP encodings live, found without ROS: the one lookup for the team planner's and
the mediator's programs.

Order: the environment variable FACTORY_ENCODINGS (a directory holding team/ and mediator/), the
repository's encodings/ directory next to this source tree, then the installed factory_encodings
catkin package (through rospkg, only if it is importable). The first candidate holding the
requested file wins.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterator, List

ENV_VAR = "FACTORY_ENCODINGS"


class EncodingsNotFound(Exception):
    """No directory with the requested encoding was found; the message says where we looked."""


def _candidates() -> Iterator[Path]:
    """Candidate directories in order; the rospkg look-up (tens of milliseconds: it walks
    ROS_PACKAGE_PATH) only runs when the earlier ones do not hold the file."""
    if os.environ.get(ENV_VAR):
        yield Path(os.environ[ENV_VAR])
    # src/factory_planning/src/factory_planning/paths.py -> repository root is parents[4]
    here = Path(__file__).resolve()
    if len(here.parents) > 4:
        yield here.parents[4] / "encodings"
    try:
        import rospkg  # optional: only present in a ROS environment
        path = Path(rospkg.RosPack().get_path("factory_encodings"))
    except Exception:  # noqa: BLE001 - rospkg missing or package not on the path
        return
    yield path


def encoding(relative: str) -> Path:
    """Path of encodings/<relative> (e.g. 'team/team.lp', 'mediator/collaboration.lp')."""
    tried: List[Path] = []
    for candidate in _candidates():
        if (candidate / relative).is_file():
            return candidate / relative
        tried.append(candidate)
    where = ", ".join(str(c) for c in tried) or "nowhere"
    raise EncodingsNotFound(f"encoding {relative} not found (looked in {where}); "
                            f"set {ENV_VAR} to the encodings/ directory")


def team_encoding(name: str) -> Path:
    """Path of encodings/team/<name> (e.g. 'team.lp', 'optimize-fuel.lp')."""
    return encoding(f"team/{name}")


def mediator_encoding(name: str = "collaboration.lp") -> Path:
    """Path of encodings/mediator/<name>."""
    return encoding(f"mediator/{name}")
