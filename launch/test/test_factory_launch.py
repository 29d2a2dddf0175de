"""The generated factory launch file (factory_bringup.factory_launch) as roslaunch's own loader
and tools read it: every node of every team, each on the machine the machines file gives, each
team node given only its own team's share, node options from the top; factory.launch refuses
a bad machines file with one line; with localization:=camera, each team's overhead camera and
ar_localization, the one source of the robots' tf. No roscore: roslaunch only parses here."""
import itertools
import math
import os
import re
import subprocess
import time

import pytest
import rospkg
import roslaunch.config
import roslaunch.xmlloader
import yaml

from factory_bringup.factory_launch import (PARK_MARGIN_M, TAG_PITCH_M, LaunchError,
                                            LaunchSettings, camera_problem, executor_floor,
                                            floor_documents, floor_files, launch_xml,
                                            load_cameras, parking_spots, pit_stop_slots, prune,
                                            write_launch)
from factory_bringup.machines import parse_machines
from factory_planning.scenario import load_scenario, parse_scenario_text

PACKAGES = rospkg.RosPack()
TINY = os.path.join(PACKAGES.get_path("factory_tests"), "scenarios", "tiny_two_teams.yaml")
MACHINES = """
busy:     {host: 192.168.10.1, user: lab, env-loader: /opt/cogfactory/env.sh}
idle:     {host: 192.168.10.2, user: lab, env-loader: /opt/cogfactory/env.sh, ssh-port: 2222}
mediator: {host: 192.168.10.3, user: ops, env-loader: /opt/cogfactory/env.sh}
"""
TEAM_NODES = ("workspace_publisher", "team_planner", "plan_markers", "executor")
ROBOTS = {"busy": ["bw1"], "idle": ["iw1", "iw2"]}
FLOOR = {"/mock_transport", "/transfer_markers"}


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(TINY)


def generate(tmp_path, scenario, machines_text="", cameras=None):
    machines = parse_machines(machines_text, scenario.team_names, "machines.yaml")
    return write_launch(str(tmp_path), TINY, scenario, machines, cameras=cameras)


def load(path, *args):
    """The launch file as roslaunch itself loads it with these `name:=value` args (parameter
    commands run, machines assigned)."""
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(path, config, argv=["roslaunch", *args],
                                         verbose=False)
    config.assign_machines()
    return config


# Loading runs every node's `cogfactory view` command: each configuration is loaded once.
@pytest.fixture(scope="module")
def default_launch(scenario, tmp_path_factory):
    directory = tmp_path_factory.mktemp("default")
    return directory, load(generate(directory, scenario))


@pytest.fixture(scope="module")
def placed_launch(scenario, tmp_path_factory):
    return load(generate(tmp_path_factory.mktemp("placed"), scenario, MACHINES),
                "perception:=true")


@pytest.fixture(scope="module")
def camera_launch(scenario, tmp_path_factory):
    return load(generate(tmp_path_factory.mktemp("camera"), scenario, MACHINES),
                "localization:=camera", "respawn:=true")


@pytest.fixture(scope="module")
def optioned_launch(default_launch):
    directory, _ = default_launch
    return load(os.path.join(directory, "generated.launch"), "respawn:=true", "output:=log",
                "launch_prefix:=gdb -ex run --args")


def by_name(config):
    return {f"{n.namespace.rstrip('/')}/{n.name}": n for n in config.nodes}


def names(config):
    return {f"{n.namespace.rstrip('/')}/{n.name}" for n in config.nodes}


def expected_nodes(execute=True):
    nodes = {"/mediator"} | {"/transfer_markers"}
    for team, robots in ROBOTS.items():
        nodes |= {f"/{team}/{n}" for n in TEAM_NODES if execute or n != "executor"}
        if execute:
            nodes |= {f"/{r}/{n}" for r in robots for n in ("driver", "mock_youbot")}
    return nodes | ({"/mock_transport"} if execute else set())


def test_every_node_of_the_factory_is_declared(default_launch):
    directory, config = default_launch
    assert names(config) == expected_nodes()
    assert all(not n.machine_name for n in config.nodes)     # no machines file: all local
    assert {os.path.basename(f) for f in os.listdir(directory)} == {
        "generated.launch", "workspaces.yaml", "workspace_busy.yaml", "workspace_idle.yaml",
        # the cameras' (every robot has a tag)
        "slots.yaml", "robot_tags_all.yaml", "robot_tags_busy.yaml", "robot_tags_idle.yaml",
        "camera_busy.yaml", "camera_idle.yaml",
        # each team's Kinect mounting (placed for the mock Kinect)
        "kinect_busy.yaml", "kinect_idle.yaml",
        # the tag list derived from the scenario
        "tags.yaml",
        # the shares of the scenario, read by roslaunch as text (no process per node)
        "share_mediator.yaml", "share_team_busy.yaml", "share_team_idle.yaml"}


