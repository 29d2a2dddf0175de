"""The launch file of one factory, generated from its scenario (roslaunch has no loops): one
`includes/team.launch` per team, one `includes/robot.launch` per robot, the transport, the
transfer markers and the mediator, each placed on its team's computer by `<machine>` tags from
a machines file. roslaunch reads the result like any launch file, so `roslaunch --nodes`,
`--dump-params` and `roslaunch-check` see every node of the factory. The options (hardware,
respawn, output, launch_prefix, ...) are the file's args, checked when roslaunch parses it.

`rosrun factory_bringup generate_launch SCENARIO --out DIR [--machines FILE]` writes it;
`factory.launch` does the same while roslaunch parses it and includes the result. Beside
`generated.launch` the directory holds the floor files (every workspace's geometry for the
drivers, each team's own for its executor) and `factory.rviz`. roslaunch reads the launch and
YAML files when it parses, rviz reads its config when it starts.

Privacy (docs/security.md): the generated file names the scenario, but no parameter holds its
path; each team node is given only its own team's share (`cogfactory view SCENARIO --team
TEAM`, written beside the launch file as `share_team_<team>.yaml` and read by roslaunch as
text), the mediator the public part (`share_mediator.yaml`). Only the robots' drivers get
workspace geometry of other teams (cell size, origin and grid size: a lent robot works in the
borrower's cells); the transport and the transfer markers find pit stops from the teams' tf
frames `<team>/pit_stop`.

Overhead cameras (`localization:=camera`, docs/perception.md): each team.launch then includes
its camera and ar_localization, which becomes the one source of tf `map -> <robot>/base_link`
(the mocks' ground-truth tf is off, robot.launch), and the executors take `robot_poses`. The
floor files hold what they need, from the scenario and the cameras file only: each team's
camera YAML (`camera_<team>.yaml`: its entry of the cameras file, or on mock hardware a camera
placed straight above the workspace), `robot_tags_<team>.yaml` (the tags of the robots that
can stand in that team's workspace: its own and the other teams' exchangeable ones),
`robot_tags_all.yaml` (every robot's tag, for the mock cameras, which draw the world),
`tags.yaml` (the run's tag list: each robot's tag id and name with the size and mount of its
hardware kind from config/perception/tag_mounts.yaml, so any id works unedited) and
`slots.yaml` (each robot's own spot in a shared pit stop, so that no tag hides another; the
transport's ~slots, the drivers' ~pit_stop_slot). What localization:=camera would lack (a robot
without a tag, a team without a camera in the file on real hardware) is refused when roslaunch
parses the file, in one line.

ROS-free: tested without a roscore.
"""
from __future__ import annotations

import math
import os
import shutil
import textwrap
import time
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import yaml

from factory_bringup.machines import MEDIATOR, Machine
from factory_planning.backends import mock_stand_in, type_actions
from factory_planning.commands.view import shares
from factory_planning.scenario import (HARDWARE_KINDS, Scenario, Team, camera_needs_tags,
                                       untagged_robots)

HARDWARE = ("mock", "real")
LOCALIZATIONS = ("ground_truth", "camera")
OUTPUTS = ("", "screen", "log")
INCLUDES = "$(find factory_bringup)/launch/includes"
# not factory.launch: `roslaunch PACKAGE FILE` finds launch files by name inside a package
LAUNCH_NAME = "generated.launch"
RVIZ_NAME = "factory.rviz"
# factory.launch writes one directory per scenario and machines file; one not written for
# this long is removed (--prune): roslaunch needs it only while it parses, rviz while it starts.
PRUNE_AGE_S = 24 * 3600.0
# Cameras: the mock calibration (factory_config/perception) a placed camera uses, and the
# highest tag above the floor its placement allows for [m].
MOCK_CALIBRATION = "overhead_camera_640x480.yaml"
# ... and for floors where it would show the tags smaller than MIN_TAG_PX (at full resolution:
# ar_localization finds quads at half of it, quad_decimate 2).
MOCK_CALIBRATION_LARGE = "overhead_camera_1280x960.yaml"
MIN_TAG_PX = 20.0
TAG_MOUNTS = "tag_mounts.yaml"       # the tag mount per hardware kind (the run's tag list)
TAG_HEIGHT = 0.15
# Parking spots in a shared pit stop: a tag's footprint is its black square (the shipped tags
# are 12 cm, config/perception/tags.yaml) with tag36h11's white border (10 bits for 8), turned
# any way (its diagonal), so spots this far apart never let one tag cover another; a parked
# robot keeps PARK_MARGIN_M from its cell's edge (driving error: the executor and the drivers
# want it inside its cell).
TAG_EDGE_M = 0.12
TAG_PITCH_M = TAG_EDGE_M * 10 / 8 * math.sqrt(2)
PARK_MARGIN_M = 0.03
CAMERA_KEYS = ("camera_pose", "camera_info_url")
KINECT_KEY = "kinect_pose"     # a team's Kinect mounting in the cameras file (optional)


