"""Motion feasibility of a team workspace for hybrid reasoning (PRE / INT / GREPL).

The geometry and the OMPL planner live in the compiled module ``factory_feasibility._core``
(C++ library ``factory_feasibility_core``); this package re-exports it and adds helpers to
build a workspace from a scenario's ``workspace:`` entry. See docs/feasibility.md.

Cells are ``(x, y)`` tuples, 1-based (x = 1..W west to east, y = 1..H south to north); lengths
are metres, times seconds.
"""
from typing import Any, Mapping

from ._core import DEFAULT_SEED, PathResult, Workspace, trapezoid_time  # noqa: F401

__all__ = ["DEFAULT_SEED", "PathResult", "Workspace", "trapezoid_time", "workspace_from_config"]


def workspace_from_config(config: Mapping[str, Any], **planner: Any) -> Workspace:
    """Build a Workspace from a scenario ``workspace:`` mapping (DESIGN section 3).

    ``config`` needs ``size: [W, H]`` and may give ``cell_size`` [m] (default 0.5) and
    ``obstacles: [[x, y], ...]``; other keys (pit_stop, origin) are ignored. ``planner`` is passed
    through: ``seed``, ``max_planning_time`` [s], ``max_iterations``, ``simplify``.
    Raises ValueError naming the bad key.
    """
    try:
        width, height = (int(v) for v in config["size"])
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f"workspace.size: expected [W, H], found {config.get('size')!r}") from err
    cell_size = float(config.get("cell_size", 0.5))
    obstacles = []
    for i, cell in enumerate(config.get("obstacles") or []):
        try:
            x, y = (int(v) for v in cell)
        except (TypeError, ValueError) as err:
            raise ValueError(f"workspace.obstacles[{i}]: expected [x, y], found {cell!r}") from err
        obstacles.append((x, y))
    return Workspace(width, height, cell_size, obstacles, **planner)