def test_the_machines_file_places_each_teams_nodes_and_the_mediator(placed_launch):
    config = placed_launch
    placed = {name: node.machine_name or "" for name, node in by_name(config).items()}
    for team, robots in ROBOTS.items():
        for node in TEAM_NODES + ("obstacle_detector", "mock_kinect"):      # perception too
            assert placed[f"/{team}/{node}"] == team
        for robot in robots:
            assert placed[f"/{robot}/driver"] == placed[f"/{robot}/mock_youbot"] == team
    assert placed["/mediator"] == "mediator"
    # the detector keeps its share in its run store, the mock Kinect keeps nothing: respawned
    nodes = by_name(config)
    assert nodes["/busy/obstacle_detector"].respawn and nodes["/busy/mock_kinect"].respawn
    assert {placed[n] for n in FLOOR} == {""}          # the floor runs where roslaunch runs
    machines = config.machines
    assert (machines["busy"].address, machines["busy"].user, machines["busy"].env_loader) == \
        ("192.168.10.1", "lab", "/opt/cogfactory/env.sh")
    assert (machines["idle"].address, machines["idle"].ssh_port) == ("192.168.10.2", 2222)
    assert (machines["mediator"].address, machines["mediator"].user) == ("192.168.10.3", "ops")


def under(config, prefix):
    """The parameter keys under a namespace, relative to it (roslaunch keeps leaves)."""
    return {key[len(prefix):] for key in config.params if key.startswith(prefix)}


def test_each_team_node_is_given_only_its_own_team(default_launch):
    _, config = default_launch
    for team in ROBOTS:
        for node in ("workspace_publisher", "team_planner", "plan_markers"):
            share = yaml.safe_load(config.params[f"/{team}/{node}/scenario_yaml"].value)
            assert [t["name"] for t in share["teams"]] == [team], node
        assert {k.split("/")[0] for k in under(config, f"/{team}/executor/workspaces/")} == {team}
    public = yaml.safe_load(config.params["/mediator/public_yaml"].value)
    assert set(public) == {"factory", "teams"} and public["teams"] == list(ROBOTS)
    # the floor knows every workspace's geometry, no team's robots, toys or obstacles
    floor = under(config, "/bw1/driver/workspaces/")
    assert {k.split("/")[0] for k in floor} == set(ROBOTS)
    assert {k.split("/")[1] for k in floor} == {"cell_size", "origin", "size"}


def test_the_shares_are_files_roslaunch_reads_not_a_process_per_node(default_launch):
    directory, config = default_launch
    for name, option, params in (
            ("share_team_busy.yaml", ["--team", "busy"],
             [f"/busy/{n}/scenario_yaml" for n in ("workspace_publisher", "team_planner",
                                                   "plan_markers")]),
            ("share_mediator.yaml", ["--public"], ["/mediator/public_yaml"])):
        # the same text `cogfactory view` prints, given to every node that needs it
        view = subprocess.run(["rosrun", "factory_planning", "cogfactory", "view", TINY, *option],
                              capture_output=True, text=True, timeout=60, check=True).stdout
        with open(os.path.join(directory, name), encoding="utf-8") as stream:
            assert stream.read() == view
        for param in params:
            assert config.params[param].value == view, param
    with open(os.path.join(directory, "generated.launch"), encoding="utf-8") as stream:
        assert "cogfactory view" not in stream.read()


def test_the_mock_kinect_yields_the_cpu_to_the_planners(placed_launch):
    nodes = by_name(placed_launch)
    for team in ROBOTS:
        assert nodes[f"/{team}/mock_kinect"].launch_prefix.startswith("nice -n 10")
        assert "nice" not in (nodes[f"/{team}/obstacle_detector"].launch_prefix or "")
        assert "nice" not in (nodes[f"/{team}/team_planner"].launch_prefix or "")


