"""Recorded camera images, ROS-free: the JPEG frames of a bag (sensor_msgs/CompressedImage as
compressed_image_transport names them, `<image>/compressed`) back to rgb8 pixels, for the
report's pictures and for rviz in a replay. OpenCV decodes; a frame it cannot decode is
refused with one line, never half an image."""
from __future__ import annotations

from typing import Tuple

import numpy as np

COMPRESSED_SUFFIX = "/compressed"


class ImageError(ValueError):
    """A recorded frame that is not an image this module reads (one line)."""


def decode_jpeg(fmt: str, data: bytes) -> np.ndarray:
    """The rgb8 pixels (H x W x 3) of a CompressedImage's `format` and `data`."""
    import cv2
    kind = fmt.split(";")[-1].strip().split(" ")[0] if fmt else ""
    if kind not in ("jpeg", "png", ""):
        raise ImageError(f"compressed image format {fmt!r}: expected jpeg or png")
    buffer = np.frombuffer(bytes(data), dtype=np.uint8)
    bgr = cv2.imdecode(buffer, cv2.IMREAD_COLOR) if buffer.size else None
    if bgr is None:
        raise ImageError(f"a {len(buffer)}-byte compressed image that OpenCV cannot decode")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def raw_topic(compressed_topic: str) -> str:
    """`/team1/ar_view_throttled/compressed` -> `/team1/ar_view_throttled`."""
    if not compressed_topic.endswith(COMPRESSED_SUFFIX):
        raise ImageError(f"{compressed_topic} is not a compressed image topic "
                         f"(<image>{COMPRESSED_SUFFIX})")
    return compressed_topic[:-len(COMPRESSED_SUFFIX)]


def rgb8_fields(rgb: np.ndarray) -> Tuple[int, int, int, bytes]:
    """height, width, step and data of a sensor_msgs/Image rgb8 holding `rgb`."""
    height, width = rgb.shape[:2]
    return height, width, width * 3, np.ascontiguousarray(rgb, dtype=np.uint8).tobytes()
