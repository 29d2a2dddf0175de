"""detect_tags, the offline check of a camera (no roscore): tags drawn by OpenCV's own copy of
the AprilTag family (cv2.aruco, independent of libapriltag) at known pixels, 20 px small."""

import os
import subprocess
import tempfile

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
        f"detect_tags: {broken}: not an image this reads (PNG, JPEG, PGM/PPM or BMP)"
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


def run_measured(*args):
    """(exit code, stdout, stderr, peak resident memory [MB]) of one detect_tags run."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        process = subprocess.Popen([DETECT_TAGS, *args], stdout=out, stderr=err)
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return (process.returncode, out.read().decode(), err.read().decode(),
                usage.ru_maxrss / 1024)


def huge_png(path, side=20000):
    """A valid 431 KB PNG of side x side white pixels (zlib squeezes the rows)."""
    import struct
    import zlib

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + \
            struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    packer = zlib.compressobj(9)
    row = b"\0" + b"\xff" * side
    data = b"".join(packer.compress(row) for _ in range(side)) + packer.flush()
    header = struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", data)
                     + chunk(b"IEND", b""))


def test_bad_images_are_refused_in_one_line_before_decoding(photo, tmp_path):
    """Each bad image: exit 2, exactly our one line (libpng/libjpeg print nothing), no tags,
    and under 200 MB. Before the checks, 1-2 px tall images crashed libapriltag, the huge PNG
    took 4 GB and the truncated JPEG was read with exit 0."""
    img = cv2.imread(photo, cv2.IMREAD_GRAYSCALE)
    jpeg = cv2.imencode(".jpg", img)[1].tobytes()
    png = open(photo, "rb").read()
    cases = {
        "tall1.png": (cv2.imencode(".png", np.zeros((1, 50), np.uint8))[1].tobytes(),
                      "png of 50x1 px; each side must be 3..16384 px"),
        "tall2.jpg": (cv2.imencode(".jpg", np.zeros((2, 50), np.uint8))[1].tobytes(),
                      "jpeg of 50x2 px; each side must be 3..16384 px"),
        "half.jpg": (jpeg[:len(jpeg) // 2], "truncated JPEG"),
        "half.png": (png[:len(png) // 2], "truncated PNG"),
        "cut.jpg": (jpeg[:len(jpeg) // 2] + b"\xff\xd9",
                    "the jpeg decoder reported: Corrupt JPEG data"),
        "flipped.png": (png[:png.index(b"IDAT") + 60] + bytes([png[png.index(b"IDAT") + 60] ^ 0x55])
                        + png[png.index(b"IDAT") + 61:], "the png decoder reported: libpng error"),
        "text.tiff": (b"II*\0 not really", "not an image this reads (PNG, JPEG, PGM/PPM or BMP)"),
    }
    for name, (data, _) in cases.items():
        (tmp_path / name).write_bytes(data)
    huge_png(tmp_path / "huge.png")
    cases["huge.png"] = (b"", "png of 20000x20000 px; each side must be 3..16384 px")
    for name, (_, expected) in cases.items():
        code, out, err, peak_mb = run_measured(str(tmp_path / name))
        assert code == 2, (name, err)
        assert out == "", name
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"detect_tags: {tmp_path / name}: "), err
        assert expected in err, (name, err)
        assert peak_mb < 200, (name, peak_mb)
    assert (tmp_path / "huge.png").stat().st_size < 500_000


def test_the_smallest_safe_image_runs(tmp_path):
    path = tmp_path / "three.png"
    cv2.imwrite(str(path), np.zeros((3, 50), np.uint8))
    result = run(str(path))
    assert result.returncode == 0 and result.stdout == "", result.stderr


def look_alikes(tmp_path):
    """Random 8 px black/white blocks, slightly blurred: texture with no tag in it, as a
    patterned floor or a poster gives."""
    rng = np.random.default_rng(1)
    paths = []
    for k in range(20):
        blocks = (rng.random((60, 80)) > 0.5).astype(np.uint8) * 255
        image = cv2.GaussianBlur(cv2.resize(blocks, (640, 480), interpolation=cv2.INTER_NEAREST),
                                 (5, 5), 1.5)
        path = tmp_path / f"blocks{k}.png"
        cv2.imwrite(str(path), image)
        paths.append(str(path))
    return paths


def test_tag16h5_look_alikes_are_not_tags_by_default(tmp_path):
    """tag16h5's codes are 5 bits apart: a decoder correcting 2 bits finds tags in texture.
    Its default corrects none; real 16h5 tags (drawn by OpenCV's aruco) are all found."""
    family = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_16h5)
    img = np.full((200, 300), 255, np.uint8)
    for tag, x in ((4, 20), (9, 120), (21, 220)):
        img[60:120, x:x + 60] = cv2.aruco.drawMarker(family, tag, 60)
    real = tmp_path / "real16h5.png"
    cv2.imwrite(str(real), img)
    blocks = look_alikes(tmp_path)
    permissive = run(*blocks, "--family", "tag16h5", "--max-hamming", "2", "--min-margin", "0")
    assert len(permissive.stdout.splitlines()) > 0  # the look-alikes exist
    default = run(*blocks, "--family", "tag16h5")
    assert default.returncode == 0 and default.stdout == "", default.stdout
    assert sorted(parse(run(str(real), "--family", "tag16h5").stdout)) == [4, 9, 21]


def test_decoding_options_are_checked(photo):
    for option, value, expected in (("--max-hamming", "3", "max_hamming: 3 is outside 0..2"),
                                    ("--max-hamming", "1.5", "not a whole number"),
                                    ("--min-margin", "-1", "must be >= 0")):
        result = run(photo, option, value)
        assert result.returncode == 2 and expected in result.stderr, result.stderr
    assert sorted(parse(run(photo, "--max-hamming", "0", "--min-margin", "50").stdout)) == [3, 17]