class LaunchError(Exception):
    """An option that cannot make a launch file (one line for the operator)."""


@dataclass(frozen=True)
class LaunchSettings:
    """The options of a factory launch (the generated file's args, checked by
    `generate_launch --check-options` so a bad value stops roslaunch before anything starts)."""
    hardware: str = "mock"            # mock | real robot backends
    jobs: int = 1                     # planner worker processes per team
    execute: bool = True              # run the plan on robots (false: plan only)
    transport_delay: float = 1.0      # [s] mock transport, pit stop to pit stop
    wait_for_teams: float = 60.0      # [s] the mediator waits for every team's services
    respawn: bool = True              # restart the nodes that die (not the robot mocks)
    output: str = ""                  # screen | log for every node; empty: each node's own
    launch_prefix: str = ""           # e.g. "nice -n 5"; prefixed to every factory node
    markers: bool = True              # rviz markers (plan_markers, transfer_markers)
    perception: bool = False          # Kinect obstacle detection per team (docs/perception.md)
    localization: str = "ground_truth"    # ground_truth (the mocks' tf) | camera (ar_localization)
    # Facts of the generated file, not args: robots without a `tag:` and teams whose camera was
    # placed (no entry in the cameras file). localization:=camera is refused with either.
    untagged: Tuple[str, ...] = ()
    placed_cameras: Tuple[str, ...] = ()
    # teams whose floor no mock Kinect mounting sees whole, and that the cameras file gives no
    # kinect_pose: perception:=true on mock hardware is refused with them
    unseen_floors: Tuple[str, ...] = ()
    # why the cameras cannot localise every robot ("" when they can): pit stops too small to
    # keep the tags apart (pit_stop_slots), a placed mock camera too high to read them
    # (placed_camera); localization:=camera is refused with it
    camera_problem: str = ""

    def check(self) -> None:
        if self.hardware not in HARDWARE:
            raise LaunchError(f"hardware:={self.hardware}: use one of {', '.join(HARDWARE)}")
        if isinstance(self.jobs, bool) or not isinstance(self.jobs, int) or self.jobs < 1:
            raise LaunchError(f"jobs:={self.jobs}: use a whole number >= 1")
        if self.transport_delay < 0:
            raise LaunchError(f"transport_delay:={self.transport_delay:g}: use a number of "
                              "seconds >= 0")
        if self.wait_for_teams <= 0:
            raise LaunchError(f"wait_for_teams:={self.wait_for_teams:g}: use a number of "
                              "seconds > 0")
        if self.output not in OUTPUTS:
            raise LaunchError(f"output:={self.output}: use screen, log or nothing (each "
                              "node's own)")
        if self.localization not in LOCALIZATIONS:
            raise LaunchError(f"localization:={self.localization}: use one of "
                              f"{', '.join(LOCALIZATIONS)}")
        if self.localization == "camera" and self.untagged:
            raise LaunchError(camera_needs_tags(self.untagged))     # as check-scenario
        if self.localization == "camera" and self.camera_problem:
            raise LaunchError(f"localization:=camera: {self.camera_problem}")
        if self.perception and self.hardware == "mock" and self.unseen_floors:
            raise LaunchError(
                f"perception:=true: no Kinect mounting sees the whole floor of "
                f"{', '.join(self.unseen_floors)} within the Kinect's range (about 3.6 x 2.6 m "
                "at most); give each such team a kinect_pose in cameras:=FILE "
                "(config/perception/cameras_example.yaml) or use smaller cells")
        if self.localization == "camera" and self.hardware == "real" and self.placed_cameras:
            raise LaunchError(
                f"hardware:=real localization:=camera: no camera for "
                f"{', '.join(self.placed_cameras)} in the cameras file; give cameras:=FILE with "
                "each team's camera_pose (calibrate_camera prints it), camera_info_url and "
                "device (config/perception/cameras_example.yaml)")


@dataclass
class FloorFiles:
    """Paths of the floor files written beside the launch file."""
    workspaces: str                                   # every workspace (drivers)
    team_workspaces: Dict[str, str] = field(default_factory=dict)   # a team's own (executor)
    # the cameras' (written when every robot has a tag; localization:=camera is refused else)
    slots: str = ""                                   # the transport's parking spots
    robot_tags_all: str = ""                          # every robot's tag (mock cameras)
    tags: str = ""                                    # the run's tag list (tag_list_document)
    robot_tags: Dict[str, str] = field(default_factory=dict)    # what a team's camera may see
    cameras: Dict[str, str] = field(default_factory=dict)       # a team's camera YAML
    # a team's Kinect mounting (kinect_pose): from the cameras file, else placed for the mock
    kinects: Dict[str, str] = field(default_factory=dict)
    given_kinects: Tuple[str, ...] = ()                         # teams the cameras file gives
    # the shares of the scenario (`cogfactory view`): a file per team and the mediator's, read
    # by roslaunch as text (no process per node at parse time: docs/benchmarks.md)
    team_shares: Dict[str, str] = field(default_factory=dict)
    mediator_share: str = ""


