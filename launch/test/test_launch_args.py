"""Every launch argument is documented and the launch files write nothing into the source tree:
each `<arg>` a user can set (no `value=`) of every launch and test file has a `doc`;
`roslaunch --ros-args` on the user-facing launch files and on a generated factory file lists
no `undocumented` argument and calls only the truly required ones Required; docs/operator.md's
table lists exactly factory.launch's arguments; factory.launch's default launch_dir is in
ROS_HOME, not in the package. No roscore: roslaunch only parses here."""
import os
import re
import subprocess
import xml.etree.ElementTree as ElementTree
from pathlib import Path
from typing import Dict, List, Set

import pytest
import rospkg

from factory_bringup.factory_launch import ARGS, write_launch
from factory_planning.scenario import load_scenario

REPO = Path(__file__).resolve().parents[2]
PACKAGES = rospkg.RosPack()
TINY = os.path.join(PACKAGES.get_path("factory_tests"), "scenarios", "tiny_two_teams.yaml")
LAUNCH_FILES = sorted(
    [*REPO.glob("launch/launch/*.launch"), *REPO.glob("launch/launch/includes/*.launch"),
     *REPO.glob("src/*/launch/*.launch"), *REPO.glob("hardware_mocks/launch/*.launch"),
     *REPO.glob("tests/test/*.test")])
# The user-facing launch files and the arguments each truly requires.
REQUIRED = {
    ("factory_bringup", "factory.launch"): set(),
    ("factory_bringup", "record.launch"): set(),
    ("factory_bringup", "replay.launch"): {"bag"},
    ("factory_perception", "kinect.launch"): {"team", "kinect_pose"},
    ("factory_drivers", "driver.launch"): {"robot"},
}


def settable_args(path: Path) -> List[ElementTree.Element]:
    """The `<arg>`s a user can set: declared in the file (not passed to an include), no value."""
    root = ElementTree.parse(path).getroot()
    included = {id(a) for include in root.iter("include") for a in include.iter("arg")}
    return [a for a in root.iter("arg") if id(a) not in included and "value" not in a.attrib]


def test_there_are_launch_files_to_check():
    names = {p.name for p in LAUNCH_FILES}
    assert {"factory.launch", "team.launch", "watchdog.launch", "kinect.launch",
            "factory_end.test"} <= names


@pytest.mark.parametrize("path", LAUNCH_FILES, ids=lambda p: str(p.relative_to(REPO)))
def test_every_settable_arg_of_every_launch_file_has_a_doc(path):
    undocumented = [a.get("name") for a in settable_args(path) if not a.get("doc", "").strip()]
    assert not undocumented, f"{path.relative_to(REPO)}: no doc= on {undocumented}"


def ros_args(*args: str, ros_home: Path) -> Dict[str, Set[str]]:
    """roslaunch --ros-args: the names it lists as required, optional and undocumented."""
    result = subprocess.run(["roslaunch", "--ros-args", *args], capture_output=True, text=True,
                            env=dict(os.environ, ROS_HOME=str(ros_home)), timeout=120,
                            check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    listed: Dict[str, Set[str]] = {"required": set(), "optional": set(), "undocumented": set()}
    section = None
    for line in result.stdout.splitlines():
        if line.startswith("Required Arguments"):
            section = "required"
        elif line.startswith("Optional Arguments"):
            section = "optional"
        elif line.startswith("  ") and section:
            name = re.match(r"\s+(\w+)", line).group(1)
            listed[section].add(name)
            if line.rstrip().endswith(": undocumented"):
                listed["undocumented"].add(name)
    return listed


@pytest.mark.parametrize("package, name", sorted(REQUIRED))
def test_roslaunch_lists_every_arg_documented_and_only_true_requirements(package, name,
                                                                        tmp_path):
    listed = ros_args(package, name, ros_home=tmp_path)
    assert listed["required"] | listed["optional"], "no argument listed"
    assert not listed["undocumented"]
    assert listed["required"] == REQUIRED[(package, name)]


def test_the_generated_file_documents_its_args(tmp_path):
    path = write_launch(str(tmp_path / "gen"), TINY, load_scenario(TINY), {})
    listed = ros_args(path, ros_home=tmp_path)
    assert listed["required"] | listed["optional"] == {name for name, _ in ARGS}
    assert not listed["undocumented"]


def operator_table_args() -> List[str]:
    """The arguments in docs/operator.md's factory.launch table (section 2)."""
    text = (REPO / "docs" / "operator.md").read_text(encoding="utf-8")
    table = text.split("| arg | default | meaning |", 1)[1].split("\n\n", 1)[0]
    return re.findall(r"^\| `(\w+)` \|", table, re.M)


def test_the_operator_guide_lists_every_factory_launch_arg():
    path = REPO / "launch" / "launch" / "factory.launch"
    launch_args = [a.get("name") for a in settable_args(path)]
    table = operator_table_args()
    assert len(table) == len(set(table)), "an argument listed twice"
    assert sorted(table) == sorted(launch_args)
    assert "perception" in table


def untracked(directory: Path) -> Set[str]:
    """Untracked and ignored paths under a directory of the git checkout."""
    result = subprocess.run(["git", "status", "--porcelain", "--ignored", "--untracked-files=all",
                             "--", str(directory)], cwd=REPO, capture_output=True, text=True,
                            timeout=60, check=False)
    if result.returncode != 0:
        pytest.skip(f"not a git checkout: {result.stderr.strip()}")
    return {line[3:] for line in result.stdout.splitlines() if line[:2] in ("??", "!!")}


def test_factory_launch_writes_its_generated_file_outside_the_source_tree(tmp_path):
    package = Path(PACKAGES.get_path("factory_bringup"))
    before = untracked(package / "launch")
    ros_home = tmp_path / "ros_home"
    result = subprocess.run(["roslaunch", "--nodes", "factory_bringup", "factory.launch",
                             f"scenario:={TINY}"], capture_output=True, text=True,
                            env=dict(os.environ, ROS_HOME=str(ros_home)), timeout=300,
                            check=False)
    assert result.returncode == 0, result.stderr
    (generated,) = (ros_home / "cogfactory" / "launch").glob("factory*/generated.launch")
    assert "tiny_two_teams" in generated.parent.name
    # marked as factory_bringup's, so roslaunch-check maps the file to a package
    assert rospkg.get_package_name(str(generated.parent)) == "factory_bringup"
    assert untracked(package / "launch") == before
