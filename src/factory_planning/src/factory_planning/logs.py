"""Where the library's log records go. Library modules log to loggers under
`factory_planning` (never print); a front end picks the destination once: `cogfactory` and
its worker processes print warnings on stderr (`to_stderr`), ROS nodes send everything to
rosout (`factory_planning.ros.logs.to_rosout`)."""
from __future__ import annotations

import logging
import os
import sys

LIBRARY_LOGGER = "factory_planning"


class _PrefixFormatter(logging.Formatter):
    """`<prefix>: <level>: <message>`, the CLI's one-line form."""

    def __init__(self, prefix: str):
        super().__init__()
        self._prefix = prefix

    def format(self, record: logging.LogRecord) -> str:
        return f"{self._prefix}: {record.levelname.lower()}: {record.getMessage()}"


class _StderrHandler(logging.Handler):
    """Writes to the sys.stderr of the moment (tests and tools swap it)."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            sys.stderr.write(self.format(record) + "\n")
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - logging must never raise
            self.handleError(record)


def to_stderr(prefix: str = "cogfactory") -> None:
    """Library warnings (and, with FACTORY_PLANNER_DEBUG set, debug lines) on stderr as
    `<prefix>: warning: ...`; idempotent."""
    logger = logging.getLogger(LIBRARY_LOGGER)
    logger.setLevel(logging.DEBUG if os.environ.get("FACTORY_PLANNER_DEBUG") else logging.WARNING)
    if not any(isinstance(h, _StderrHandler) for h in logger.handlers):
        handler = _StderrHandler()
        handler.setFormatter(_PrefixFormatter(prefix))
        logger.addHandler(handler)
