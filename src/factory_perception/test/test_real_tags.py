"""detect_tags on real photos no one here took (data/real/README.md: NASA Swarmathon, tag36h11,
CC BY-SA 2.0), checked against methods that share no code with libapriltag's decoder:

- OpenCV's aruco (DICT_APRILTAG_36h11) finds tags on its own; each must be reported by
  detect_tags with the same id and every corner within 1 px;
- every tag detect_tags reports is sampled again here (the quad warped to its 8 x 8 cells by
  OpenCV, cells thresholded by Otsu): a black border and bits nearest to the reported id.
"""

import os
import pathlib
import subprocess

import cv2
import numpy as np
import pytest

DETECT_TAGS = os.environ.get("DETECT_TAGS", "detect_tags")
PHOTOS = sorted((pathlib.Path(__file__).parent / "data" / "real").glob("*.jpg"))
FAMILY = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
CELLS = FAMILY.markerSize + 2  # 6 x 6 bits inside a one-cell black border
CELL_PX = 10


def detect_tags(photo: pathlib.Path) -> list[tuple[int, np.ndarray]]:
    result = subprocess.run([DETECT_TAGS, str(photo)], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    tags = []
    for line in result.stdout.splitlines():
        fields = line.split()
        tags.append((int(fields[0]), np.array(fields[1:], float).reshape(4, 2)))
    return tags


def aruco_tags(gray: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """OpenCV's detector with its AprilTag-style corner refinement, whose corners use
    libapriltag's pixel convention (its plain contour corners sit 0.5 px off and scatter
    by 1-4 px on tags 20-30 px wide)."""
    parameters = cv2.aruco.DetectorParameters_create()
    parameters.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_APRILTAG
    corners, ids, _ = cv2.aruco.detectMarkers(gray, FAMILY, parameters=parameters)
    if ids is None:
        return []
    return [(int(i), c.reshape(4, 2).astype(float)) for i, c in zip(ids.ravel(), corners)]


def sampled_bits(gray: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """The quad's CELLS x CELLS cells, 1 = white. Each cell is read against a black level
    fitted to the border cells and a white level fitted to the ring of white paper round the
    tag, both planes over the tag, as light on a cube face varies from one side to the other."""
    side = (CELLS + 2) * CELL_PX  # with the white ring
    square = np.array([[1, 1], [CELLS + 1, 1], [CELLS + 1, CELLS + 1], [1, CELLS + 1]],
                      np.float32) * CELL_PX
    warp = cv2.getPerspectiveTransform(corners.astype(np.float32), square)
    patch = cv2.warpPerspective(gray, warp, (side, side), flags=cv2.INTER_LINEAR)
    # The centre of each cell, away from the blur at the cell edges.
    cells = patch.reshape(CELLS + 2, CELL_PX, CELLS + 2, CELL_PX)[:, 3:-3, :, 3:-3]
    level = cells.mean(axis=(1, 3))
    rows, cols = np.mgrid[0:CELLS + 2, 0:CELLS + 2]
    ring = np.maximum(abs(rows - (CELLS + 1) / 2), abs(cols - (CELLS + 1) / 2))
    design = np.stack([rows.ravel(), cols.ravel(), np.ones(rows.size)], axis=1)

    def plane(mask):
        coefficients, *_ = np.linalg.lstsq(design[mask.ravel()], level[mask], rcond=None)
        return (design @ coefficients).reshape(level.shape)

    white = plane(ring == (CELLS + 1) / 2)
    black = plane(ring == (CELLS - 1) / 2)
    bits = (level > (white + black) / 2).astype(np.uint8)
    return bits[1:-1, 1:-1]


def nearest_ids(bits: np.ndarray) -> tuple[int, list[int]]:
    """(smallest Hamming distance over rotations, the ids at that distance)."""
    data = np.ascontiguousarray(bits[1:-1, 1:-1])
    distances = [FAMILY.getDistanceToId(data, i, True) for i in range(len(FAMILY.bytesList))]
    best = min(distances)
    return best, [i for i, d in enumerate(distances) if d == best]


def test_the_photos_are_there():
    assert len(PHOTOS) == 3, PHOTOS


@pytest.mark.parametrize("photo", PHOTOS, ids=lambda p: p.stem)
def test_every_tag_opencv_finds_is_found_with_its_corners_within_1_px(photo):
    gray = cv2.imread(str(photo), cv2.IMREAD_GRAYSCALE)
    reference = aruco_tags(gray)
    found = detect_tags(photo)
    assert len(reference) >= 3, "the reference should see several tags on these photos"
    orders = set()
    for tag, corners in reference:
        centre = corners.mean(axis=0)
        match = min(found, key=lambda t: np.linalg.norm(t[1].mean(axis=0) - centre))
        assert np.linalg.norm(match[1].mean(axis=0) - centre) < 2, (tag, centre, found)
        assert match[0] == tag
        # Each reported corner near one reference corner, each reference corner used once.
        order = tuple(int(np.argmin(np.hypot(*(corners - p).T))) for p in match[1])
        assert sorted(order) == [0, 1, 2, 3], (corners, match[1])
        error = np.hypot(*(corners[list(order)] - match[1]).T).max()
        assert error < 1.0, (tag, centre, error)
        orders.add(order)
    # The corner order is a convention: the same one on every tag, whatever its rotation.
    assert len(orders) == 1, orders


def across(corners: np.ndarray) -> float:
    """The quad's narrowest width [px]: its area over its longest side."""
    x, y = corners.T
    area = abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))) / 2
    return area / np.hypot(*(corners - np.roll(corners, 1, axis=0)).T).max()


@pytest.mark.parametrize("photo", PHOTOS, ids=lambda p: p.stem)
def test_every_reported_tag_decodes_again_to_its_id(photo):
    """Tags at least 16 px across (2 px a cell) with their white ring in the image: under
    that, cube tops seen edge-on, a cell is a pixel and a fixed grid misreads it."""
    gray = cv2.imread(str(photo), cv2.IMREAD_GRAYSCALE)
    height, width = gray.shape
    checked = 0
    for tag, corners in detect_tags(photo):
        centre = corners.mean(axis=0)
        ring = centre + (corners - centre) * (CELLS + 2) / CELLS
        if across(corners) < 2 * CELLS or not (
                (ring >= 0).all() and (ring[:, 0] < width).all() and (ring[:, 1] < height).all()):
            continue
        checked += 1
        # The reported winding and its mirror: the code is read in whichever is the tag's.
        readings = [sampled_bits(gray, c) for c in (corners, corners[::-1])]
        (distance, ids), bits = min(((nearest_ids(b), b) for b in readings),
                                    key=lambda reading: reading[0][0])
        border = np.concatenate([bits[0], bits[-1], bits[:, 0], bits[:, -1]])
        assert border.sum() <= 1, (tag, centre, bits)
        # detect_tags corrects at most 1 bit for tag36h11 by default; the sampling here may
        # misread one more cell.
        assert distance <= 2 and ids == [tag], (tag, centre, distance, ids)
    assert checked >= 5, f"only {checked} tags large enough to read again"