def test_respawn_output_and_launch_prefix_are_set_from_the_top(optioned_launch,
                                                               default_launch):
    nodes = by_name(optioned_launch)
    # each keeps what a restart needs in its run store (docs/reliability.md); none is required
    for name in ("/bw1/driver", "/iw2/driver", "/transfer_markers", "/busy/team_planner",
                 "/busy/workspace_publisher", "/busy/plan_markers", "/mediator",
                 "/mock_transport", "/busy/executor"):
        assert nodes[name].respawn and nodes[name].respawn_delay == 2.0, name
        assert not nodes[name].required, name
    assert not nodes["/bw1/mock_youbot"].respawn          # a mock stands for hardware
    for name in ("/busy/team_planner", "/busy/executor", "/bw1/driver", "/mediator"):
        # "--" in the prefix: the generated file's comments stay valid XML
        assert nodes[name].launch_prefix == "gdb -ex run --args", name
    assert {n.output for n in optioned_launch.nodes} == {"log"}
    defaults = by_name(default_launch[1])
    # respawn is on by default; with respawn:=false nothing restarts and nothing is required
    # either (the factory watchdog ends a run that cannot go on)
    assert defaults["/busy/team_planner"].respawn and not defaults["/busy/team_planner"].required
    off = by_name(load(os.path.join(default_launch[0], "generated.launch"), "respawn:=false"))
    assert not [n for n in off.values() if n.respawn or n.required]
    assert defaults["/busy/team_planner"].output == "screen"
    assert defaults["/bw1/driver"].output == "log" and not defaults["/bw1/driver"].launch_prefix


def test_plan_only_starts_no_robots(default_launch):
    directory, _ = default_launch
    assert names(load(os.path.join(directory, "generated.launch"), "execute:=false")) == \
        expected_nodes(execute=False)


def test_the_file_depends_only_on_the_scenario_and_the_machines_file(tmp_path, scenario):
    first = open(generate(tmp_path / "a", scenario, MACHINES), encoding="utf-8").read()
    again = open(generate(tmp_path / "a", scenario, MACHINES), encoding="utf-8").read()
    assert first == again and "192.168.10.1" in first


@pytest.mark.parametrize("options, message", [
    ({"hardware": "sim"}, "hardware:=sim: use one of mock, real"),
    ({"jobs": 0}, "jobs:=0: use a whole number >= 1"),
    ({"output": "file"}, "output:=file: use screen, log or nothing"),
    ({"transport_delay": -1.0}, "transport_delay:=-1: use a number of seconds >= 0"),
])
def test_bad_options_are_refused(options, message):
    with pytest.raises(LaunchError, match=message):
        LaunchSettings(**options).check()


@pytest.mark.parametrize("args, message", [
    (["hardware:=sim"], "generate_launch: hardware:=sim: use one of mock, real"),
    (["jobs:=two"], "generate_launch: jobs:=two: use a whole number"),
    (["respawn:=maybe"], "generate_launch: respawn:=maybe: use true or false"),
])
def test_the_generated_file_refuses_a_bad_option_with_one_line(default_launch, tmp_path, args,
                                                               message):
    directory, _ = default_launch
    result = run_roslaunch(tmp_path, "--nodes", os.path.join(directory, "generated.launch"), *args)
    assert result.returncode != 0
    ours = [line for line in result.stderr.splitlines() if line.startswith("generate_launch:")]
    assert ours == [message] or (len(ours) == 1 and ours[0].startswith(message))
    assert "Traceback" not in result.stderr


def test_old_generated_directories_are_pruned(tmp_path):
    for name in ("old", "new", "keep"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "generated.launch").write_text("<launch/>")
    (tmp_path / "other").mkdir()
    day_ago = time.time() - 2 * 24 * 3600
    os.utime(tmp_path / "old" / "generated.launch", (day_ago, day_ago))
    os.utime(tmp_path / "keep" / "generated.launch", (day_ago, day_ago))
    removed = prune(str(tmp_path), keep=str(tmp_path / "keep"))
    assert removed == [str(tmp_path / "old")]
    assert sorted(os.listdir(tmp_path)) == ["keep", "new", "other"]


# -- roslaunch's own tools on factory.launch ----------------------------------------------

def run_roslaunch(tmp_path, *args):
    """roslaunch with factory.launch's generated files in tmp_path/generated."""
    if len(args) > 2 and args[1:3] == ("factory_bringup", "factory.launch"):
        args = args + (f"launch_dir:={tmp_path / 'generated'}",)
    env = dict(os.environ, ROS_HOME=str(tmp_path / "ros_home"))
    return subprocess.run(["roslaunch", *args], capture_output=True, text=True, env=env,
                          timeout=300, check=False)


def test_roslaunch_lists_every_node_and_parameter_of_factory_launch(tmp_path):
    machines = tmp_path / "machines.yaml"
    machines.write_text(MACHINES)
    result = run_roslaunch(tmp_path, "--nodes", "factory_bringup", "factory.launch",
                       f"scenario:={TINY}", f"machines:={machines}")
    assert result.returncode == 0, result.stderr
    assert set(result.stdout.split()) == expected_nodes() | {"/factory_recorder",
                                                            "/factory_watchdog", "/launch_guard"}
    result = run_roslaunch(tmp_path, "--dump-params", "factory_bringup", "factory.launch",
                       f"scenario:={TINY}", f"machines:={machines}")
    assert result.returncode == 0, result.stderr
    params = yaml.safe_load(result.stdout)
    assert {"/busy/team_planner/scenario_yaml", "/idle/executor/workspaces/idle/cell_size",
            "/mediator/public_yaml"} <= set(params)
    assert params["/factory/generated"] == "tiny_two_teams: busy, idle"
    # no parameter holds the scenario's path (docs/security.md)
    assert not [k for k, v in params.items() if TINY in str(v)]
    (generated,) = [n for n in os.listdir(tmp_path / "generated") if n != "package.xml"]
    assert generated.startswith("factory")
    assert os.path.isfile(tmp_path / "generated" / generated / "generated.launch")
    # roslaunch-check on factory.launch (it takes no args: the default scenario, the toy
    # factory, and the default launch_dir in ROS_HOME, where a launch writes it first): the
    # generated file is included, so every node's package and program is checked
    env = dict(os.environ, ROS_HOME=str(tmp_path / "ros_home"))
    subprocess.run(["roslaunch", "--nodes", "factory_bringup", "factory.launch"], env=env,
                   capture_output=True, timeout=300, check=True)
    check = subprocess.run(["rosrun", "roslaunch", "roslaunch-check", "-o",
                            str(tmp_path / "check.xml"), os.path.join(
                                PACKAGES.get_path("factory_bringup"), "launch", "factory.launch")],
                           capture_output=True, text=True, env=env, timeout=300, check=False)
    assert check.returncode == 0, check.stdout + check.stderr
    assert 'failures="0"' in (tmp_path / "check.xml").read_text()


@pytest.mark.parametrize("text, message", [
    ("team9: {host: 192.168.10.9, env-loader: /e}", ": team9: unknown team; the scenario's "
                                                    "teams are busy, idle (or mediator"),
    ("busy: {user: lab, env-loader: /e}", ": busy: no host; give host: ADDRESS"),
])
def test_factory_launch_refuses_a_bad_machines_file_with_one_line(tmp_path, text, message):
    machines = tmp_path / "machines.yaml"
    machines.write_text(text)
    result = run_roslaunch(tmp_path, "--nodes", "factory_bringup", "factory.launch",
                       f"scenario:={TINY}", f"machines:={machines}")
    assert result.returncode != 0
    ours = [line for line in result.stderr.splitlines() if line.startswith("generate_launch:")]
    assert len(ours) == 1 and ours[0].startswith(f"generate_launch: {machines}{message}")
    assert "Traceback" not in result.stderr
    assert not os.path.exists(tmp_path / "generated")          # nothing was written


def test_generate_launch_prints_where_each_node_runs(tmp_path):
    machines = tmp_path / "machines.yaml"
    machines.write_text(MACHINES)
    result = subprocess.run(["rosrun", "factory_bringup", "generate_launch", TINY, "--out",
                             str(tmp_path / "out"), "--machines", str(machines), "--placement"],
                            capture_output=True, text=True, timeout=300, check=False)
    assert result.returncode == 0, result.stderr
    rows = dict(line.split(None, 1) for line in result.stdout.splitlines()[1:])
    assert rows["/busy/team_planner"] == "busy (lab@192.168.10.1)"
    assert rows["/iw2/driver"] == "idle (lab@192.168.10.2)"
    assert rows["/mediator"] == "mediator (ops@192.168.10.3)"
    assert rows["/mock_transport"] == rows["/transfer_markers"] == "local"
    assert set(rows) == expected_nodes()


# -- overhead cameras (localization:=camera) ------------------------------------------------

CAMERA_NODES = ("overhead_camera/mock_overhead_camera", "ar_localization")