def workspace_geometry(team: Team) -> Dict:
    ws = team.workspace
    return {"cell_size": float(ws.cell_size), "origin": [float(v) for v in ws.origin],
            "size": [ws.width, ws.height]}


def executor_floor(team: Team) -> Dict:
    """A team's own floor file, for its executor: its geometry, its pit stop (where a borrowed
    robot stands when it arrives), its toys' line cells (with the pit stop, kept free of
    perceived obstacles as the team planner keeps them) and the battery capacities of its
    robots and, per type, of the robots it may borrow (the planner's rule:
    `Team.type_capacities`)."""
    document: Dict = {"workspaces": {team.name: workspace_geometry(team)},
                      "pit_stop": list(team.workspace.pit_stop),
                      "line_cells": [list(c) for c in sorted(
                          {tuple(team.workspace.line_cell(toy.slot)) for toy in team.toys})]}
    batteries = {r.name: r.battery for r in team.robots if r.battery is not None}
    if batteries:
        document["batteries"] = batteries
        document["borrowed_batteries"] = team.type_capacities()
    return document


def load_cameras(path: str, team_names: Sequence[str]) -> Dict[str, Dict]:
    """The floor's cameras file (one entry per team: camera_pose, camera_info_url, and for
    camera_node device, width, height, fps); raises LaunchError naming the file and the key."""
    try:
        with open(path, encoding="utf-8") as stream:
            given = yaml.safe_load(stream) or {}
    except OSError as err:
        raise LaunchError(f"{path}: cannot read the cameras file ({err.strerror})") from None
    except yaml.YAMLError as err:
        raise LaunchError(f"{path}: not YAML: {str(err).splitlines()[0]}") from None
    if not isinstance(given, dict):
        raise LaunchError(f"{path}: expected one entry per team, <team>: {{camera_pose, "
                          "camera_info_url, ...}} (config/perception/cameras_example.yaml)")
    for team, entry in given.items():
        if team not in team_names:
            raise LaunchError(f"{path}: {team}: unknown team; the scenario's teams are "
                              f"{', '.join(team_names)}")
        if not isinstance(entry, dict) or not (set(CAMERA_KEYS) <= set(entry)
                                               or set(entry) == {KINECT_KEY}):
            raise LaunchError(f"{path}: {team}: needs camera_pose: [x, y, z, roll, pitch, yaw] "
                              f"and camera_info_url (or only {KINECT_KEY})")
        for key in ("camera_pose", KINECT_KEY):
            pose = entry.get(key, [0.0] * 6)
            if not isinstance(pose, list) or len(pose) != 6 or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                    for v in pose):
                raise LaunchError(f"{path}: {team}.{key}: {pose!r}: give six numbers "
                                  "[x, y, z, roll, pitch, yaw] (m, rad)")
    return given


def has_camera(cameras: Dict[str, Dict], team: str) -> bool:
    """Whether the cameras file gives the team's overhead camera (not only its Kinect)."""
    return "camera_pose" in cameras.get(team, {})


def kinect_documents(scenario: Scenario, cameras: Dict[str, Dict]) -> Dict[str, Dict]:
    """Each team's Kinect mounting file `kinect_<team>.yaml` ({kinect_pose}): the cameras
    file's, else where a mock Kinect sees the whole floor (none for a floor too large)."""
    from factory_hardware_mocks.kinect_sim import default_body_pose
    documents = {}
    for team in scenario.teams:
        pose = cameras.get(team.name, {}).get(KINECT_KEY)
        if pose is None:
            ws = team.workspace
            try:
                pose = list(default_body_pose(ws.width * ws.cell_size, ws.height * ws.cell_size))
            except ValueError:
                continue
        documents[f"kinect_{team.name}.yaml"] = {KINECT_KEY: [float(v) for v in pose]}
    return documents


def mock_camera_pose(team: Team, calibration: Dict) -> List[float]:
    """[x, y, z, roll, pitch, yaw] of a camera straight above the workspace's centre (image top
    towards the workspace's +y), high enough that the grid and half a cell around it are in
    view at tag height."""
    ws = team.workspace
    k = calibration["camera_matrix"]["data"]
    width, height = float(calibration["image_width"]), float(calibration["image_height"])
    span_x = ws.width * ws.cell_size + ws.cell_size
    span_y = ws.height * ws.cell_size + ws.cell_size
    z = max(span_x * k[0] / width, span_y * k[4] / height) + TAG_HEIGHT
    x, y = ws.to_map((ws.width * ws.cell_size / 2, ws.height * ws.cell_size / 2))
    return [round(x, 4), round(y, 4), round(z, 3),
            0.0, round(math.pi / 2, 6), round(ws.origin[2] + math.pi / 2, 6)]


def mock_calibration(name: str = MOCK_CALIBRATION) -> Dict:
    with open(config_path(name), encoding="utf-8") as stream:
        return yaml.safe_load(stream)


