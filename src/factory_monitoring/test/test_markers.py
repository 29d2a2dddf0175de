"""factory_monitoring.markers: geometry of one team's workspace markers."""
import pytest
from visualization_msgs.msg import Marker

from factory_monitoring.markers import workspace_markers
from factory_planning.scenario import parse_scenario_text

SCENARIO = """
factory: {name: m, max_makespan: 10, step_duration: 1.0,
          transfer: {max_robots: {wet_worker: 1}, delay: 1}}
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
  charger: {exchangeable: false, can: [charge]}
teams:
  - name: team1
    stages: [cut]
    optimize: [makespan, actions]
    workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[3, 2]], cell_size: 0.5,
                origin: [1.0, 0.0, 0.0]}
    toys: [{id: t1, slot: 2}, {id: t2, slot: 4}]
    robots:
      - {name: w1, type: wet_worker, start: [1, 2], hardware: mock, tag: 1}
      - {name: c1, type: charger, start: [5, 1], hardware: mock, tag: 2}
"""


@pytest.fixture
def team():
    return parse_scenario_text(SCENARIO, "m.yaml").teams[0]


def by_id(array):
    return {m.id: m for m in array.markers}


def xy(point):
    return (round(point.x, 3), round(point.y, 3))


def test_every_marker_is_in_the_team_workspace_frame_with_unique_ids(team):
    array = workspace_markers(team)
    assert {m.header.frame_id for m in array.markers} == {"team1/workspace"}
    assert {m.ns for m in array.markers} == {"team1"}
    assert len(by_id(array)) == len(array.markers)


def test_grid_lines_bound_every_cell(team):
    grid = by_id(workspace_markers(team))[0]
    assert grid.type == Marker.LINE_LIST
    assert len(grid.points) == 2 * ((5 + 1) + (3 + 1))
    assert max(p.x for p in grid.points) == pytest.approx(2.5)
    assert max(p.y for p in grid.points) == pytest.approx(1.5)


def test_obstacles_sit_on_their_cells_and_perceived_ones_apart(team):
    markers = by_id(workspace_markers(team, frozenset({(3, 2), (4, 3)})))
    assert [xy(p) for p in markers[2].points] == [(1.25, 0.75)]
    assert [xy(p) for p in markers[3].points] == [(1.75, 1.25)]    # (3, 2) is static already
    assert [xy(p) for p in markers[1].points] == [(0.25, 0.25)]    # pit stop


def test_no_perceived_obstacles_deletes_that_marker(team):
    assert by_id(workspace_markers(team))[3].action == Marker.DELETE


def test_robots_are_drawn_at_their_start_cells_with_their_names(team):
    markers = workspace_markers(team).markers
    bodies = [m for m in markers if m.type == Marker.CYLINDER]
    labels = {m.text: xy(m.pose.position) for m in markers if m.type == Marker.TEXT_VIEW_FACING}
    assert sorted(xy(b.pose.position) for b in bodies) == [(0.25, 0.75), (2.25, 0.25)]
    assert labels["w1"] == (0.25, 0.75) and labels["c1"] == (2.25, 0.25)
    assert labels["t1"] == (0.75, 1.575) and labels["t2"] == (1.75, 1.575)
    assert bodies[0].color != bodies[1].color      # one colour per robot type