def test_ground_truth_is_the_default_the_mocks_publish_the_robots_tf(default_launch):
    _, config = default_launch
    assert not [n for n in names(config) if n.endswith(CAMERA_NODES)]
    for robot in ("bw1", "iw1", "iw2"):
        assert config.params[f"/{robot}/mock_youbot/publish_tf"].value is True
        assert config.params[f"/{robot}/driver/pit_stop_slot"].value == [0.0, 0.0]
    assert config.params["/busy/executor/pose_source"].value == "tf"
    assert not under(config, "/mock_transport/slots/")
    assert config.params["/factory/robot_tf"].value == "the mocks (ground truth)"


def test_cameras_run_per_team_on_its_machine_and_are_the_one_source_of_the_robots_tf(
        camera_launch):
    config = camera_launch
    nodes = by_name(config)
    assert names(config) == expected_nodes() | {f"/{t}/{n}" for t in ROBOTS for n in CAMERA_NODES}
    for team in ROBOTS:
        for node in CAMERA_NODES:
            assert nodes[f"/{team}/{node}"].machine_name == team
        # ar_localization keeps its share in its run store, the mock camera reads only its
        # params: both are respawned, neither is required (docs/reliability.md)
        for node in CAMERA_NODES:
            assert nodes[f"/{team}/{node}"].respawn, node
            assert not nodes[f"/{team}/{node}"].required, node
        assert config.params[f"/{team}/executor/pose_source"].value == "robot_poses"
        mock = f"/{team}/overhead_camera/mock_overhead_camera"
        assert config.params[f"/{team}/ar_localization/camera_pose"].value == \
            config.params[f"{mock}/camera_pose"].value
    for robot in ("bw1", "iw1", "iw2"):
        assert config.params[f"/{robot}/mock_youbot/publish_tf"].value is False
    assert config.params["/factory/robot_tf"].value == "ar_localization per team (overhead cameras)"


def test_a_placed_mock_camera_sees_its_whole_workspace(camera_launch, scenario):
    config = camera_launch
    for team in scenario.teams:
        x, y, z, roll, pitch, yaw = config.params[f"/{team.name}/ar_localization/camera_pose"].value
        ws = team.workspace
        assert (x, y) == pytest.approx(ws.to_map((ws.width * ws.cell_size / 2,
                                                  ws.height * ws.cell_size / 2)), abs=1e-3)
        assert (roll, pitch) == pytest.approx((0.0, 1.5708), abs=1e-4)    # straight down
        # 640 x 480 px at f = 500 px (the mock calibration), tags up to 0.15 m high: the grid
        # and half a cell each side are in view (z is rounded to mm)
        view = (z - 0.15 + 1e-3) / 500
        assert view * 640 >= (ws.width + 1) * ws.cell_size
        assert view * 480 >= (ws.height + 1) * ws.cell_size


def test_each_camera_names_only_the_robots_that_can_stand_in_its_workspace(camera_launch):
    config = camera_launch
    # tiny_two_teams: every robot is a wet_worker, exchangeable: every team's camera may see
    # each of them (a lent robot arrives in the borrower's pit stop)
    tags = {"bw1": 1, "iw1": 2, "iw2": 3}
    for team in ROBOTS:
        assert {k: config.params[f"/{team}/ar_localization/robot_tags/{k}"].value
                for k in under(config, f"/{team}/ar_localization/robot_tags/")} == tags
        share = yaml.safe_load(config.params[f"/{team}/ar_localization/scenario_yaml"].value)
        assert [t["name"] for t in share["teams"]] == [team]


def test_robots_sharing_a_pit_stop_park_apart_with_cameras(camera_launch):
    config = camera_launch
    slots = {r: tuple(config.params[f"/mock_transport/slots/{r}"].value) for r in
             ("bw1", "iw1", "iw2")}
    assert len(set(slots.values())) == 3                 # each robot its own spot
    for robot, slot in slots.items():
        assert tuple(config.params[f"/{robot}/driver/pit_stop_slot"].value) == \
            pytest.approx(slot)
        assert max(abs(v) for v in slot) < 0.25          # within half a 0.5 m cell


@pytest.mark.parametrize("cell", [0.3, 0.4, 0.5, 0.7, 1.0])
def test_parking_spots_keep_any_two_tags_apart_inside_the_cell(cell):
    spots = parking_spots(cell)
    assert len(spots) == len(set(spots)) >= 4
    for a, b in itertools.combinations(spots, 2):
        assert math.dist(a, b) >= TAG_PITCH_M - 1e-9     # tags turned any way do not touch
    assert max(abs(v) for spot in spots for v in spot) <= cell / 2 - PARK_MARGIN_M + 1e-9


