"""The ROS-free run-time half of the `mediator` node (docs/coordination.md): after the first
assignment it relays the lenders' `transfer_out` events to their borrowers, serves the teams'
reports of broken commitments with re-coordinations (one at a time, the rest queued, at most
`~max_recoordinations` per run), and keeps what a restarted mediator needs in its run store.
The node converts messages and calls this class; `team_host.TeamPlannerHost` is its twin on
the team side (STYLE §1).

Every effect goes through `MediatorOutputs` (status, global plan, progress), the teams through
their `TeamClient`s, time through `stamp_now` and background work through `start`, so the tests
drive a whole re-coordination, a report that comes during one, the limit and a restart in the
middle of one on a fake clock with workload-model teams.

The run store holds, besides the global plan and its status: the routed releases (`routes`),
the re-coordinations started (`recoordinations`), the one under way (`recoordinating`: its step
and reports) and the reports queued behind it (`queued`). A mediator restarted while one was
under way runs it again from the same step with the same reports: the teams are still holding
at that step (their executors wait up to `~recoordination_timeout`), and a team assigned by the
killed process is assigned again under a new stamp, so only the new plans count.
"""
from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Sequence, Tuple

from factory_planning import coordination_status
from factory_planning.coordination_progress import Snapshot
from factory_planning.coordination_status import Status
from factory_planning.inputs import one_line
from factory_planning.mediator import (MediatorError, NoCollaboration, PublicFactory,
                                       TeamClient, TransferRelay, recoordinate)
from factory_planning.protocol import Commitment
from factory_planning.recoordination import (BrokenReport, ReportError, ReportQueue,
                                             check_report, pick_step)
from factory_planning.run_store import RunStore, RunStoreError

_log = logging.getLogger(__name__)

Stamp = Tuple[int, int]      # (secs, nsecs), as a ROS time


class MediatorOutputs(Protocol):
    """Where the host's results go (the node: latched topics)."""

    def status(self, status: Status) -> None: ...

    def plan(self, summary: Mapping[str, Any], stamp: Stamp) -> None: ...

    def progress(self, snapshot: Snapshot) -> None: ...

    def progress_failed(self) -> None: ...


@dataclass(frozen=True)
class AddressedRelease:
    """A lender's release, addressed: the borrower, the robot's type and its borrowed name."""
    robot: str
    from_team: str
    step: int
    to_team: str
    robot_type: str
    borrowed_as: str


@dataclass(frozen=True)
class ReportReply:
    """The answer to a report: accepted (started or queued) or refused with a one-line error."""
    accepted: bool
    queued: bool = False
    error: str = ""


def report_to_dict(report: BrokenReport) -> Dict[str, Any]:
    return {"team": report.team, "step": report.step, "reason": report.reason,
            "broken": [[c.kind, c.robot_type, c.count, c.step] for c in report.broken]}


def report_from_dict(entry: Mapping[str, Any]) -> BrokenReport:
    """Raises ValueError (or KeyError/TypeError) on an entry this module did not write."""
    broken = tuple(Commitment(str(k), str(t), int(n), int(s)) for k, t, n, s in entry["broken"])
    step = entry["step"]
    if isinstance(step, bool) or not isinstance(step, int):
        raise ValueError(f"step {step!r} is not a whole number")
    return BrokenReport(str(entry["team"]), step, broken, str(entry["reason"]))


class MediatorHost:
    """The mediator after its first assignment (or a restart after it): the relay, the
    re-coordinator, its queue and its run store. Thread-safe: reports, releases and steps come
    from the node's callback threads, a re-coordination runs on `start`'s thread."""

    def __init__(self, factory: PublicFactory, clients: Sequence[TeamClient],
                 summary: Mapping[str, Any], status: Status, outputs: MediatorOutputs, *,
                 stamp_now: Callable[[], Stamp], store: Optional[RunStore] = None,
                 lead: int, limit: int, used: int = 0,
                 routed: Sequence[Sequence[Any]] = (),
                 start: Optional[Callable[[Callable[[], None]], None]] = None):
        self.factory = factory
        self.clients = {c.name: c for c in clients}
        self.summary: Mapping[str, Any] = summary
        self.status = status            # the Status last published
        self.outputs = outputs
        self.stamp_now = stamp_now
        self.store = store
        self.lead = lead                # [steps] ~recoordination_lead
        self.queue = ReportQueue(limit, used=used)
        self.start = start or _thread
        self.steps: Dict[str, int] = {}  # team -> the step its executor is at
        self.lock = threading.RLock()
        self.routed = [list(r) for r in routed if isinstance(r, (list, tuple)) and len(r) == 3]
        self.relay = self._new_relay(summary["transfers"])

    def save_assignment(self, stamp: Stamp) -> None:
        """Keep the first assignment (the global plan, its status and stamp) for a restart."""
        with self.lock:
            self._keep(summary=self.summary, status=self.status.to_dict(), routes=self.routed,
                       stamp=list(stamp), recoordinating=None, queued=[])

    # ------------------------------------------------------------------ a restart

    @classmethod
    def restore(cls, state: Mapping[str, Any], factory: PublicFactory,
                clients: Sequence[TeamClient], outputs: MediatorOutputs, **options: Any
                ) -> "MediatorHost":
        """A host from a previous process's run store (`state`, with `status` as written by
        this module). Publishes the plan and status again; a re-coordination that was under way
        runs again (same step, same reports), its queue kept. Raises ValueError on a state this
        module did not write."""
        status = Status.from_dict(state["status"])
        used = state.get("recoordinations", 0)
        if isinstance(used, bool) or not isinstance(used, int) or used < 0:
            used = 0
        host = cls(factory, clients, state["summary"], status, outputs, used=used,
                   routed=state.get("routes", []), **options)
        stamp = state.get("stamp") or [0, 0]
        outputs.plan(host.summary, (int(stamp[0]), int(stamp[1])))
        outputs.status(status)
        under_way = state.get("recoordinating")
        queued = [report_from_dict(e) for e in state.get("queued", [])]
        if isinstance(under_way, Mapping):
            reports = [report_from_dict(e) for e in under_way["reports"]]
            s = under_way["step"]
            if isinstance(s, bool) or not isinstance(s, int) or not reports:
                raise ValueError(f"re-coordination under way: step {s!r}, "
                                 f"{len(reports)} report(s)")
            with host.lock:
                host.queue.busy = True
                host.queue.queued = queued
            why = "; ".join(r.why() for r in reports)
            _log.warning("mediator: restarted during the re-coordination from step %d (%s); "
                         "running it again", s, why)
            host.start(lambda: host._run(reports, s, why))
        elif queued:
            # Killed between two re-coordinations: the queued reports are served now.
            with host.lock:
                host.queue.busy = True
                host.queue.queued = queued
                host._finished(ok=True)
        return host

    # ------------------------------------------------------------------ the relay

    def _new_relay(self, transfers: Sequence[Mapping[str, Any]]) -> TransferRelay:
        relay = TransferRelay(list(transfers))
        for from_team, step, robot in self.routed:
            relay.route(from_team, step, robot)
        return relay

    def release(self, from_team: Any, step: Any, robot: Any) -> Optional[AddressedRelease]:
        """A lender's `transfer_out` addressed from the transfers, or None (logged) if it
        matches none. The routed releases are kept, so a restart or a re-coordination routes
        them again in their order (the kept transfers keep their robots and borrowed names)."""
        with self.lock:
            route = self.relay.route(from_team, step, robot)
            if route is not None and [from_team, step, robot] not in self.routed:
                self.routed.append([from_team, step, robot])
                self._keep(routes=self.routed)
        if route is None:
            _log.error("mediator: transfer_out of %s by %s at step %s matches no transfer of "
                       "the global plan; not relayed", one_line(robot, 60),
                       one_line(from_team, 60), one_line(step, 20))
            return None
        to_team, robot_type, borrowed_as = route
        _log.info("mediator: %s leaves %s for %s as %s", robot, from_team, to_team, borrowed_as)
        return AddressedRelease(robot, from_team, step, to_team, robot_type, borrowed_as)

    # ------------------------------------------------------------------ re-coordination

    def team_step(self, team: str, step: int) -> None:
        """A team's executor reached `step` (`<team>/execution/step`)."""
        with self.lock:
            self.steps[team] = step

    def report(self, team: Any, step: Any, broken: Sequence[Commitment],
               reason: Any) -> ReportReply:
        """A team cannot keep `broken` from `step`: re-coordinate now, or queue it behind the
        one under way, or refuse it (a bad report; the run's limit reached: ERROR)."""
        try:
            team, step, reason = check_report(self.factory.teams, self.factory.max_makespan,
                                              team, step, broken, reason)
        except ReportError as err:
            _log.warning("mediator: report refused: %s", err)
            return ReportReply(False, error=one_line(err))
        report = BrokenReport(team, step, tuple(broken), reason)
        with self.lock:
            verdict = self.queue.offer(report)
            if verdict == ReportQueue.START:
                self._begin([report])
            elif verdict == ReportQueue.QUEUED:
                self._keep(queued=[report_to_dict(r) for r in self.queue.queued])
        if verdict == ReportQueue.QUEUED:
            _log.warning("mediator: %s; queued behind the re-coordination under way",
                         report.why())
            return ReportReply(True, queued=True)
        if verdict == ReportQueue.OVER_LIMIT:
            self._over_limit([report])
            return ReportReply(False, error=self._limit_text([report]))
        return ReportReply(True)

    def _begin(self, reports: List[BrokenReport]) -> None:
        """Start one re-coordination for `reports` (called with the lock held)."""
        s = pick_step(max(r.step for r in reports), [r.team for r in reports],
                      dict(self.steps),
                      {t: v["makespan"] for t, v in self.summary["teams"].items()}, self.lead)
        why = "; ".join(r.why() for r in reports)
        status = coordination_status.recoordinating(s, [r.team for r in reports], why,
                                                    self.status.assignment)
        self._keep(recoordinations=self.queue.used, status=status.to_dict(),
                   recoordinating={"step": s, "reports": [report_to_dict(r) for r in reports]},
                   queued=[report_to_dict(r) for r in self.queue.queued])
        self._publish(status)
        _log.warning("mediator: %s; re-coordinating from step %d", why, s)
        self.start(lambda: self._run(reports, s, why))

    def _run(self, reports: List[BrokenReport], s: int, why: str) -> None:
        first = reports[0]
        assignment = self.stamp_now()
        for client in self.clients.values():
            client.assignment = assignment
        try:
            summary = recoordinate(self.factory, self.clients, self.summary, s, first.team,
                                   list(first.broken),
                                   progress=lambda m: _log.info("mediator: %s", m),
                                   also={r.team: list(r.broken) for r in reports[1:]},
                                   on_progress=self.outputs.progress)
        except (NoCollaboration, MediatorError) as err:
            self.outputs.progress_failed()
            status = coordination_status.error(
                f"re-coordination from step {s} after {why} failed: {one_line(err, 400)}",
                teams=[r.team for r in reports], from_step=s)
            with self.lock:
                self._keep(status=status.to_dict(), recoordinating=None, queued=[])
                self._publish(status)
                self.queue.finished(ok=False)
            _log.critical("mediator: re-coordination from step %d failed: %s", s, err)
            return
        status = coordination_status.recoordinated(summary, [r.team for r in reports],
                                                   assignment)
        stamp = self.stamp_now()
        with self.lock:
            self.summary = summary
            self.relay = self._new_relay(summary["transfers"])
            self._keep(summary=summary, status=status.to_dict(), stamp=list(stamp),
                       recoordinating=None)
            self.outputs.plan(summary, stamp)
            self._publish(status)
            _log.warning("mediator: %s", status.detail)
            self._finished(ok=True)

    def _finished(self, ok: bool) -> None:
        """The current re-coordination ended (lock held): start the queued ones, or stop the
        run if they would pass the limit."""
        verdict, waiting = self.queue.finished(ok=ok)
        self._keep(queued=[])
        if verdict == ReportQueue.START:
            self._begin(waiting)
        elif verdict == ReportQueue.OVER_LIMIT:
            self._over_limit(waiting)

    def _limit_text(self, reports: Sequence[BrokenReport]) -> str:
        teams = ", ".join(r.team for r in reports)
        return (f"team {teams} reported broken commitments, but the run has used its "
                f"{self.queue.limit} re-coordination(s) (~max_recoordinations); not "
                "re-coordinated")

    def _over_limit(self, reports: Sequence[BrokenReport]) -> None:
        status = coordination_status.error(
            f"{'; '.join(r.why() for r in reports)}: {self._limit_text(reports)}",
            teams=[r.team for r in reports])
        with self.lock:
            self._keep(status=status.to_dict())
            self._publish(status)
        _log.critical("mediator: %s", status.detail)

    # ------------------------------------------------------------------ plumbing

    def _publish(self, status: Status) -> None:
        self.status = status
        self.outputs.status(status)

    def _keep(self, **entries: Any) -> None:
        if self.store is None:
            return
        try:
            self.store.update(**entries)
        except RunStoreError as err:
            _log.warning("mediator: %s; a restart would not know it", err)


def _thread(work: Callable[[], None]) -> None:
    threading.Thread(target=work, daemon=True).start()