def tag_pixels(team: Team, calibration: Dict, tag_edge_m: float) -> float:
    """How wide [px] a tag of `tag_edge_m` at the highest tag height looks to the camera
    mock_camera_pose places over the team's workspace with `calibration`."""
    z = mock_camera_pose(team, calibration)[2]
    return tag_edge_m * calibration["camera_matrix"]["data"][0] / (z - TAG_HEIGHT)


def smallest_tag(scenario: Scenario, team: Team, mounts: Dict[str, Dict]) -> float:
    """The edge [m] of the smallest tag the team's camera must read: its robots' and the other
    teams' exchangeable ones' (the tag mount of each robot's hardware kind)."""
    exchangeable = {n for n, rt in scenario.robot_types.items() if rt.exchangeable}
    return min(float(mounts[r.hardware]["size"]) for t in scenario.teams for r in t.robots
               if t.name == team.name or r.type in exchangeable)


def placed_camera(team: Team, tag_edge_m: float) -> Tuple[Optional[Dict], str]:
    """The camera entry of a team without one in the cameras file: straight above its
    workspace, the 640x480 mock calibration, or the 1280x960 one where that shows the tags
    smaller than MIN_TAG_PX; None and why when neither shows them that large."""
    for name in (MOCK_CALIBRATION, MOCK_CALIBRATION_LARGE):
        calibration = mock_calibration(name)
        if tag_pixels(team, calibration, tag_edge_m) >= MIN_TAG_PX:
            return {"camera_pose": mock_camera_pose(team, calibration),
                    "camera_info_url": f"package://factory_config/perception/{name}"}, ""
    return None, (f"{team.name}'s placed mock camera would show its {tag_edge_m:g} m tags "
                  f"{tag_pixels(team, calibration, tag_edge_m):.0f} px wide (at least "
                  f"{MIN_TAG_PX:g} needed, at 1280x960) over its floor; give its camera in "
                  "cameras:=FILE or use smaller cells")


def config_path(name: str) -> str:
    """A file of factory_config/perception."""
    import rospkg     # only here: the rest of the module needs no ROS package path
    return os.path.join(rospkg.RosPack().get_path("factory_config"), "perception", name)


def load_tag_mounts(path: str) -> Dict[str, Dict]:
    """The tag mount per hardware kind (config/perception/tag_mounts.yaml), checked: raises
    LaunchError naming the file and the key."""
    try:
        with open(path, encoding="utf-8") as stream:
            mounts = (yaml.safe_load(stream) or {}).get("tag_mounts")
    except (OSError, yaml.YAMLError, AttributeError) as err:
        raise LaunchError(f"{path}: cannot read the tag mounts ({err}); restore "
                          "config/perception/tag_mounts.yaml") from None
    for kind in HARDWARE_KINDS:
        mount = mounts.get(kind) if isinstance(mounts, dict) else None
        size = mount.get("size") if isinstance(mount, dict) else None
        offset = mount.get("offset") if isinstance(mount, dict) else None
        if not (_finite(size) and 0 < size < 2 and isinstance(offset, list) and len(offset) == 4
                and all(_finite(v) for v in offset)):
            raise LaunchError(f"{path}: tag_mounts.{kind}: give {{size: EDGE (m, 0..2), offset: "
                              f"[x, y, z, yaw] (m, rad)}}, found {mount!r}")
    return mounts


