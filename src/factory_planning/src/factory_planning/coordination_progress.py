"""What the mediator is doing while it coordinates, for the people watching a long coordination
(`/mediator/progress`, factory_msgs/CoordinationProgress): the phase, the global makespan L (the
step bound) being tried and the range still open, the questions answered so far, the teams
answering right now and the teams still computing their local plans.

`ProgressTracker` is fed by the mediator (`Mediator(on_progress=…)`) and hands out snapshots;
`Throttle` keeps the publishing rate bounded; `progress_text` is the one line that
wait_for_factory, the rviz label and the factory report show. It reads fields by name, so it
takes a snapshot, a CoordinationProgress message or one read from a bag alike. ROS-free.
"""
from __future__ import annotations

import dataclasses
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable, List, Optional

# phases: the constants of factory_msgs/CoordinationProgress
OWN_MAKESPANS = "own_makespans"      # each team's own minimum makespan (Q1)
SEARCHING = "searching"              # global makespans L with transfers (Q2, Q3, the solver)
EARLIEST_LENDS = "earliest_lends"    # the chosen lenders' earliest lend steps
ASSIGNING = "assigning"              # the teams plan under their commitments
DONE = "done"                        # every team has its local plan
FAILED = "failed"                    # no global plan, or a team failed

PERIOD_S = 0.5                       # [s] at most 2 snapshots a second on /mediator/progress


@dataclass
class Snapshot:
    """One CoordinationProgress, its fields named as in the message."""
    phase: str = OWN_MAKESPANS
    from_step: int = 0               # 0: the first coordination; s: re-coordination from s
    horizon: int = 0                 # the global makespan L being tried (0: none)
    lowest: int = 0                  # the L still open: lowest..highest
    highest: int = 0
    best: int = 0                    # the smallest L known to work so far (0: none yet)
    questions: int = 0               # answered by the teams so far
    inferred: int = 0                # settled by monotonicity, never asked
    rounds: int = 0
    teams_asked: List[str] = field(default_factory=list)       # answering a batch right now
    teams_planning: List[str] = field(default_factory=list)    # local plans under way
    teams_planned: List[str] = field(default_factory=list)     # local plans ready
    elapsed_s: float = 0.0           # [s] since the coordination started


class ProgressTracker:
    """The mediator's progress so far; every `update` hands a copy to `emit`. Thread-safe: the
    teams' local plans finish on the mediator's worker threads."""

    def __init__(self, emit: Optional[Callable[[Snapshot], None]], from_step: int = 0,
                 clock: Callable[[], float] = time.monotonic):
        self.emit = emit
        self.clock = clock
        self.started = clock()
        self.state = Snapshot(from_step=from_step)
        self.lock = threading.RLock()

    def update(self, **changes: Any) -> None:
        if self.emit is None:
            return
        with self.lock:
            self.state = dataclasses.replace(self.state, **changes,
                                             elapsed_s=round(self.clock() - self.started, 3))
            snapshot = dataclasses.replace(self.state)
        self.emit(snapshot)

    def planned(self, team: str) -> None:
        """`team`'s local plan is ready (or it failed: it is no longer planning)."""
        if self.emit is None:
            return
        with self.lock:
            self.update(teams_planning=[t for t in self.state.teams_planning if t != team],
                        teams_planned=self.state.teams_planned + [team])


class Throttle:
    """At most one snapshot per `period_s`: one offered sooner is held, and the newest held one
    goes out at the next `flush` after the period (a timer calls it), so the last state is
    never lost and the rate stays bounded."""

    def __init__(self, publish: Callable[[Any], None], period_s: float = PERIOD_S,
                 clock: Callable[[], float] = time.monotonic):
        self.publish = publish
        self.period_s = period_s
        self.clock = clock
        self.last: Optional[float] = None
        self.pending: Any = None
        self.lock = threading.Lock()

    def offer(self, item: Any) -> None:
        with self.lock:
            self.pending = item
        self.flush()

    def flush(self) -> None:
        with self.lock:
            now = self.clock()
            if self.pending is None or (self.last is not None
                                        and now - self.last < self.period_s):
                return
            item, self.pending, self.last = self.pending, None, now
        self.publish(item)


def _names(teams: Any) -> str:
    return ", ".join(teams)


def progress_text(p: Any) -> str:
    """One line for people: `searching L = 19 (open 18..20, best so far 21); 57 questions
    answered, 12 inferred, in 9 rounds; asking team1, team2 (at 14 s)`."""
    if p.phase == OWN_MAKESPANS:
        what = "each team's own minimum makespan"
    elif p.phase == SEARCHING:
        what = f"trying global makespan L = {p.horizon}" if p.horizon else "searching"
        if p.lowest <= p.highest:
            what += f" (open {p.lowest}..{p.highest}"
            what += f", best so far {p.best})" if p.best else ")"
        elif p.best:
            what += f" (best so far {p.best})"
    elif p.phase == EARLIEST_LENDS:
        what = f"global makespan {p.best}: the lenders' earliest lend steps"
    elif p.phase == ASSIGNING:
        what = f"global makespan {p.best}: local plans"
        if p.teams_planning:
            what += f", still planning {_names(p.teams_planning)}"
        if p.teams_planned:
            what += f" ({_names(p.teams_planned)} ready)"
    elif p.phase == DONE:
        what = f"done: global makespan {p.best}, every local plan ready"
    elif p.phase == FAILED:
        what = "failed"
    else:
        what = p.phase
    if p.from_step:
        what = f"re-coordinating from step {p.from_step}: {what}"
    asked = f"{p.questions} question(s) answered"
    if p.inferred:
        asked += f", {p.inferred} inferred"
    if p.rounds:
        asked += f", in {p.rounds} round(s)"
    line = f"{what}; {asked}"
    if p.teams_asked:
        line += f"; asking {_names(p.teams_asked)}"
    return f"{line} (at {p.elapsed_s:.0f} s)"     # the snapshot's time: it changes by events
