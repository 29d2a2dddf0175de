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
path (it is in the `cogfactory view` commands only); each team node is given only its own
team's share (`cogfactory view SCENARIO --team TEAM` in team.launch), the mediator the public
part. Only the robots' drivers get workspace geometry of other teams (cell size, origin and
grid size: a lent robot works in the borrower's cells); the transport and the transfer
markers find pit stops from the teams' tf frames `<team>/pit_stop`.

ROS-free: tested without a roscore.
"""
from __future__ import annotations

import os
import shutil
import textwrap
import time
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import yaml

from factory_bringup.machines import MEDIATOR, Machine
from factory_planning.scenario import Scenario, Team

HARDWARE = ("mock", "real")
OUTPUTS = ("", "screen", "log")
INCLUDES = "$(find factory_bringup)/launch/includes"
# not factory.launch: `roslaunch PACKAGE FILE` finds launch files by name inside a package
LAUNCH_NAME = "generated.launch"
RVIZ_NAME = "factory.rviz"
# factory.launch writes one directory per scenario and machines file; one not written for
# this long is removed (--prune): roslaunch needs it only while it parses, rviz while it starts.
PRUNE_AGE_S = 24 * 3600.0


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
    respawn: bool = False             # restart drivers, transfer markers, kinect_node that die
    output: str = ""                  # screen | log for every node; empty: each node's own
    launch_prefix: str = ""           # e.g. "nice -n 5"; prefixed to every factory node
    markers: bool = True              # rviz markers (plan_markers, transfer_markers)
    perception: bool = False          # Kinect obstacle detection per team (docs/perception.md)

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


@dataclass
class FloorFiles:
    """Paths of the floor files written beside the launch file."""
    workspaces: str                                   # every workspace (drivers)
    team_workspaces: Dict[str, str] = field(default_factory=dict)   # a team's own (executor)


def workspace_geometry(team: Team) -> Dict:
    ws = team.workspace
    return {"cell_size": float(ws.cell_size), "origin": [float(v) for v in ws.origin],
            "size": [ws.width, ws.height]}


def floor_documents(scenario: Scenario) -> Dict[str, Dict]:
    """The floor files' contents by file name."""
    documents = {
        "workspaces.yaml": {"workspaces": {t.name: workspace_geometry(t) for t in scenario.teams}},
    }
    for team in scenario.teams:
        documents[f"workspace_{team.name}.yaml"] = {
            "workspaces": {team.name: workspace_geometry(team)}}
    return documents


def floor_files(directory: str, scenario: Scenario) -> FloorFiles:
    return FloorFiles(
        workspaces=os.path.join(directory, "workspaces.yaml"),
        team_workspaces={t.name: os.path.join(directory, f"workspace_{t.name}.yaml")
                         for t in scenario.teams})


def arg_text(value) -> str:
    """A value as a launch file writes it (true/false, 1.5, text)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


# The args of the generated file: its options, with the defaults of LaunchSettings and what
# each does. Its content depends only on the scenario and the machines file, so factory.launch
# can write it to a path named after those two, where roslaunch's tools find it again.
ARGS = (
    ("hardware", "mock | real: robot backends"),
    ("jobs", "planner worker processes per team"),
    ("execute", "run the plan on the robots (false: plan only, no robots)"),
    ("transport_delay", "[s] mock transport, pit stop to pit stop"),
    ("wait_for_teams", "[s] the mediator waits for every team's services"),
    ("respawn", "restart the drivers, the transfer markers and kinect_node when they die"),
    ("output", "screen | log for every node; empty: each node's own"),
    ("launch_prefix", "prefixed to every factory node, e.g. nice -n 5"),
    ("markers", "rviz markers (plan_markers per team, transfer_markers)"),
    ("perception", "Kinect obstacle detection per team (includes/obstacle_detection.launch)"),
)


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


def check_options_command() -> str:
    """The parameter command of the generated file that checks its args at parse time."""
    return "rosrun factory_bringup generate_launch --check-options " + " ".join(
        f"--{name.replace('_', '-')} '$(arg {name})'" for name, _ in ARGS)


def launch_xml(scenario_file: str, scenario: Scenario, machines: Dict[str, Machine],
               files: FloorFiles) -> str:
    """The generated launch file (text). `machines` maps team names and `mediator` to their
    computers; anything not in it runs where roslaunch runs. Its options are args."""
    launch = _Builder()
    launch.comment(f"The factory {scenario.name} ({', '.join(scenario.team_names)}), generated "
                   f"by `rosrun factory_bringup generate_launch` from {scenario_file}. Do not "
                   "edit: regenerate it when the scenario or the machines file changes. "
                   "roslaunch FILE [hardware:=real] [respawn:=true] ... (args below)")
    defaults = LaunchSettings()
    for name, meaning in ARGS:
        launch.comment(meaning)
        launch.element("arg", {"name": name, "default": arg_text(getattr(defaults, name))})
    # a bad option stops roslaunch here with one line, before anything starts
    launch.element("param", {"name": "factory/options", "command": check_options_command()})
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
                       f"perception; robots {robots}")
        launch.include("team.launch", [
            ("scenario", scenario_file), ("team", team.name), ("jobs", "$(arg jobs)"),
            ("markers", "$(arg markers)"), ("hardware", "$(arg hardware)"),
            ("execute", "$(arg execute)"), ("perception", "$(arg perception)"),
            ("step_duration", scenario.step_duration),
            ("workspaces", files.team_workspaces[team.name])] + placed(team.name))
        for robot in team.robots:
            x, y, yaw = team.workspace.cell_pose(robot.start)     # the start cell's centre
            launch.include("robot.launch", [
                ("robot", robot.name), ("team", team.name), ("kind", robot.hardware),
                ("hardware", "$(arg hardware)"),
                ("initial_pose", f"[{round(x, 6):g}, {round(y, 6):g}, {float(yaw):g}]"),
                ("workspaces", files.workspaces),
                # mock NXT: the pty link lives on the robot's computer, unique per launch
                ("link", f"/tmp/cogfactory_$(anon {robot.name}_nxt)")] + placed(team.name),
                condition="$(arg execute)")
    launch.comment("the floor (where roslaunch runs): the mock transport of lent robots, the "
                   "transfer markers")
    # both find the pit stops from the teams' tf frames <team>/pit_stop (no team's data)
    launch.include("transport.launch", [("delay", "$(arg transport_delay)")] + placed(""),
                   condition="$(eval execute and hardware == 'mock')")
    launch.include("monitoring.launch", placed(""), condition="$(arg markers)")
    where = f"on {machines[MEDIATOR].host}" if MEDIATOR in machines else "local"
    launch.comment(f"the mediator ({where}): the public part of the scenario only")
    launch.include("mediator.launch", [("scenario", scenario_file),
                                       ("wait_for_teams", "$(arg wait_for_teams)")]
                   + placed(MEDIATOR))
    return launch.text()


def write_launch(directory: str, scenario_file: str, scenario: Scenario,
                 machines: Dict[str, Machine], rviz_text: Optional[str] = None) -> str:
    """Writes generated.launch, the floor files and (given its text) factory.rviz into
    `directory`; returns the launch file's path. Each file is written whole and renamed into
    place, so a reader never sees half a file."""
    os.makedirs(directory, exist_ok=True)
    files = floor_files(directory, scenario)
    text = launch_xml(scenario_file, scenario, machines, files)
    for name, document in floor_documents(scenario).items():
        _write(os.path.join(directory, name),
               "# generated from the scenario by factory_bringup (floor geometry)\n"
               + yaml.safe_dump(document, default_flow_style=None, sort_keys=True))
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
