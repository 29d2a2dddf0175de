"""Routes the library's log records (loggers under `factory_planning`) to rosout, so a node's
messages from the ROS-free core reach /rosout, the node's log file and the screen like its
own rospy.log* calls."""
from __future__ import annotations

import logging
import os

import rospy

from factory_planning.logs import LIBRARY_LOGGER


class _RosoutHandler(logging.Handler):
    def emit(self, record: logging.LogRecord) -> None:
        try:
            message = self.format(record)
        except Exception:  # noqa: BLE001 - a broken record must not stop the node
            self.handleError(record)
            return
        if record.levelno >= logging.CRITICAL:
            rospy.logfatal(message)
        elif record.levelno >= logging.ERROR:
            rospy.logerr(message)
        elif record.levelno >= logging.WARNING:
            rospy.logwarn(message)
        elif record.levelno >= logging.INFO:
            rospy.loginfo(message)
        else:
            rospy.logdebug(message)


def to_rosout() -> None:
    """Send the library's records at INFO and above (DEBUG with FACTORY_PLANNER_DEBUG) to
    rosout; call once after rospy.init_node. Idempotent."""
    logger = logging.getLogger(LIBRARY_LOGGER)
    logger.setLevel(logging.DEBUG if os.environ.get("FACTORY_PLANNER_DEBUG") else logging.INFO)
    logger.propagate = False
    if not any(isinstance(h, _RosoutHandler) for h in logger.handlers):
        logger.addHandler(_RosoutHandler())
