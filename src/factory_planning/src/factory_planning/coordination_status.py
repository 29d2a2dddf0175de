"""The mediator's state as typed fields (`/mediator/status`, factory_msgs/CoordinationStatus;
DESIGN section 6): what the executors, the watchdog, wait_for_factory and factory_report act
on. `detail` is the one line for people; no reader parses it. ROS-free: the mediator node turns
a `Status` into the message, readers take the message or one read from a bag alike
(`status_fields` also reads an old bag's std_msgs/String status).
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, List, Mapping, Sequence, Tuple

# states: the constants of factory_msgs/CoordinationStatus
COORDINATING = "coordinating"
DONE = "done"
RECOORDINATING = "recoordinating"
RECOORDINATED = "recoordinated"
ERROR = "error"
STATES = (COORDINATING, DONE, RECOORDINATING, RECOORDINATED, ERROR)


@dataclass
class Status:
    """One CoordinationStatus without its header, its fields named as in the message;
    `assignment` is the assignment's stamp as [secs, nsecs] (0, 0: none yet)."""
    state: str
    detail: str
    from_step: int = 0
    teams: List[str] = field(default_factory=list)       # the reporting / named teams
    assigned: List[str] = field(default_factory=list)    # teams latching a new plan
    makespan: int = 0
    assignment: Tuple[int, int] = (0, 0)

    def to_dict(self) -> dict:
        """For the mediator's run store (JSON)."""
        return {"state": self.state, "detail": self.detail, "from_step": self.from_step,
                "teams": list(self.teams), "assigned": list(self.assigned),
                "makespan": self.makespan, "assignment": list(self.assignment)}

    @classmethod
    def from_dict(cls, entry: Mapping[str, Any]) -> "Status":
        """A `to_dict` entry back; KeyError / TypeError / ValueError if it is not one."""
        if entry["state"] not in STATES:
            raise ValueError(f"unknown state {entry['state']!r}")
        secs, nsecs = entry["assignment"]
        return cls(state=str(entry["state"]), detail=str(entry["detail"]),
                   from_step=int(entry["from_step"]), teams=[str(t) for t in entry["teams"]],
                   assigned=[str(t) for t in entry["assigned"]],
                   makespan=int(entry["makespan"]), assignment=(int(secs), int(nsecs)))


def coordinating() -> Status:
    return Status(COORDINATING, "coordinating")


def done(summary: Mapping[str, Any], detail: str, assignment: Tuple[int, int]) -> Status:
    """Every team of the summary (`Mediator.assign_all`) was assigned its commitments."""
    return Status(DONE, detail, teams=[], assigned=list(summary["teams"]),
                  makespan=int(summary["makespan"]), assignment=tuple(assignment))


def recoordinating(from_step: int, reporters: Sequence[str], why: str,
                   assignment: Tuple[int, int]) -> Status:
    """Every executor holds at the boundary of `from_step`; `assignment`: the one in force."""
    return Status(RECOORDINATING, f"recoordinating from step {from_step}: {why}",
                  from_step=from_step, teams=list(reporters), assignment=tuple(assignment))


def recoordinated(summary: Mapping[str, Any], reporters: Sequence[str],
                  assignment: Tuple[int, int]) -> Status:
    """The summary of `mediator.recoordinate`: the teams it assigned latch new plans."""
    info = summary["recoordinated"]
    s = info["from_step"]
    detail = (f"recoordinated from step {s}: global makespan {summary['makespan']}, "
              f"{len(summary['transfers'])} transfer(s) ({info['kept_transfers']} kept); "
              f"assigned {', '.join(info['assigned'])}; optimal for the remaining problem "
              f"from step {s} under the kept transfers")
    return Status(RECOORDINATED, detail, from_step=s, teams=list(reporters),
                  assigned=list(info["assigned"]), makespan=int(summary["makespan"]),
                  assignment=tuple(assignment))


def error(detail: str, teams: Sequence[str] = (), from_step: int = 0) -> Status:
    return Status(ERROR, f"error: {detail}", from_step=from_step, teams=list(teams))


# An old bag's std_msgs/String status (before the typed message): its state is the word
# before the first colon; the step of a re-coordination follows "from step".
_OLD_STEP = re.compile(r"^(?:recoordinating|recoordinated) from step (\d+)")


def status_fields(msg: Any) -> Status:
    """The fields of a CoordinationStatus, one read from a bag, or an old bag's std_msgs/String
    status (state and step from its wording, the only place a sentence is read: an old bag
    has nothing else)."""
    if hasattr(msg, "state"):
        stamp = getattr(msg, "assignment", None)
        return Status(state=msg.state, detail=msg.detail, from_step=msg.from_step,
                      teams=list(msg.teams), assigned=list(msg.assigned),
                      makespan=msg.makespan,
                      assignment=(stamp.secs, stamp.nsecs) if stamp is not None else (0, 0))
    text = str(getattr(msg, "data", msg))
    word = text.split(":", 1)[0].split(" ", 1)[0]
    state = word if word in STATES else ERROR if text.startswith("error") else COORDINATING
    step = _OLD_STEP.match(text)
    return Status(state=state, detail=text, from_step=int(step.group(1)) if step else 0)
