"""The rviz layout (factory_monitoring.rviz_config) and the record list (topics): the shipped
config is the toy factory's, every display shows a recorded topic, the dock layout is a
QMainWindow state rviz can restore (no roscore, no display)."""
import os
import re
import struct

import pytest
import rospkg
import yaml

from factory_monitoring import topics
from factory_monitoring.bag import BagReport, ObstacleRecord
from factory_monitoring.rviz_config import (AR_VIEW_NAME, bag_layouts, display_topics,
                                            factory_rviz, factory_rviz_config, main_window_state,
                                            team_layouts)
from factory_planning.scenario import load_scenario

CONFIG = rospkg.RosPack().get_path("factory_config")
SHIPPED = os.path.join(CONFIG, "rviz", "factory.rviz")
TOY = os.path.join(CONFIG, "scenarios", "toy_factory.yaml")
FOUR = os.path.join(CONFIG, "scenarios", "four_teams.yaml")


def test_the_shipped_config_is_the_toy_factorys_layout():
    with open(SHIPPED, encoding="utf-8") as stream:
        shipped = stream.read()
    assert shipped == factory_rviz_config(load_scenario(TOY).teams), \
        "regenerate: rosrun factory_monitoring rviz_config config/scenarios/toy_factory.yaml " \
        "--out config/rviz/factory.rviz"


def test_every_team_has_its_displays_and_every_display_topic_is_recorded():
    config = yaml.safe_load(factory_rviz_config(load_scenario(FOUR).teams))
    shown = display_topics(config)
    teams = load_scenario(FOUR).team_names
    assert ("rviz/MarkerArray", topics.FACTORY_MARKERS) in shown
    for team in teams:
        assert ("rviz/Map", f"/{team}/obstacle_grid") in shown
        assert ("rviz/MarkerArray", f"/{team}/obstacle_markers") in shown
        assert ("rviz/Image", f"/{team}/ar_view_throttled") in shown
    assert len(shown) == 1 + 3 * len(teams)
    unrecorded = [topic for _, topic in shown if not topics.replayed(topic)]
    assert unrecorded == []
    assert config["Visualization Manager"]["Global Options"]["Fixed Frame"] == "map"


def test_the_view_holds_every_workspace():
    scenario = load_scenario(TOY)
    view = factory_rviz(team_layouts(scenario.teams))["Visualization Manager"]["Views"]["Current"]
    assert view["Class"] == "rviz/TopDownOrtho"
    corners = [p for layout in team_layouts(scenario.teams) for p in layout.corners]
    xs = [p[0] for p in corners]
    assert view["X"] == pytest.approx((min(xs) + max(xs)) / 2, abs=1e-3)
    width_px = (max(xs) - min(xs)) * view["Scale"]
    assert 300 < width_px < 700          # fills most of the render panel between the docks


def test_layouts_from_a_bag_come_from_its_workspace_frames_and_grids():
    report = BagReport(path="b", duration_s=0.0, messages=0)
    report.workspaces = {"b": (2.0, 0.0, 0.0), "a": (0.0, 0.0, 0.0)}
    report.obstacles = {"a": [ObstacleRecord(0.0, 3, 2, 0.5, frozenset(), frozenset())]}
    layouts = bag_layouts(report)
    assert [layout.name for layout in layouts] == ["a", "b"]
    assert max(p[0] for p in layouts[0].corners) == pytest.approx(1.5)
    assert max(p[1] for p in layouts[0].corners) == pytest.approx(1.0)


def read_state(hex_state):
    """Parses the QMainWindow state the generator writes: dock areas with their items."""
    data = bytes.fromhex(hex_state)
    offset = 0

    def take(fmt):
        nonlocal offset
        values = struct.unpack_from(fmt, data, offset)
        offset += struct.calcsize(fmt)
        return values

    assert take(">ii") == (0xFF, 0)
    marker, count = take(">Bi")
    assert marker == 0xFD
    areas = {}
    for _ in range(count):
        area, width, height = take(">iii")
        (kind,) = take(">B")
        if kind == 0xFA:
            take(">i")
        _, items = take(">Bi")
        names = []
        for _ in range(items):
            assert take(">B") == (0xFB,)
            (length,) = take(">I")
            names.append(data[offset:offset + length].decode("utf-16-be"))
            offset += length
            flags, pos, size, _, _ = take(">Biiii")
            assert flags == 1 and size > 0
        areas[area] = (width, height, kind == 0xFA, names)
    take(">ii")
    take(">iiii")
    assert data[offset:].hex().startswith("fc00000001")
    return areas


def test_docks_are_displays_left_ar_views_right_time_below():
    views = [AR_VIEW_NAME.format(team=t) for t in ("team1", "team2")]
    areas = read_state(main_window_state(views))
    assert areas[0][3] == ["Displays"] and areas[3][3] == ["Time"]
    assert areas[1][3] == views and not areas[1][2]
    many = [AR_VIEW_NAME.format(team=f"t{i}") for i in range(5)]
    assert read_state(main_window_state(many))[1][2]        # more than 3: tabs
    assert 1 not in read_state(main_window_state([]))        # no teams: no right dock


def test_the_shipped_state_names_the_shipped_ar_views():
    with open(SHIPPED, encoding="utf-8") as stream:
        config = yaml.safe_load(stream)
    areas = read_state(config["Window Geometry"]["QMainWindow State"])
    image_names = [d["Name"] for group in config["Visualization Manager"]["Displays"]
                   if group["Class"] == "rviz/Group" for d in group["Displays"]
                   if d["Class"] == "rviz/Image"]
    assert areas[1][3] == image_names == ["team1 AR view", "team2 AR view"]


@pytest.mark.parametrize("topic", [
    "/mediator/plan", "/mediator/status", "/transfer_events", "/factory/markers", "/tf",
    "/tf_static", "/rosout_agg", "/team1/plan", "/team_2/execution/status",
    "/team1/robot_poses", "/team1/obstacles", "/team1/obstacle_grid", "/team1/obstacle_markers",
    "/team1/tag_detections", "/team1/ar_view_throttled/compressed"])
def test_the_record_list_keeps_what_the_report_and_a_replay_need(topic):
    assert topics.recorded(topic)


@pytest.mark.parametrize("topic", ["/w1/cmd_vel", "/team1/ar_view", "/team1/kinect/depth/points",
                                   "/team1/ar_view_throttled", "/team1/overhead_camera/image_raw",
                                   "/team1/plan/extra", "/Team1/plan", "/clock"])
def test_the_record_list_leaves_out_raw_sensor_and_command_streams(topic):
    assert not topics.recorded(topic)


def test_the_record_regex_is_one_rosbag_regex():
    regex = topics.record_regex()
    re.compile(regex)
    assert "'" not in regex and " " not in regex      # it goes through a launch file's args