def crowded(robots_per_team, teams=3, cell=0.5):
    """A scenario text: `teams` teams, each with `robots_per_team` wet workers and a charger."""
    text = ["factory: {name: crowd, max_makespan: 20}",
            "robot_types:",
            "  wet_worker: {exchangeable: true, can: [cut]}",
            "  charger: {exchangeable: false, can: [charge]}",
            "teams:"]
    tag = 0
    for t in range(teams):
        text += [f"  - name: t{t}", "    stages: [cut]",
                 f"    workspace: {{size: [4, 3], pit_stop: [1, 1], cell_size: {cell}, "
                 f"origin: [{t * 10}, 0, 0]}}",
                 "    toys: [{id: " + f"y{t}" + ", slot: 2}]", "    robots:"]
        for r in range(robots_per_team + 1):
            kind = "charger" if r == robots_per_team else "wet_worker"
            text.append(f"      - {{name: r{t}_{r}, type: {kind}, start: [1, 1], tag: {tag}}}")
            tag += 1
    return parse_scenario_text("\n".join(text) + "\n", "crowd.yaml")


def test_robots_that_may_meet_in_a_pit_stop_never_share_a_spot():
    scenario = crowded(2)                # 6 visitors + 1 charger at home: 7 of 9 spots
    slots, why = pit_stop_slots(scenario)
    assert why == ""
    visitors = [f"r{t}_{r}" for t in range(3) for r in range(2)]
    for team in range(3):
        meeting = visitors + [f"r{team}_2"]
        assert len({slots[name] for name in meeting}) == len(meeting)
    # the teams' chargers never meet: they may share a spot
    assert slots["r0_2"] == slots["r1_2"] == slots["r2_2"]


def test_a_pit_stop_too_small_for_the_robots_that_may_meet_there_is_named():
    slots, why = pit_stop_slots(crowded(3))          # 9 visitors + 1 charger > 9 spots
    assert slots == {}
    assert why.startswith("up to 10 robots may stand in one pit stop at once (9 exchangeable")
    assert "use cells of at least 0.7 m" in why
    assert pit_stop_slots(crowded(3, cell=0.7)) [1] == ""


def test_a_floor_no_kinect_sees_whole_is_refused_with_perception_only(tmp_path):
    big = crowded(1, teams=2, cell=1.5)              # 6 x 4.5 m: too large for one Kinect
    documents = floor_documents(big)
    assert "kinect_t0.yaml" not in documents
    text = launch_xml("crowd.yaml", big, {}, floor_files(str(tmp_path), big, documents))
    assert "--unseen-floors 't0 t1'" in text
    with pytest.raises(LaunchError, match=re.escape(
            "perception:=true: no Kinect mounting sees the whole floor of t0, t1")):
        LaunchSettings(perception=True, unseen_floors=("t0", "t1")).check()
    LaunchSettings(perception=False, unseen_floors=("t0", "t1")).check()
    # a mounting from the cameras file is taken as given
    given = {"t0": {"kinect_pose": [2.0, 1.5, 4.0, 0.0, 1.5708, 1.5708]}}
    documents = floor_documents(big, given)
    assert documents["kinect_t0.yaml"] == {"kinect_pose": [2.0, 1.5, 4.0, 0.0, 1.5708, 1.5708]}


def test_the_executors_floor_file_has_its_pit_stop_and_the_scenarios_batteries():
    scenario = parse_scenario_text("""
factory: {name: b, max_makespan: 20}
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
  dry_worker: {exchangeable: true, can: [cut]}
teams:
  - name: t0
    stages: [cut]
    workspace: {size: [4, 3], pit_stop: [2, 1]}
    toys: [{id: y, slot: 2}]
    robots:
      - {name: a, type: wet_worker, start: [1, 1], battery: 9}
      - {name: b, type: wet_worker, start: [3, 1], battery: 14}
      - {name: c, type: dry_worker, start: [4, 1]}
""", "b.yaml")
    document = executor_floor(scenario.team("t0"))
    assert document["pit_stop"] == [2, 1]
    assert document["line_cells"] == [[2, 3]]          # toy y at slot 2 of a 3-row grid
    assert document["batteries"] == {"a": 9, "b": 14}
    # a borrowed wet worker arrives full at the team's largest wet-worker battery (the planner's)
    assert document["borrowed_batteries"] == {"wet_worker": 14}


