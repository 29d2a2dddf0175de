"""The bring-up's side of validation that knows the hardware (issue 21): the run's tag list,
generated from the scenario into the launch directory and handed to every team's
ar_localization and mock camera, so tag ids outside the shipped list need no edit of the source
tree; the camera rule on tags worded as check-scenario words it; and a mock robot driving a
hardware mock that can do its type's actions."""
import os

import pytest
import roslaunch.config
import roslaunch.xmlloader
import yaml

from factory_bringup.factory_launch import (LaunchError, LaunchSettings, config_path,
                                            load_tag_mounts, tag_list_document, write_launch)
from factory_planning.scenario import (HARDWARE_KINDS, ScenarioError, camera_needs_tags,
                                       check_localization, parse_scenario_text)

# Two teams whose tags (100 .. 586) the shipped config/perception/tags.yaml does not list; robots
# of every hardware kind, west's two of the default kind, mock.
SCENARIO = """
factory: {name: far_tags, max_makespan: 8, transfer: {max_robots: {wet_worker: 1}, delay: 1}}
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
  charger: {exchangeable: false, can: [charge]}
teams:
  - name: east
    stages: [cut]
    workspace: {size: [3, 2], pit_stop: [1, 1], origin: [2.0, 0.0, 0.0]}
    toys: [{id: e1, slot: 2}]
    robots:
      - {name: ew1, type: wet_worker, start: [1, 1], hardware: youbot, tag: 250}
      - {name: ec1, type: charger, start: [3, 1], hardware: nxt, tag: 586}
  - name: west
    stages: [cut]
    workspace: {size: [3, 2], pit_stop: [1, 1]}
    toys: [{id: w1, slot: 2}]
    robots:
      - {name: ww1, type: wet_worker, start: [1, 1], tag: 100}
      - {name: wc1, type: charger, start: [3, 1], tag: 300}
"""


def shipped_ids():
    with open(config_path("tags.yaml"), encoding="utf-8") as stream:
        return {t["id"] for t in yaml.safe_load(stream)["standalone_tags"]}


@pytest.fixture(scope="module")
def scenario():
    return parse_scenario_text(SCENARIO, "far_tags.yaml")


@pytest.fixture(scope="module")
def camera_config(scenario, tmp_path_factory):
    directory = tmp_path_factory.mktemp("far_tags")
    path = write_launch(str(directory), "far_tags.yaml", scenario, {})
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(path, config, verbose=False,
                                         argv=["roslaunch", "localization:=camera"])
    return directory, config


def test_the_scenarios_tags_are_not_in_the_shipped_list(scenario):
    # the premise: with the shipped list, ar_localization would stop FATAL on these robots
    tags = {r.tag for t in scenario.teams for r in t.robots}
    assert tags and not tags & shipped_ids()


def test_the_tag_list_has_every_robot_with_its_hardwares_mount(scenario):
    mounts = {"youbot": {"size": 0.1, "offset": [0.0, 0.0, 0.2, 0.0]},
              "nxt": {"size": 0.08, "offset": [0.01, 0.0, 0.1, 1.57]},
              "mock": {"size": 0.12, "offset": [0.0, 0.0, 0.12, 0.0]}}
    assert tag_list_document(scenario, mounts) == {"standalone_tags": [
        {"id": 100, "size": 0.12, "name": "ww1", "offset": [0.0, 0.0, 0.12, 0.0]},
        {"id": 250, "size": 0.1, "name": "ew1", "offset": [0.0, 0.0, 0.2, 0.0]},
        {"id": 300, "size": 0.12, "name": "wc1", "offset": [0.0, 0.0, 0.12, 0.0]},
        {"id": 586, "size": 0.08, "name": "ec1", "offset": [0.01, 0.0, 0.1, 1.57]}]}


