"""replay.launch as roslaunch reads it: the bag's clock and rate and start passed to rosbag
play, rviz only with a display (headless-safe), the rviz layout of the bag's own teams, and a
missing bag refused with one line (no roscore: roslaunch only parses)."""
import math
import os
import subprocess

import genpy
import pytest
import rosbag
import yaml
from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage

from factory_msgs.msg import ObstacleGrid


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("bag") / "run.bag")
    transform = TransformStamped()
    transform.header.frame_id, transform.child_frame_id = "map", "cell_a/workspace"
    transform.transform.translation.x = 1.0
    transform.transform.rotation.w = math.cos(0.0)
    with rosbag.Bag(path, "w") as out:
        out.write("/tf_static", TFMessage(transforms=[transform]), t=genpy.Time(10))
        out.write("/cell_a/obstacles", ObstacleGrid(team="cell_a", width=4, height=2,
                                                    cell_size=0.5), t=genpy.Time(11))
    return path


def roslaunch(tmp_path, *args, display=None):
    env = dict(os.environ, ROS_HOME=str(tmp_path))
    env.pop("DISPLAY", None)
    if display:
        env["DISPLAY"] = display
    return subprocess.run(["roslaunch", *args], capture_output=True, text=True, env=env,
                          timeout=120, check=False)


def test_headless_without_a_display_and_rviz_with_one(tmp_path, bag):
    result = roslaunch(tmp_path, "--nodes", "factory_bringup", "replay.launch", f"bag:={bag}")
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["/factory_player"]
    result = roslaunch(tmp_path, "--nodes", "factory_bringup", "replay.launch", f"bag:={bag}",
                       display=":99")
    assert result.returncode == 0, result.stderr
    # with rviz, the recorded JPEG AR views are decompressed for its image displays
    assert sorted(result.stdout.split()) == ["/ar_view_decompress", "/factory_player", "/rviz"]


def test_the_player_gets_the_clock_rate_start_and_bag(tmp_path, bag):
    result = roslaunch(tmp_path, "--args", "/factory_player", "factory_bringup",
                       "replay.launch", f"bag:={bag}", "rate:=2.5", "start:=30")
    assert result.returncode == 0, result.stderr
    words = result.stdout.split()
    assert words[1:5] == ["--clock", "--rate=2.5", "--start=30", bag]


def test_rviz_gets_the_layout_of_the_bags_teams(tmp_path, bag):
    result = roslaunch(tmp_path, "--dump-params", "factory_bringup", "replay.launch",
                       f"bag:={bag}", display=":99")
    assert result.returncode == 0, result.stderr
    params = yaml.safe_load(result.stdout)
    assert params["/use_sim_time"] is True
    with open(params["/factory/rviz_config"], encoding="utf-8") as stream:
        layout = yaml.safe_load(stream)
    groups = [d["Name"] for d in layout["Visualization Manager"]["Displays"]
              if d["Class"] == "rviz/Group"]
    assert groups == ["cell_a"]


def test_a_missing_bag_is_refused_with_one_line(tmp_path):
    result = roslaunch(tmp_path, "--nodes", "factory_bringup", "replay.launch",
                       f"bag:={tmp_path / 'none.bag'}")
    assert result.returncode != 0
    ours = [line for line in result.stderr.splitlines() if line.startswith("rviz_config:")]
    assert ours == [f"rviz_config: {tmp_path / 'none.bag'}: no such bag file; check the path"]