def test_each_mock_kinect_is_given_a_mounting_that_sees_its_floor(placed_launch):
    for team in ROBOTS:
        pose = placed_launch.params[f"/{team}/mock_kinect/kinect_pose"].value
        assert len(pose) == 6 and 1.0 < pose[2] < 4.0     # above the floor, within range


def test_private_team_data_stays_out_of_the_cameras_parameters(camera_launch):
    """docs/security.md: a team's ar_localization and the floor's mock cameras get no other
    team's toys, stages, obstacles or plan; the transport gets robot names and spots only."""
    config = camera_launch
    for team in ROBOTS:
        for node in CAMERA_NODES:
            keys = under(config, f"/{team}/{node}/")
            assert not [k for k in keys if k.split("/")[0] in ("toys", "stages", "obstacles",
                                                                 "plan", "teams")], node
    assert {k.split("/")[0] for k in under(config, "/mock_transport/")} <= {"delay", "slots"}


def test_the_cameras_file_gives_each_teams_camera(tmp_path, scenario):
    cameras = tmp_path / "cameras.yaml"
    cameras.write_text("busy: {camera_pose: [1.0, 0.5, 2.0, 0.0, 1.5708, 1.5708], "
                       "camera_info_url: 'file:///etc/busy.yaml', device: /dev/video2}\n")
    path = generate(tmp_path / "g", scenario, cameras=load_cameras(str(cameras), ["busy", "idle"]))
    config = load(path, "localization:=camera")
    assert config.params["/busy/ar_localization/camera_pose"].value == [1.0, 0.5, 2.0, 0.0, 1.5708,
                                                                        1.5708]
    assert config.params["/busy/overhead_camera/mock_overhead_camera/camera_info_url"].value == \
        "file:///etc/busy.yaml"
    # idle has no entry: placed above its workspace on mock hardware, refused on real
    assert config.params["/idle/ar_localization/camera_pose"].value[2] > 1.0
    result = run_roslaunch(tmp_path, "--nodes", path, "localization:=camera", "hardware:=real")
    ours = [line for line in result.stderr.splitlines() if line.startswith("generate_launch:")]
    assert result.returncode != 0 and len(ours) == 1
    assert ours[0].startswith("generate_launch: hardware:=real localization:=camera: no camera "
                              "for idle in the cameras file")
    # roslaunch shows who publishes the robots' tf when it parses the file
    for args, source in ((["localization:=camera"], "ar_localization per team"),
                         ([], "the mocks (ground truth)"),
                         (["hardware:=real"], "nothing: the drivers run on odometry")):
        result = run_roslaunch(tmp_path, "--nodes", path, *args)
        assert result.returncode == 0, result.stderr
        told = [line for line in result.stderr.splitlines() if line.startswith("factory: tf")]
        assert len(told) == 1 and told[0].startswith(
            f"factory: tf map -> <robot>/base_link from {source}"), result.stderr


def test_real_cameras_run_camera_node_restarted_by_respawn(tmp_path, scenario):
    cameras = tmp_path / "cameras.yaml"
    cameras.write_text("".join(
        f"{t}: {{camera_pose: [1, 1, 2, 0, 1.5708, 1.5708], camera_info_url: 'file:///c.yaml', "
        f"device: /dev/video0}}\n" for t in ROBOTS))
    path = generate(tmp_path / "g", scenario, cameras=load_cameras(str(cameras), list(ROBOTS)))
    config = load(path, "localization:=camera", "hardware:=real", "respawn:=true")
    nodes = by_name(config)
    for team in ROBOTS:
        assert f"/{team}/overhead_camera/mock_overhead_camera" not in nodes
        camera = nodes[f"/{team}/overhead_camera/camera_node"]
        assert camera.respawn and not camera.required
        assert config.params[f"/{team}/overhead_camera/camera_node/device"].value == "/dev/video0"
    assert config.params["/factory/robot_tf"].value == "ar_localization per team (overhead cameras)"


@pytest.mark.parametrize("text, message", [
    ("team9: {camera_pose: [0, 0, 2, 0, 1.57, 0], camera_info_url: u}", ": team9: unknown team"),
    ("busy: {camera_pose: [0, 0, 2], camera_info_url: u}", ": busy.camera_pose: [0, 0, 2]: give "
                                                           "six numbers"),
    ("busy: {device: /dev/video0}", ": busy: needs camera_pose"),
    ("busy: [", ": not YAML"),
])
def test_a_bad_cameras_file_is_refused_with_one_line(tmp_path, text, message):
    cameras = tmp_path / "cameras.yaml"
    cameras.write_text(text)
    with pytest.raises(LaunchError, match="^" + re.escape(f"{cameras}{message}")):
        load_cameras(str(cameras), ["busy", "idle"])


