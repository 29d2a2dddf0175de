"""The factory's monitored topics in one place: what record.launch records (and why), what the
report reads and what the rviz layout shows. Team topics live in the team's namespace
(`/<team>/plan`); robot frames are `<robot>/base_link` in tf. ROS-free.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import List, Tuple

# factory-wide
MEDIATOR_PLAN = "/mediator/plan"              # global plan (latched)
MEDIATOR_STATUS = "/mediator/status"          # coordinating | done: ... | error: ... (latched)
MEDIATOR_PROGRESS = "/mediator/progress"      # factory_msgs/CoordinationProgress (latched, 2 Hz)
FACTORY_RUN = "/factory/run"                  # the watchdog: running | how the run ended (latched)
FACTORY_OPERATOR = "/factory/operator"        # the operator's pause / resume / abort (latched)
TRANSFER_EVENTS = "/transfer_events"          # factory_msgs/TransferEvent
FACTORY_MARKERS = "/factory/markers"          # every team's markers, one namespace per team
TF = "/tf"
TF_STATIC = "/tf_static"
ROSOUT = "/rosout_agg"                        # warnings and errors of every node
DIAGNOSTICS = "/diagnostics"                  # perception's health

# per team, relative to /<team>
PLAN = "plan"                                 # factory_msgs/Plan (latched; replans add more)
OBSTACLES = "obstacles"                       # factory_msgs/ObstacleGrid (latched)
OBSTACLE_GRID = "obstacle_grid"               # nav_msgs/OccupancyGrid (latched)
OBSTACLE_MARKERS = "obstacle_markers"         # perception's MarkerArray
EXECUTION_STATUS = "execution/status"         # factory_msgs/ExecutionStatus (latched)
ROBOT_POSES = "robot_poses"                   # AprilTag localisation: factory_msgs/RobotPoseArray
TAG_DETECTIONS = "tag_detections"             # AprilTag detections
AR_VIEW = "ar_view_throttled"                 # the AR overlay for rviz (1 Hz, half size, raw)
AR_VIEW_JPEG = "ar_view_throttled/compressed"  # the same as JPEG: what a bag records

TEAM_NAME = "[a-z][a-z0-9_]*"                 # docs/decisions.md: names


def team_topic(team: str, name: str) -> str:
    return f"/{team}/{name}"


def team_of(topic: str) -> str:
    """The namespace of a team topic: `/team1/execution/status` -> `team1`."""
    return topic.strip("/").split("/")[0]


@dataclass(frozen=True)
class Recorded:
    """One entry of the record list: a topic name or regex, and who needs it."""
    pattern: str
    why: str


TEAM_RECORDED = (PLAN, OBSTACLES, OBSTACLE_GRID, OBSTACLE_MARKERS, EXECUTION_STATUS,
                 ROBOT_POSES, TAG_DETECTIONS, AR_VIEW_JPEG)

# The record list: everything the report and a replay need.
RECORD: Tuple[Recorded, ...] = (
    Recorded(MEDIATOR_PLAN, "the global plan: makespans and transfers (report: planned side)"),
    Recorded(MEDIATOR_STATUS, "coordination result and errors (report: timeline)"),
    Recorded(MEDIATOR_PROGRESS, "what the mediator did while it coordinated: bounds tried, "
                                "questions, teams planning (report: coordination, timeline)"),
    Recorded(FACTORY_RUN, "how the run ended, naming what failed, where and when (report)"),
    Recorded(FACTORY_OPERATOR, "the operator's pauses, resumes and abort (report: operator, "
                               "timeline)"),
    Recorded(TRANSFER_EVENTS, "transfers as they happen (report: actual transfer steps; "
                              "replay: transfers in flight)"),
    Recorded(f"/{TEAM_NAME}/({'|'.join(re.escape(t) for t in TEAM_RECORDED)})",
             "each team's plans, obstacles, execution status and localisation (report: "
             "executed side, replans, obstacle changes; replay: every team display)"),
    Recorded(FACTORY_MARKERS, "workspace, path, robot and transfer markers (replay)"),
    Recorded(TF, "robot poses map -> <robot>/base_link (report: trajectories; replay)"),
    Recorded(TF_STATIC, "workspace and camera frames (report: workspace pictures; replay)"),
    Recorded(ROSOUT, "warnings and errors of every node (report: faults)"),
    Recorded(DIAGNOSTICS, "perception health (report: faults)"),
)


def record_regex() -> str:
    """The one regex for `rosbag record --regex` (rosbag matches whole topic names)."""
    return "|".join(f"({r.pattern})" for r in RECORD)


def recorded(topic: str) -> bool:
    return re.fullmatch(record_regex(), topic) is not None


def replayed(topic: str) -> bool:
    """Whether a replay has the topic: recorded, or an image whose JPEG (`<topic>/compressed`)
    is recorded, which replay.launch decompresses again (ar_view_decompress)."""
    return recorded(topic) or recorded(f"{topic}/compressed")


def team_topics(team: str) -> List[str]:
    return [team_topic(team, name) for name in TEAM_RECORDED]
