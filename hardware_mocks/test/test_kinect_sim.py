"""The mock Kinect's renderer (no roscore): geometry, noise, faults, determinism, the world."""
import math

import numpy as np
import pytest

from factory_hardware_mocks.kinect_sim import (Box, Cylinder, KinectSim, PinholeModel, World, cell_box,
                                               default_body_pose, optical_pose, rotation)
from factory_planning.scenario import Workspace

POSE = (1.25, -0.4, 2.2, 0.0, 1.089, math.pi / 2)   # team1 of the toy factory, 5 x 3 cells of 0.5 m
TEAM1 = Workspace(width=5, height=3, pit_stop=(1, 1), obstacles=frozenset({(3, 2)}), cell_size=0.5)


def test_default_pose_sees_the_whole_grid_and_matches_the_detector_tests():
    pose = default_body_pose(2.5, 1.5)
    assert pose == pytest.approx(POSE, abs=1e-3)
    sim = KinectSim(PinholeModel(), pose)
    uvz = sim.project(np.array([[0, 0, 0], [2.5, 1.5, 0]]))
    assert np.all((uvz[:, 0] > 0) & (uvz[:, 0] < 640) & (uvz[:, 1] > 0) & (uvz[:, 1] < 480))


def test_noise_free_floor_comes_back_at_z_zero_in_the_optical_convention():
    sim = KinectSim(PinholeModel(), POSE, depth_noise=0.0, dropout=0.0, quantise=False)
    cloud = sim.frame([], [])
    assert cloud.shape == (480, 640, 3) and cloud.dtype == np.float32
    valid = np.isfinite(cloud[..., 2])
    assert valid.mean() > 0.9
    assert np.all(cloud[valid][:, 2] > 0), "optical z points forward"
    w = sim.to_workspace(cloud)
    w = w[np.isfinite(w[:, 2])]
    assert np.abs(w[:, 2]).max() < 1e-4
    # image right (u up) is the body's -y: looking north, that is east (+x)
    row = cloud[240]
    assert row[600, 0] > 0 and sim.to_workspace(row[600:601])[0, 0] > sim.to_workspace(row[100:101])[0, 0]


def test_a_box_top_is_seen_at_its_height_and_its_edges_have_no_depth():
    box = cell_box(TEAM1, (3, 2), 0.25, 0.05)
    assert (box.min_x, box.min_y, box.max_x, box.max_y) == pytest.approx((1.05, 0.55, 1.45, 0.95))
    sim = KinectSim(PinholeModel(), POSE, depth_noise=0.0, dropout=0.0, quantise=False)
    w = sim.to_workspace(sim.frame([box], []))
    ok = np.isfinite(w[:, 2])
    inside = ok & (w[:, 0] > 1.1) & (w[:, 0] < 1.4) & (w[:, 1] > 0.6) & (w[:, 1] < 0.9)
    assert inside.sum() > 500
    assert np.allclose(w[inside, 2], 0.25, atol=1e-4)
    # the depth step at the box's near top edge leaves a band without depth in the image
    depth = sim.true_depth([box], [])
    cloud = sim.frame([box], [])
    jumps = np.abs(np.diff(depth, axis=0)) > 0.1
    assert jumps.any() and np.all(np.isnan(cloud[1:][jumps][:, 2]))


def test_a_robot_cylinder_is_rendered():
    sim = KinectSim(PinholeModel(), POSE, depth_noise=0.0, dropout=0.0, quantise=False)
    w = sim.to_workspace(sim.frame([], [Cylinder(0.25, 0.75, 0.15, 0.35)]))
    top = np.isfinite(w[:, 2]) & (np.hypot(w[:, 0] - 0.25, w[:, 1] - 0.75) < 0.1)
    assert top.sum() > 100 and np.allclose(w[top, 2], 0.35, atol=1e-4)


def test_depth_noise_grows_with_z_squared_and_is_quantised():
    sim = KinectSim(PinholeModel(), POSE, dropout=0.0, seed=3, quantise=False)
    truth = sim.true_depth([], [])
    z = sim.frame([], [])[..., 2]
    ok = np.isfinite(z)
    err = (z - truth)[ok]
    rel = err / truth[ok] ** 2
    assert 2.4e-3 < rel.std() < 3.3e-3
    q = KinectSim(PinholeModel(), POSE, dropout=0.0, seed=3).frame([], [])[..., 2]
    disparity = 525.0 * 0.075 / q[np.isfinite(q)]
    assert np.allclose(disparity * 8, np.round(disparity * 8), atol=1e-3), "disparity in 1/8 px"


