"""detect_tags, the offline check of a camera (no roscore): tags drawn by OpenCV's own copy of
the AprilTag family (cv2.aruco, independent of libapriltag) at known pixels, 20 px small."""

import os
import subprocess

import cv2
import numpy as np
import pytest

DETECT_TAGS = os.environ.get("DETECT_TAGS", "detect_tags")


def run(*args):
    return subprocess.run([DETECT_TAGS, *args], capture_output=True, text=True, timeout=60)


@pytest.fixture()
def photo(tmp_path):
    """Tag 3 with a 20 px black square at x 40..60, y 50..70; tag 17, 40 px, at x 200..240,
    y 100..140 (pixel i covering [i, i+1), libapriltag's convention)."""
    family = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
    img = np.full((200, 300), 255, np.uint8)
    img[50:70, 40:60] = cv2.aruco.drawMarker(family, 3, 20)
    img[100:140, 200:240] = cv2.aruco.drawMarker(family, 17, 40)
    path = tmp_path / "floor.png"
    cv2.imwrite(str(path), img)
    return str(path)


def parse(stdout):
    out = {}
    for line in stdout.splitlines():
        fields = line.split()
        assert len(fields) == 9, line
        out[int(fields[0])] = [(float(fields[i]), float(fields[i + 1])) for i in range(1, 9, 2)]
    return out


def test_small_tags_are_found_at_full_resolution_with_their_corners(photo):
    result = run(photo)
    assert result.returncode == 0, result.stderr
    tags = parse(result.stdout)
    assert sorted(tags) == [3, 17]
    for tag, (x0, y0, side) in {3: (40, 50, 20), 17: (200, 100, 40)}.items():
        corners = tags[tag]
        expected = {(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)}
        for x, y in corners:
            assert min(np.hypot(x - ex, y - ey) for ex, ey in expected) < 0.35, (tag, corners)
        # libapriltag's order winds counter-clockwise as the tag is seen: negative shoelace
        # area in image coordinates (y down).
        area = sum(
            corners[i][0] * corners[(i + 1) % 4][1] - corners[(i + 1) % 4][0] * corners[i][1]
            for i in range(4)
        )
        assert area < 0, corners


def test_decimation_loses_the_small_tag(photo):
    tags = parse(run(photo, "--decimate", "4").stdout)
    assert 3 not in tags


def test_unreadable_images_are_one_line_and_exit_2(photo, tmp_path):
    broken = tmp_path / "broken.png"
    broken.write_text("not an image")
    result = run(str(broken), photo, str(tmp_path / "missing.jpg"))
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if not line.startswith("#")]
    assert len(errors) == 2
    assert errors[0] == (
        f"detect_tags: {broken}: cannot read the image "
        "(not an image format OpenCV decodes, or truncated)"
    )
    assert errors[1].startswith(
        f"detect_tags: {tmp_path / 'missing.jpg'}: cannot open (no such file"
    )
    assert sorted(parse(result.stdout)) == [3, 17]  # the good image is still read


def test_bad_arguments_exit_2_with_the_reason(photo):
    result = run(photo, "--family", "tag99h1")
    assert result.returncode == 2
    assert "family: 'tag99h1' is not supported" in result.stderr
    assert run(photo, "--decimate", "zero").returncode == 2
    assert run().returncode == 2
