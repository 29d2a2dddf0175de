"""factory_monitoring.markers: one team's workspace, robots and planned paths, and the
transfers between pit stops."""
import pytest
from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker

from factory_monitoring.markers import (ARRIVED, IN_FLIGHT, PLAN_LABEL_ID, START_ALPHA,
                                        TransferState, path_markers, planned_paths,
                                        progress_marker, robot_markers, team_markers,
                                        transfer_markers, workspace_markers)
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


def test_robots_move_with_their_own_frames(team):
    markers = robot_markers(team)
    assert {m.header.frame_id for m in markers} == {"w1/base_link", "c1/base_link"}
    assert {m.ns for m in markers} == {"team1/robots"}
    assert all(m.frame_locked and m.header.stamp.is_zero() for m in markers)
    assert sorted(m.text for m in markers if m.type == Marker.TEXT_VIEW_FACING) == ["c1", "w1"]


def test_start_discs_are_pale_and_flat(team):
    discs = [m for m in workspace_markers(team).markers if m.type == Marker.CYLINDER]
    assert all(m.color.a == pytest.approx(START_ALPHA) and m.scale.z < 0.05 for m in discs)


def test_planned_paths_run_from_the_start_cell_through_every_move(team):
    actions = [{"t": 2, "robot": "w1", "action": "move", "to": [2, 3]},
               {"t": 0, "robot": "w1", "action": "move", "to": [2, 2]},
               {"t": 1, "robot": "w1", "action": "process", "toy": "t1", "stage": "cut"},
               {"t": 3, "robot": "borrowed:wet_worker:1", "action": "move", "to": [2, 1]}]
    assert planned_paths(team, actions) == {"w1": [(1, 2), (2, 2), (2, 3)],
                                            "borrowed:wet_worker:1": [(1, 1), (2, 1)]}
    markers = path_markers(team, actions)
    lines = [m for m in markers if m.type == Marker.LINE_STRIP]
    assert {m.ns for m in markers} == {"team1/paths"}
    assert [xy(p) for p in lines[1].points] == [(0.25, 0.75), (0.75, 0.75), (0.75, 1.25)]


def test_a_robot_that_no_longer_moves_gets_its_path_deleted(team):
    markers = path_markers(team, [], known=["w1"])
    assert [m.action for m in markers] == [Marker.DELETE, Marker.DELETE]


def test_team_markers_put_everything_in_one_array(team):
    array = team_markers(team, actions=[{"t": 0, "robot": "w1", "action": "move",
                                         "to": [2, 2]}])
    assert {m.ns for m in array.markers} == {"team1", "team1/robots", "team1/paths"}
    ids = [(m.ns, m.id) for m in array.markers]
    assert len(ids) == len(set(ids))


def test_transfers_are_arrows_between_pit_stops_orange_until_they_arrive():
    stops = {"a": Point(0.25, 0.25, 0.0), "b": Point(3.25, 0.25, 0.0)}
    flying = transfer_markers([TransferState("w2", "a", "b", "in_transit", 4)], stops).markers
    arrow, label = flying
    assert arrow.type == Marker.ARROW and arrow.header.frame_id == "map"
    assert [(p.x, p.y) for p in arrow.points] == [(0.25, 0.25), (3.25, 0.25)]
    assert arrow.color.r == IN_FLIGHT.r and "in transit" in label.text
    done = transfer_markers([TransferState("w2", "a", "b", "robot_arrived", 4),
                             TransferState("w3", "a", "x", "in_transit", 4)], stops).markers
    assert len(done) == 2                       # the transfer to an unknown pit stop is left out
    assert done[0].color.r == ARRIVED.r and done[1].text == "w2: a -> b (arrived)"
    assert done[0].scale.x < arrow.scale.x


def plan_label_text(array):
    return {(m.ns, m.id): m for m in array.markers}[("team1", PLAN_LABEL_ID)].text


def test_the_plan_label_says_whether_the_cost_is_proven_or_capped(team):
    assert plan_label_text(team_markers(team)) == "team1: no plan yet"
    proven = {"makespan": 12, "cost": {"actions": 23}, "optimal": True, "actions": []}
    assert plan_label_text(team_markers(team, plan=proven)) == \
        "team1: plan makespan 12, actions 23 (proven optimal)"
    capped = {"makespan": 12, "cost": {"actions": 66}, "optimal": False,
              "cost_bound": {"actions": 47}, "cost_gap": {"actions": 0.288},
              "cost_cap_s": 60.0, "actions": []}
    assert plan_label_text(team_markers(team, plan=capped)) == \
        "team1: plan makespan 12, actions 66 (cost search capped at 60 s; bound 47, gap 29 %)"


def test_the_mediators_progress_is_one_text_in_map():
    from factory_planning.coordination_progress import Snapshot
    marker = progress_marker(Snapshot(phase="searching", horizon=19, lowest=18, highest=20,
                                      questions=57, elapsed_s=14.0))
    assert (marker.ns, marker.header.frame_id, marker.type) == \
        ("coordination", "map", Marker.TEXT_VIEW_FACING)
    assert marker.text == ("mediator: trying global makespan L = 19 (open 18..20); 57 "
                           "question(s) answered (at 14 s)")
