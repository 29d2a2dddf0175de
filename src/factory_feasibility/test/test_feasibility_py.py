"""The Python API of factory_feasibility (pybind11 module) on the same cases as the gtests.

Run after the build with ``source devel/setup.bash``. Without the compiled module the test is
skipped with the reason, unless FACTORY_FEASIBILITY_REQUIRE_MODULE=1 (set by catkin's
run_tests target, where the module must exist).
"""
import math
import os

import pytest

try:
    import factory_feasibility as ff
except ModuleNotFoundError as err:
    if os.environ.get("FACTORY_FEASIBILITY_REQUIRE_MODULE") == "1" or err.name not in (
            "factory_feasibility", "factory_feasibility._core"):
        raise
    pytest.skip(f"compiled module not built ({err}); build the catkin workspace and "
                "source devel/setup.bash", allow_module_level=True)

Workspace = ff.Workspace


def wall_with_gap(gap_m: float, **planner) -> "ff.Workspace":
    """6 x 4 grid of 1 m cells split by a wall at x = 3 m with one gap starting at y = 2.8 m."""
    planner.setdefault("max_iterations", 5000)
    ws = Workspace(6, 4, 1.0, [], **planner)
    ws.add_perceived_box(2.9, 0.0, 3.1, 2.8)
    ws.add_perceived_box(2.9, 2.8 + gap_m, 3.1, 4.0)
    return ws


def test_cell_centres_are_one_based():
    ws = Workspace(5, 3, 0.5, [(3, 2)])
    assert ws.cell_centre((1, 1)) == (0.25, 0.25)
    assert ws.cell_centre((5, 3)) == (2.25, 1.25)
    assert ws.obstacles == [(3, 2)]
    assert ws.is_obstacle((3, 2)) and not ws.is_obstacle((2, 2))


def test_corner_cut_diagonal_is_infeasible():
    ws = Workspace(3, 3, 1.0, [(2, 1)])
    for radius in (0.01, 0.15, 0.3):
        assert not ws.straight_free(radius, (1, 1), (2, 2))
        assert not ws.move_feasible(radius, (2, 2), (1, 1))
    assert ws.straight_free(0.3, (1, 2), (2, 3))
    # Reachable around the corner, but not in one straight move.
    detour = ws.path(0.3, (1, 1), (2, 2))
    assert detour.feasible and not detour.straight
    assert detour.length > math.sqrt(2.0)
    assert ws.path_exists(0.3, (1, 1), (2, 2))


def test_feasible_moves_for_pre():
    ws = Workspace(3, 3, 1.0, [(2, 2)])
    moves = ws.feasible_moves(0.2)
    assert len(moves) == 16
    assert ((1, 2), (2, 1)) not in moves      # cuts the corner of (2,2)
    assert ((1, 1), (2, 1)) in moves and ((2, 1), (1, 1)) in moves


def test_narrow_passage():
    narrow = wall_with_gap(0.5)
    result = narrow.path(0.3, (1, 1), (6, 1))
    assert not result.feasible and result.budget_exhausted
    assert math.isinf(result.length) and result.waypoints == []
    wide = wall_with_gap(0.8)
    assert wide.path_exists(0.3, (1, 1), (6, 1))
    assert not wide.path_exists(0.45, (1, 1), (6, 1))
    path = wide.path(0.3, (1, 1), (6, 1))
    assert path.waypoints[0] == (0.5, 0.5) and path.waypoints[-1] == (5.5, 0.5)
    assert max(y for _, y in path.waypoints) > 2.8


def test_perceived_cells_close_and_reopen_a_row():
    ws = Workspace(5, 3, 1.0, [(3, 1)], max_iterations=3000)
    assert ws.path_exists(0.3, (1, 1), (5, 1))
    assert ws.add_perceived_obstacle((3, 2))
    assert ws.add_perceived_obstacle((3, 3))
    assert not ws.path_exists(0.3, (1, 1), (5, 1))
    assert math.isinf(ws.time_estimate(0.3, 0.5, 0.5, (1, 1), (5, 1)))
    assert ws.set_perceived_obstacles([(3, 3)])
    assert not ws.set_perceived_obstacles([(3, 3), (3, 1)])  # static cell: no change
    assert ws.path_exists(0.3, (1, 1), (5, 1))
    ws.clear_perceived_obstacles()
    assert ws.obstacles == [(3, 1)]


def test_concurrent_collision():
    ws = Workspace(3, 3, 0.5)
    assert ws.concurrent_collision([(0.15, (1, 1), (2, 2)), (0.15, (2, 1), (1, 2))]) == [(0, 1)]
    assert ws.concurrent_collision([(0.15, (1, 1), (2, 1)), (0.15, (1, 2), (2, 2))]) == []
    assert ws.concurrent_collision([(0.3, (1, 1), (2, 1)), (0.3, (1, 2), (2, 2))]) == [(0, 1)]
    moves = [(0.15, (1, 1), (2, 1)), (0.15, (2, 1), (3, 1)), (0.15, (3, 3), (2, 3)),
             (0.15, (2, 3), (3, 3))]
    assert ws.concurrent_collision(moves) == [(2, 3)]   # swap collides, following does not


def test_determinism_across_fresh_workspaces():
    first = wall_with_gap(0.8).path(0.3, (1, 1), (6, 1))
    other = wall_with_gap(0.8)
    other.path_exists(0.3, (1, 1), (1, 4))            # different history
    second = other.path(0.3, (1, 1), (6, 1))
    assert first.feasible and second.feasible
    assert first.length == second.length
    assert first.waypoints == second.waypoints
    assert other.path(0.3, (6, 1), (1, 1)).waypoints == list(reversed(first.waypoints))
    again = wall_with_gap(0.8, seed=ff.DEFAULT_SEED)
    assert again.time_estimate(0.3, 0.5, 0.5, (1, 1), (6, 1)) == \
        other.time_estimate(0.3, 0.5, 0.5, (1, 1), (6, 1))


def test_time_estimate_trapezoid():
    ws = Workspace(5, 3, 1.0)
    # v = a = 0.5: cruise regime, t = L / v + v / a = 2 L + 1
    assert ws.time_estimate(0.3, 0.5, 0.5, (1, 1), (2, 1)) == pytest.approx(3.0)
    assert ws.time_estimate(0.3, 0.5, 0.5, (1, 1), (3, 1)) == pytest.approx(5.0)
    assert ws.time_estimate(0.3, 0.5, 0.5, (1, 1), (5, 1)) == pytest.approx(9.0)
    assert ws.time_estimate(0.3, 0.5, 0.5, (2, 2), (2, 2)) == 0.0
    # triangle regime: 2 sqrt(L / a)
    assert ff.trapezoid_time(0.2, 0.5, 0.5) == pytest.approx(2.0 * math.sqrt(0.4))
    small = Workspace(5, 3, 0.2)
    assert small.time_estimate(0.05, 0.5, 0.5, (1, 1), (2, 1)) == \
        pytest.approx(2.0 * math.sqrt(0.4))
    detoured = Workspace(5, 3, 1.0, [(3, 1)])
    path = detoured.path(0.3, (1, 1), (5, 1))
    assert detoured.time_estimate(0.3, 0.5, 0.5, (1, 1), (5, 1)) == \
        pytest.approx(2 * path.length + 1)
    assert detoured.time_estimate(0.3, 0.5, 0.5, (1, 1), (5, 1)) > 9.0


def test_stats_and_cache():
    ws = Workspace(5, 3, 1.0)
    assert ws.path_exists(0.3, (1, 1), (5, 3))
    assert ws.path_exists(0.3, (5, 3), (1, 1))
    stats = ws.stats
    assert (stats["checks"], stats["cache_hits"], stats["cache_misses"]) == (2, 1, 1)
    ws.add_perceived_obstacle((3, 2))
    assert ws.stats["invalidations"] == 1
    ws.reset_stats()
    assert ws.stats["checks"] == 0


def test_errors_are_value_errors_naming_the_cell():
    with pytest.raises(ValueError, match=r"\(6,1\)"):
        Workspace(5, 3, 1.0, [(6, 1)])
    ws = Workspace(5, 3, 1.0)
    with pytest.raises(ValueError, match=r"\(0,1\)"):
        ws.path_exists(0.3, (0, 1), (2, 1))
    with pytest.raises(ValueError, match="radius"):
        ws.straight_free(-0.1, (1, 1), (2, 1))
    with pytest.raises(ValueError, match="size"):
        Workspace(0, 3, 1.0)


def test_workspace_from_scenario_config():
    ws = ff.workspace_from_config({"size": [5, 3], "pit_stop": [1, 1], "obstacles": [[3, 2]],
                                   "cell_size": 0.5}, seed=3)
    assert (ws.width, ws.height, ws.cell_size, ws.seed) == (5, 3, 0.5, 3)
    assert ws.obstacles == [(3, 2)]
    with pytest.raises(ValueError, match=r"workspace.obstacles\[0\]"):
        ff.workspace_from_config({"size": [5, 3], "obstacles": [[3]]})