def _finite(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def tag_list_document(scenario: Scenario, mounts: Dict[str, Dict]) -> Dict:
    """The run's tag list (the format of config/perception/tags.yaml): every robot's `tag:` id
    and name, with the mount of its hardware kind, so no scenario needs the shipped list
    edited (ar_localization and the mock cameras refuse a tag it does not size)."""
    robots = sorted((r for t in scenario.teams for r in t.robots), key=lambda r: r.tag)
    return {"standalone_tags": [
        {"id": int(r.tag), "size": float(mounts[r.hardware]["size"]), "name": r.name,
         "offset": [float(v) for v in mounts[r.hardware]["offset"]]} for r in robots]}


def parking_spots(cell_size: float) -> List[Tuple[float, float]]:
    """The spots of a pit stop cell [m from its centre], nearest the centre first: a square grid
    as wide as the cell less PARK_MARGIN_M on each side, spots at least TAG_PITCH_M apart."""
    span = cell_size - 2 * PARK_MARGIN_M
    n = max(1, int(span / TAG_PITCH_M + 1e-9) + 1)
    offsets = [0.0] if n == 1 else [-span / 2 + i * span / (n - 1) for i in range(n)]
    spots = [(round(x, 4) + 0.0, round(y, 4) + 0.0) for x in offsets for y in offsets]
    return sorted(spots, key=lambda p: (round(math.hypot(*p), 6), p))


def pit_stop_slots(scenario: Scenario) -> Tuple[Dict[str, Tuple[float, float]], str]:
    """Each robot's own spot [m] in any pit stop (its frame), so that an overhead camera sees
    every tag, and "" — or, where the pit stops are too small for that, no spots and one line
    saying why. Robots that may stand in one pit stop at once get different spots: an
    exchangeable robot may visit any team, so those take spots of their own; a team's other
    robots stay home and share the spots left with the other teams' stay-at-home robots."""
    cell = min(t.workspace.cell_size for t in scenario.teams)
    spots = parking_spots(cell)
    exchangeable = {name for name, rt in scenario.robot_types.items() if rt.exchangeable}
    visitors = [r.name for t in scenario.teams for r in t.robots if r.type in exchangeable]
    slots = {name: spots[i] for i, name in enumerate(visitors[:len(spots)])}
    needed = len(visitors)
    for team in scenario.teams:
        home = [r.name for r in team.robots if r.type not in exchangeable]
        needed = max(needed, len(visitors) + len(home))
        for i, name in enumerate(home):
            if len(visitors) + i < len(spots):
                slots[name] = spots[len(visitors) + i]
    if needed > len(spots):
        return {}, (f"up to {needed} robots may stand in one pit stop at once ("
                    f"{len(visitors)} exchangeable robots visit any team), but a pit stop of "
                    f"{cell:g} m shows only {len(spots)} tags of {TAG_EDGE_M:g} m apart; use "
                    f"cells of at least {min_cell_for(needed):g} m or fewer robots")
    return slots, ""


def min_cell_for(robots: int) -> float:
    """The smallest cell [m, in 5 cm steps] whose pit stop shows `robots` tags apart."""
    cell = 0.05
    while len(parking_spots(cell)) < robots:
        cell = round(cell + 0.05, 2)
    return cell


def camera_documents(scenario: Scenario, cameras: Dict[str, Dict]) -> Dict[str, Dict]:
    """The cameras' floor files by file name (none if a robot has no tag)."""
    if untagged_robots(scenario):
        return {}
    robots = [r for t in scenario.teams for r in t.robots]
    # The mock cameras draw the world: every robot. A team's ar_localization names only the
    # robots that can stand in its workspace: its own and the other teams' exchangeable ones
    # (whose names leave their team anyway when they are lent; docs/security.md).
    exchangeable = {name for name, rt in scenario.robot_types.items() if rt.exchangeable}
    documents = {"robot_tags_all.yaml": {"robot_tags": {r.name: int(r.tag) for r in robots}},
                 "tags.yaml": tag_list_document(scenario,
                                                load_tag_mounts(config_path(TAG_MOUNTS))),
                 "slots.yaml": {"slots": {name: list(slot) for name, slot in
                                          pit_stop_slots(scenario)[0].items()}}}
    mounts = load_tag_mounts(config_path(TAG_MOUNTS))
    for team in scenario.teams:
        documents[f"robot_tags_{team.name}.yaml"] = {"robot_tags": {
            r.name: int(r.tag) for t in scenario.teams for r in t.robots
            if t.name == team.name or r.type in exchangeable}}
        entry = {k: v for k, v in cameras.get(team.name, {}).items() if k != KINECT_KEY}
        if not entry:
            entry, _ = placed_camera(team, smallest_tag(scenario, team, mounts))
            if entry is None:
                continue                # localization:=camera is refused (camera_refusal)
        documents[f"camera_{team.name}.yaml"] = entry
    return documents


def floor_documents(scenario: Scenario, cameras: Optional[Dict[str, Dict]] = None
                    ) -> Dict[str, Dict]:
    """The floor files' contents by file name."""
    documents = {
        "workspaces.yaml": {"workspaces": {t.name: workspace_geometry(t) for t in scenario.teams}},
    }
    for team in scenario.teams:
        documents[f"workspace_{team.name}.yaml"] = executor_floor(team)
    documents.update(camera_documents(scenario, cameras or {}))
    documents.update(kinect_documents(scenario, cameras or {}))
    return documents


def floor_files(directory: str, scenario: Scenario, documents: Dict[str, Dict],
                cameras: Optional[Dict[str, Dict]] = None) -> FloorFiles:
    """The paths of the floor files `documents` (floor_documents) in `directory`."""
    files = FloorFiles(
        workspaces=os.path.join(directory, "workspaces.yaml"),
        team_workspaces={t.name: os.path.join(directory, f"workspace_{t.name}.yaml")
                         for t in scenario.teams},
        team_shares={t.name: os.path.join(directory, f"share_team_{t.name}.yaml")
                     for t in scenario.teams},
        mediator_share=os.path.join(directory, "share_mediator.yaml"))
    if not untagged_robots(scenario):
        files.slots = os.path.join(directory, "slots.yaml")
        files.robot_tags_all = os.path.join(directory, "robot_tags_all.yaml")
        files.tags = os.path.join(directory, "tags.yaml")
        for team in scenario.teams:
            files.robot_tags[team.name] = os.path.join(directory, f"robot_tags_{team.name}.yaml")
            if f"camera_{team.name}.yaml" in documents:
                files.cameras[team.name] = os.path.join(directory, f"camera_{team.name}.yaml")
    for team in scenario.teams:
        if f"kinect_{team.name}.yaml" in documents:
            files.kinects[team.name] = os.path.join(directory, f"kinect_{team.name}.yaml")
    files.given_kinects = tuple(t for t, entry in (cameras or {}).items() if KINECT_KEY in entry)
    return files


def arg_text(value) -> str:
    """A value as a launch file writes it (true/false, 1.5, text)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


# The args of the generated file: its options, with the defaults of LaunchSettings and what
# each does. Its content depends only on the scenario, the machines file and the cameras file, so
# factory.launch can write it to a path named after those, where roslaunch's tools find it again.
ARGS = (
    ("hardware", "mock | real: robot backends"),
    ("jobs", "planner worker processes per team"),
    ("execute", "run the plan on the robots (false: plan only, no robots)"),
    ("transport_delay", "[s] mock transport, pit stop to pit stop"),
    ("wait_for_teams", "[s] the mediator waits for every team's services"),
    ("respawn", "restart nodes that die: planners, executors, workspace publishers, markers, "
                "drivers, the mediator, the transport, obstacle detectors, cameras (not the robot "
                "mocks)"),
    ("output", "screen | log for every node; empty: each node's own"),
    ("launch_prefix", "prefixed to every factory node, e.g. nice -n 5"),
    ("markers", "rviz markers (plan_markers per team, transfer_markers)"),
    ("perception", "Kinect obstacle detection per team (includes/obstacle_detection.launch)"),
    ("localization", "who publishes tf map -> <robot>/base_link: ground_truth (the mocks; "
                     "nothing on real hardware) | camera (each team's overhead camera and "
                     "ar_localization, includes/camera.launch)"),
)
# Who publishes tf map -> <robot>/base_link: the generated file keeps it as /factory/robot_tf
# and says it when roslaunch parses the file (generate_launch --check-options).
ROBOT_TF_CAMERA = "ar_localization per team (overhead cameras)"
ROBOT_TF_MOCK = "the mocks (ground truth)"
ROBOT_TF_NONE = "nothing: the drivers run on odometry (localization:=camera localises them)"
ROBOT_TF = (f"$(eval {ROBOT_TF_CAMERA!r} if localization == 'camera' else ({ROBOT_TF_MOCK!r} "
            f"if hardware == 'mock' else {ROBOT_TF_NONE!r}))")


def robot_tf_source(settings: LaunchSettings) -> str:
    """Who publishes tf map -> <robot>/base_link with these options (as ROBOT_TF)."""
    if settings.localization == "camera":
        return ROBOT_TF_CAMERA
    return ROBOT_TF_MOCK if settings.hardware == "mock" else ROBOT_TF_NONE


def _when_camera(camera_value: str, otherwise: str) -> str:
    """An arg value that depends on localization (quotes: one-line YAML lists and paths)."""
    return f"$(eval {camera_value!r} if localization == 'camera' else {otherwise!r})"


def _flow(values) -> str:
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"



class _Builder:
    """Appends elements to a `<launch>` tree."""

    def __init__(self) -> None:
        self.root = ElementTree.Element("launch")

    def comment(self, text: str, parent: Optional[ElementTree.Element] = None) -> None:
        # XML comments may not hold "--"; wrapped for reading
        lines = textwrap.wrap(text.replace("--", "- -"), width=92)
        (self.root if parent is None else parent).append(
            ElementTree.Comment(" " + "\n       ".join(lines) + " "))

    def element(self, tag: str, attributes: Dict[str, str]) -> ElementTree.Element:
        return ElementTree.SubElement(self.root, tag, attributes)

    def machine(self, machine: Machine) -> None:
        attributes = {"name": machine.name, "address": machine.host}
        if machine.user:
            attributes["user"] = machine.user
        if machine.env_loader:
            attributes["env-loader"] = machine.env_loader
        if machine.ssh_port != 22:
            attributes["ssh-port"] = str(machine.ssh_port)
        if machine.timeout is not None:
            attributes["timeout"] = arg_text(machine.timeout)
        self.element("machine", attributes)

    def include(self, name: str, args: Sequence[Tuple[str, object]], condition: str = "") -> None:
        attributes = {"file": f"{INCLUDES}/{name}"}
        if condition:
            attributes["if"] = condition
        element = self.element("include", attributes)
        for key, value in args:
            ElementTree.SubElement(element, "arg", {"name": key, "value": arg_text(value)})

    def text(self) -> str:
        ElementTree.indent(self.root, space="  ")
        return '<?xml version="1.0"?>\n' + ElementTree.tostring(self.root, encoding="unicode") \
            + "\n"


def camera_problem(scenario: Scenario, files: FloorFiles) -> str:
    """Why localization:=camera cannot work for this factory, or "" (LaunchSettings)."""
    if untagged_robots(scenario):
        return ""                       # refused for that already, naming the robots
    why = pit_stop_slots(scenario)[1]
    if why:
        return why
    blind = [t for t in scenario.team_names if t not in files.cameras]
    if blind:
        team = scenario.team(blind[0])
        return placed_camera(team, smallest_tag(
            scenario, team, load_tag_mounts(config_path(TAG_MOUNTS))))[1]
    return ""


def check_options_command(untagged: Sequence[str] = (), placed_cameras: Sequence[str] = (),
                          unseen_floors: Sequence[str] = (), camera_problem: str = "") -> str:
    """The parameter command of the generated file that checks its args at parse time (with
    the scenario's facts the options depend on)."""
    command = "rosrun factory_bringup generate_launch --check-options " + " ".join(
        f"--{name.replace('_', '-')} '$(arg {name})'" for name, _ in ARGS)
    if untagged:
        command += f" --untagged '{' '.join(untagged)}'"
    if placed_cameras:
        command += f" --placed-cameras '{' '.join(placed_cameras)}'"
    if unseen_floors:
        command += f" --unseen-floors '{' '.join(unseen_floors)}'"
    if camera_problem:
        command += f" --camera-problem '{camera_problem}'"
    return command


def launch_xml(scenario_file: str, scenario: Scenario, machines: Dict[str, Machine],
               files: FloorFiles, cameras: Optional[Dict[str, Dict]] = None) -> str:
    """The generated launch file (text). `machines` maps team names and `mediator` to their
    computers; anything not in it runs where roslaunch runs; `cameras` is the cameras file's
    content (teams not in it get a placed mock camera). Its options are args."""
    launch = _Builder()
    launch.comment(f"The factory {scenario.name} ({', '.join(scenario.team_names)}), generated "
                   f"by `rosrun factory_bringup generate_launch` from {scenario_file}. Do not "
                   "edit: regenerate it when the scenario, the machines file or the cameras file "
                   "changes. "
                   "roslaunch FILE [hardware:=real] [respawn:=true] ... (args below)")
    defaults = LaunchSettings()
    for name, meaning in ARGS:
        # doc: `roslaunch --ros-args` lists it
        launch.element("arg", {"name": name, "default": arg_text(getattr(defaults, name)),
                               "doc": meaning})
    # a bad option stops roslaunch here with one line, before anything starts
    placed_cameras = [t for t in scenario.team_names if not has_camera(cameras or {}, t)]
    unseen_floors = [t for t in scenario.team_names if t not in files.kinects]
    launch.element("param", {"name": "factory/options", "command": check_options_command(
        untagged_robots(scenario), placed_cameras, unseen_floors, camera_problem(scenario, files))})
    launch.element("param", {"name": "factory/robot_tf", "value": ROBOT_TF})
    for name in scenario.team_names + [MEDIATOR]:
        if name in machines:
            launch.machine(machines[name])

    def placed(name: str) -> List[Tuple[str, object]]:
        """The args every include takes: its machine (empty: local) and the node options."""
        return [("machine", machines[name].name if name in machines else ""),
                ("respawn", "$(arg respawn)"), ("output", "$(arg output)"),
                ("launch_prefix", "$(arg launch_prefix)")]

    for team in scenario.teams:
        where = f"on {machines[team.name].host}" if team.name in machines else "local"
        robots = ", ".join(f"{r.name} ({r.hardware})" for r in team.robots)
        launch.comment(f"team {team.name} ({where}): workspace, planner, markers, executor, "
                       f"perception, overhead camera; robots {robots}")
        launch.include("team.launch", [
            ("scenario", scenario_file), ("team", team.name), ("jobs", "$(arg jobs)"),
            ("markers", "$(arg markers)"), ("hardware", "$(arg hardware)"),
            ("execute", "$(arg execute)"), ("perception", "$(arg perception)"),
            ("step_duration", scenario.step_duration),
            ("workspaces", files.team_workspaces[team.name]),
            ("localization", "$(arg localization)"),
            ("camera", files.cameras.get(team.name, "")),
            ("robot_tags", files.robot_tags.get(team.name, "")),
            ("mock_robot_tags", files.robot_tags_all), ("tags", files.tags),
            ("share", files.team_shares[team.name]),
            # a given mounting serves both; a placed one only the mock (a real Kinect needs
            # its calibration): obstacle_detection.launch chooses, no path inside an $(eval)
            ("kinect_pose", files.kinects[team.name] if team.name in files.given_kinects
             else ""),
            ("placed_kinect_pose", "" if team.name in files.given_kinects
             else files.kinects.get(team.name, ""))]
            + placed(team.name))
        slots = pit_stop_slots(scenario)[0] if files.slots else {}
        for robot in team.robots:
            ws = team.workspace
            x, y, yaw = ws.cell_pose(robot.start)     # the start cell's centre
            pose = f"[{round(x, 6):g}, {round(y, 6):g}, {float(yaw):g}]"
            slot = slots.get(robot.name, (0.0, 0.0))
            spot = []
            if slot != (0.0, 0.0):
                # with the cameras, a robot parks on its own spot of a shared pit stop
                spot = [("pit_stop_slot", _when_camera(_flow(slot), "[0, 0]"))]
                if tuple(robot.start) == tuple(ws.pit_stop):
                    cx, cy = ws.cell_centre_local(robot.start)
                    sx, sy = ws.to_map((cx + slot[0], cy + slot[1]))
                    pose = _when_camera(_flow((round(sx, 6), round(sy, 6), float(yaw))), pose)
            launch.include("robot.launch", [
                ("robot", robot.name), ("team", team.name), ("kind", robot.hardware),
                ("mock_as", mock_stand_in(type_actions(scenario.robot_types[robot.type].can))),
                ("hardware", "$(arg hardware)"), ("initial_pose", pose),
                ("workspaces", files.workspaces), ("localization", "$(arg localization)"),
                # mock NXT: the pty link lives on the robot's computer, unique per launch
                ("link", f"/tmp/cogfactory_$(anon {robot.name}_nxt)")] + spot + placed(team.name),
                condition="$(arg execute)")
    launch.comment("the floor (where roslaunch runs): the mock transport of lent robots, the "
                   "transfer markers")
    # both find the pit stops from the teams' tf frames <team>/pit_stop (no team's data)
    transport = [("delay", "$(arg transport_delay)")]
    if files.slots:
        transport.append(("slots", _when_camera(files.slots, "")))
    launch.include("transport.launch", transport + placed(""),
                   condition="$(eval execute and hardware == 'mock')")
    launch.include("monitoring.launch", placed(""), condition="$(arg markers)")
    where = f"on {machines[MEDIATOR].host}" if MEDIATOR in machines else "local"
    launch.comment(f"the mediator ({where}): the public part of the scenario only")
    launch.include("mediator.launch", [("scenario", scenario_file),
                                       ("share", files.mediator_share),
                                       ("wait_for_teams", "$(arg wait_for_teams)")]
                   + placed(MEDIATOR))
    return launch.text()


def write_launch(directory: str, scenario_file: str, scenario: Scenario,
                 machines: Dict[str, Machine], rviz_text: Optional[str] = None,
                 cameras: Optional[Dict[str, Dict]] = None) -> str:
    """Writes generated.launch, the floor files and (given its text) factory.rviz into
    `directory`; returns the launch file's path. Each file is written whole and renamed into
    place, so a reader never sees half a file. `cameras`: the cameras file (load_cameras)."""
    os.makedirs(directory, exist_ok=True)
    documents = floor_documents(scenario, cameras)
    files = floor_files(directory, scenario, documents, cameras)
    text = launch_xml(scenario_file, scenario, machines, files, cameras)
    for name, document in documents.items():
        what = ("floor geometry" if name.startswith("workspace") else
                "Kinect mounting" if name.startswith("kinect") else "overhead cameras")
        _write(os.path.join(directory, name),
               f"# generated from the scenario by factory_bringup ({what})\n"
               + yaml.safe_dump(document, default_flow_style=None, sort_keys=True))
    public, teams = shares(scenario)
    _write(files.mediator_share, public)
    for team, share in teams.items():
        _write(files.team_shares[team], share)
    if rviz_text is not None:
        _write(os.path.join(directory, RVIZ_NAME), rviz_text)
    path = os.path.join(directory, LAUNCH_NAME)
    _write(path, text)
    return path


def _write(path: str, text: str) -> None:
    partial = f"{path}.{os.getpid()}.part"
    with open(partial, "w", encoding="utf-8") as stream:
        stream.write(text)
    os.replace(partial, path)


# Marks a directory of generated launch files as factory_bringup's (rospkg finds a package by
# the package.xml above a file), so roslaunch-check, which maps every launch file to its package,
# checks factory.launch with the generated file included. Not a package to build or find.
BRINGUP_MARK = """<?xml version="1.0"?>
<!-- written by factory_bringup's generate_launch: the launch files below are factory_bringup's
     generated ones (roslaunch-check); not a package to build -->
<package format="2">
  <name>factory_bringup</name>
  <version>0.0.0</version>
  <description>generated launch files of factory_bringup</description>
  <maintainer email="nobody@localhost">generate_launch</maintainer>
  <license>BSD</license>
</package>
"""


def mark_for_bringup(parent: str) -> None:
    """Writes BRINGUP_MARK as `parent`/package.xml unless a package holds `parent` already
    (a lab's own bringup package, the source tree)."""
    import rospkg     # only here: the rest of the module needs no ROS package path
    if rospkg.get_package_name(parent) is None:
        _write(os.path.join(parent, "package.xml"), BRINGUP_MARK)


def prune(parent: str, keep: str, max_age_s: float = PRUNE_AGE_S,
          now: Optional[float] = None) -> List[str]:
    """Removes the generated directories under `parent` (those holding a generated.launch)
    older than `max_age_s`, except `keep`; returns the removed paths."""
    now = time.time() if now is None else now
    removed = []
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return removed
    for entry in entries:
        path = entry.path
        if os.path.abspath(path) == os.path.abspath(keep) or not entry.is_dir():
            continue
        launch = os.path.join(path, LAUNCH_NAME)
        try:
            old = now - os.stat(launch).st_mtime > max_age_s
        except OSError:
            continue
        if old:
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed
