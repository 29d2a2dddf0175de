"""Recorded JPEG frames back to pixels (factory_monitoring.images), no roscore."""
import cv2
import numpy as np
import pytest

from factory_monitoring.images import ImageError, decode_jpeg, raw_topic, rgb8_fields


def jpeg_of(rgb):
    ok, data = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                            [cv2.IMWRITE_JPEG_QUALITY, 95])
    assert ok
    return data.tobytes()


def test_a_frame_comes_back_in_rgb_order_at_its_size():
    rgb = np.zeros((24, 32, 3), dtype=np.uint8)
    rgb[:, :16] = (255, 0, 0)                  # red left half: channel order must survive
    out = decode_jpeg("rgb8; jpeg compressed bgr8", jpeg_of(rgb))
    assert out.shape == (24, 32, 3)
    assert out[12, 4, 0] > 200 and out[12, 4, 2] < 60
    assert out[12, 28].max() < 60
    height, width, step, data = rgb8_fields(out)
    assert (height, width, step, len(data)) == (24, 32, 96, 24 * 32 * 3)


@pytest.mark.parametrize("fmt, data, message", [
    ("rgb8; jpeg compressed bgr8", b"", "cannot decode"),
    ("rgb8; jpeg compressed bgr8", b"\xff\xd8\xff\xe0 not really", "cannot decode"),
    ("16UC1; compressedDepth", b"\x00" * 20, "expected jpeg or png"),
])
def test_what_is_not_a_jpeg_frame_is_refused_with_one_line(fmt, data, message):
    with pytest.raises(ImageError, match=message):
        decode_jpeg(fmt, data)


def test_the_raw_topic_of_a_compressed_one():
    assert raw_topic("/team1/ar_view_throttled/compressed") == "/team1/ar_view_throttled"
    with pytest.raises(ImageError):
        raw_topic("/team1/ar_view_throttled")