@pytest.mark.parametrize("settings, message", [
    ({"localization": "gps"}, "localization:=gps: use one of ground_truth, camera"),
    ({"localization": "camera", "untagged": ("w1", "w2")},
     "localization:=camera needs a `tag:` on every robot; w1, w2 have none"),
    ({"localization": "camera", "hardware": "real", "placed_cameras": ("team2",)},
     "hardware:=real localization:=camera: no camera for team2 in the cameras file"),
    ({"localization": "camera", "camera_problem": "up to 12 robots may stand"},
     "localization:=camera: up to 12 robots may stand"),
])
def test_what_the_cameras_would_lack_is_refused(settings, message):
    with pytest.raises(LaunchError, match=re.escape(message)):
        LaunchSettings(**settings).check()
    LaunchSettings(**{**settings, "localization": "ground_truth"}).check()   # without: fine


def test_factory_launch_refuses_a_bad_cameras_file_with_one_line(tmp_path):
    cameras = tmp_path / "cameras.yaml"
    cameras.write_text("team9: {camera_pose: [0, 0, 2, 0, 1.57, 0], camera_info_url: u}\n")
    result = run_roslaunch(tmp_path, "--nodes", "factory_bringup", "factory.launch",
                           f"scenario:={TINY}", "localization:=camera", f"cameras:={cameras}")
    assert result.returncode != 0
    ours = [line for line in result.stderr.splitlines() if line.startswith("generate_launch:")]
    assert ours == [f"generate_launch: {cameras}: team9: unknown team; the scenario's teams are "
                    "busy, idle"]
    assert "Traceback" not in result.stderr
    assert not os.path.exists(tmp_path / "generated")          # nothing was written


def test_the_workshop_is_accepted_with_kinects_and_cameras(tmp_path):
    """The three-team workshop of issue 21 (tests/scenarios/workshop_three_teams.yaml): every
    floor has a Kinect mounting and every pit stop keeps the tags that may meet there apart."""
    path = os.path.join(PACKAGES.get_path("factory_tests"), "scenarios",
                        "workshop_three_teams.yaml")
    workshop = load_scenario(path)
    documents = floor_documents(workshop)
    files = floor_files(str(tmp_path), workshop, documents)
    assert set(files.kinects) == set(workshop.team_names)
    slots, why = pit_stop_slots(workshop)
    assert why == "" and set(slots) == {r.name for t in workshop.teams for r in t.robots}
    text = launch_xml(path, workshop, {}, files)
    assert "--unseen-floors" not in text and "--camera-problem" not in text


def test_a_launch_directory_with_double_underscores_loads_with_perception(tmp_path, scenario):
    # roslaunch refuses `__` inside $(eval ...): no path may be written into one
    directory = tmp_path / "runs__here"
    config = load(generate(directory, scenario), "perception:=true", "execute:=false")
    pose = config.params["/busy/mock_kinect/kinect_pose"].value
    assert len(pose) == 6


def test_a_placed_camera_shows_the_tags_large_enough_or_is_refused(tmp_path):
    # 0.95 m cells of soak seed 14: the 640x480 mock camera would show 0.12 m tags ~15 px wide
    seed14 = load_scenario(os.path.join(PACKAGES.get_path("factory_tests"), "scenarios", "soak",
                                        "soak_seed_14.yaml"))
    toy = load_scenario(os.path.join(PACKAGES.get_path("factory_config"), "scenarios",
                                     "toy_factory.yaml"))
    for scenario, calibration in ((toy, "640x480"), (seed14, "1280x960")):
        documents = floor_documents(scenario)
        for team in scenario.team_names:
            assert documents[f"camera_{team}.yaml"]["camera_info_url"].endswith(
                f"overhead_camera_{calibration}.yaml")
    far = crowded(1, teams=2, cell=1.5)             # 7.5 m across: even 1280x960 is too coarse
    documents = floor_documents(far)
    files = floor_files(str(tmp_path), far, documents)
    assert "camera_t0.yaml" not in documents and "t0" not in files.cameras
    why = camera_problem(far, files)
    assert why.startswith("t0's placed mock camera would show its 0.12 m tags")
    assert "give its camera in cameras:=FILE or use smaller cells" in why