def test_the_shipped_mounts_cover_every_hardware_kind_as_the_shipped_list_does():
    mounts = load_tag_mounts(config_path("tag_mounts.yaml"))
    assert set(mounts) == set(HARDWARE_KINDS)
    with open(config_path("tags.yaml"), encoding="utf-8") as stream:
        shipped = yaml.safe_load(stream)["standalone_tags"]
    # the shipped robots keep the mounts they had with the shipped list
    assert {(m["size"], tuple(m["offset"])) for m in mounts.values()} == \
        {(t["size"], tuple(t["offset"])) for t in shipped}


MOUNT = "{size: 0.12, offset: [0, 0, 0.12, 0]}"


@pytest.mark.parametrize("text, message", [
    (f"tag_mounts: {{mock: {MOUNT}, youbot: {MOUNT}}}", "tag_mounts.nxt: give"),
    (f"tag_mounts: {{mock: {MOUNT}, youbot: {{size: 3, offset: [0, 0, 0, 0]}}}}",
     "tag_mounts.youbot: give"),
    ("tag_mounts: [", "cannot read the tag mounts"),
])
def test_bad_tag_mounts_are_named(tmp_path, text, message):
    path = tmp_path / "tag_mounts.yaml"
    path.write_text(text)
    with pytest.raises(LaunchError, match=f"^{path}: .*{message}"):
        load_tag_mounts(str(path))


def test_ar_localization_and_the_mock_cameras_read_the_runs_tag_list(camera_config):
    directory, config = camera_config
    derived = os.path.join(str(directory), "tags.yaml")
    for team in ("east", "west"):
        assert config.params[f"/{team}/ar_localization/tags_file"].value == derived
        assert config.params[f"/{team}/overhead_camera/mock_overhead_camera/tags_file"].value \
            == derived
    with open(derived, encoding="utf-8") as stream:
        listed = {t["id"]: t["name"] for t in yaml.safe_load(stream)["standalone_tags"]}
    # every tag a camera may be told about is sized in it
    for team in ("east", "west"):
        prefix = f"/{team}/ar_localization/robot_tags/"
        for key in (k for k in config.params if k.startswith(prefix)):
            assert listed[config.params[key].value] == key[len(prefix):]


def test_camera_launch_alone_still_defaults_to_the_shipped_list():
    import rospkg
    packages = rospkg.RosPack()
    camera = os.path.join(packages.get_path("factory_bringup"), "launch", "includes",
                          "camera.launch")
    scenario = os.path.join(packages.get_path("factory_tests"), "scenarios",
                            "tiny_two_teams.yaml")
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(camera, config, verbose=False, argv=[
        "roslaunch", f"scenario:={scenario}", "team:=busy",
        f"camera:={config_path('overhead_camera_640x480.yaml')}",
        f"robot_tags:={config_path('tags.yaml')}"])
    assert config.params["/busy/ar_localization/tags_file"].value == config_path("tags.yaml")


def test_the_bring_up_refuses_untagged_robots_in_camera_mode_as_check_scenario_does():
    untagged = parse_scenario_text(SCENARIO.replace(", tag: 100", ""), "far_tags.yaml")
    with pytest.raises(ScenarioError) as by_check:
        check_localization(untagged, "camera")
    with pytest.raises(LaunchError) as by_launch:
        LaunchSettings(localization="camera", untagged=("ww1",)).check()
    assert str(by_launch.value) == camera_needs_tags(["ww1"])
    assert str(by_check.value) == f"far_tags.yaml: teams[1].robots[0].tag: {by_launch.value}"


def test_a_mock_robot_drives_a_hardware_mock_that_can_do_its_type(camera_config):
    _, config = camera_config
    nodes = {f"{n.namespace.rstrip('/')}/{n.name}": n for n in config.nodes}
    # the mock charger: a mock NXT brick and the NXT driver, which charges (a youBot cannot)
    assert "/wc1/mock_nxt_brick" in nodes and "/wc1/mock_youbot" not in nodes
    assert config.params["/wc1/driver/hardware"].value == "nxt"
    # the mock worker and the youBot: the youBot mock; the NXT charger: its brick
    assert "/ww1/mock_youbot" in nodes and config.params["/ww1/driver/hardware"].value == "youbot"
    assert "/ew1/mock_youbot" in nodes and "/ec1/mock_nxt_brick" in nodes