def test_dropouts_dead_band_and_range():
    sim = KinectSim(PinholeModel(), POSE, dropout=0.05, seed=4)
    cloud = sim.frame([], [])
    assert np.all(np.isnan(cloud[:, :8]))
    nan_share = np.isnan(cloud[:, 8:, 2]).mean()
    assert 0.04 < nan_share < 0.2
    far = KinectSim(PinholeModel(), (1.25, -0.4, 2.2, 0.0, 0.2, math.pi / 2), max_range=4.5).frame([], [])
    w = far[..., 2]
    assert np.nanmax(w) <= 4.5 * 1.05


def test_same_seed_same_frames():
    a = KinectSim(PinholeModel(), POSE, seed=9).frame([Box(1, 1, 0, 1.2, 1.2, 0.1)], [])
    b = KinectSim(PinholeModel(), POSE, seed=9).frame([Box(1, 1, 0, 1.2, 1.2, 0.1)], [])
    c = KinectSim(PinholeModel(), POSE, seed=10).frame([Box(1, 1, 0, 1.2, 1.2, 0.1)], [])
    assert np.array_equal(a, b, equal_nan=True)
    assert not np.array_equal(a, c, equal_nan=True)


def test_optical_pose_looks_along_the_bodys_x():
    body = (0.0, 0.0, 1.0, 0.0, 0.5, 0.3)
    opt = optical_pose(body)
    forward = rotation(*opt[3:]) @ np.array([0, 0, 1.0])
    assert np.allclose(forward, rotation(*body[3:]) @ np.array([1.0, 0, 0]))


def test_world_add_and_remove_by_cell_box_and_name():
    world = World(TEAM1)
    assert len(world.boxes()) == 1
    a = world.add("", (4, 1), 0.0, [])
    assert a == "obstacle_1" and world.added[a].max_z == pytest.approx(0.20)
    b = world.add("crate", None, 0.0, [0.1, 0.1, 0.0, 0.3, 0.3, 0.05])
    assert world.remove("", (1, 1)) == [b]
    assert world.remove(a, None) == [a]
    assert len(world.boxes()) == 1
    for args, message in [(("", (6, 1), 0.0, []), "off the 5x3 grid"), (("", None, 0.0, [1, 2]), "box has 2 numbers"),
                          (("", None, 0.0, [0, 0, 0, 0, 1, 1]), "empty"), (("", (1, 1), -1.0, []), "negative")]:
        with pytest.raises(ValueError, match=message):
            world.add(*args)
    world.add("x", (1, 1), 0.0, [])
    with pytest.raises(ValueError, match="named 'x' exists"):
        world.add("x", (1, 2), 0.0, [])
    with pytest.raises(ValueError, match="no added obstacle named 'y'"):
        world.remove("y", None)
    with pytest.raises(ValueError, match="over cell \\(5,3\\)"):
        world.remove("", (5, 3))


def test_camera_info_reading_names_what_is_wrong():
    m = PinholeModel.from_camera_info({"image_width": 640, "image_height": 480,
                                       "camera_matrix": {"data": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1]}}, "k.yaml")
    assert m == PinholeModel()
    with pytest.raises(ValueError, match="k.yaml: not a camera calibration"):
        PinholeModel.from_camera_info({"image_width": 640}, "k.yaml")


@pytest.mark.parametrize("width, height", [(3.0, 2.0), (4.0, 2.5), (2.4, 2.4)])
def test_a_floor_too_large_for_the_south_mounting_is_seen_from_above_within_range(width, height):
    pose = default_body_pose(width, height)
    uvz = KinectSim(PinholeModel(), pose).project(
        np.array([[0, 0, 0], [width, 0, 0], [0, height, 0], [width, height, 0]]))
    assert np.all((uvz[:, 0] > 0) & (uvz[:, 0] < 640) & (uvz[:, 1] > 0) & (uvz[:, 1] < 480))
    assert np.all(uvz[:, 2] < 4.0)


def test_a_floor_no_kinect_sees_whole_is_refused_naming_it():
    with pytest.raises(ValueError, match=r"no Kinect mounting sees all of a 6 x 4\.5 m floor"):
        default_body_pose(6.0, 4.5)
