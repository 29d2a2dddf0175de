"""The neutral mediator (DESIGN §1.2, §4): finds the robot transfers giving the minimum global
makespan from the teams' yes/no answers alone, then collects the local plans.

It knows the public factory parameters (`cogfactory view --public`) and the team names, nothing
about any workspace. Teams are reached through :class:`TeamClient` (in-process planners, worker
processes or ROS services). Search:

1. each team's own minimum makespan, by a binary search on Q1;
2. from the worst of them downwards, one global makespan L at a time (monotone: if teams can
   collaborate within L they can within L + 1, so the first L that fails ends the search):
   teams that finish alone are lenders, the others borrowers; earliest lend / latest borrow
   steps by binary searches on Q2 / Q3, run side by side so each round is one batch per team:
   exact on the side with fewer teams, on the other only at the steps that compare with those
   answers (arrival = lend + delay against a deadline); then FINDCOLLABORATION_n;
3. each team is told only its own commitments and answers with success and its makespan
   (`assign_all`); the local plans stay in the teams. The mediator's result is a summary:
   global makespan, per-team makespans, transfers, optimality flags (the `/mediator/plan`
   message). An operator who owns every team assembles the full plan from it and the teams'
   own plans (`factory_planning.assembly`).

At run time `TransferRelay` addresses the lenders' `transfer_out` events (which name no
borrower) from the transfers alone.

Answers are cached per team and extended by monotonicity (:class:`protocol.AnswerCache`, the
rule the teams' query engines use too), so no question is asked twice and many are never asked.
"""
from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Sequence, Tuple

from factory_planning import limits
from factory_planning.assembly import borrowed_slots
from factory_planning.collaboration import CollaborationInstance, solve
from factory_planning.coordination_progress import (ASSIGNING, DONE, EARLIEST_LENDS,
                                                    OWN_MAKESPANS, SEARCHING, ProgressTracker,
                                                    Snapshot)
from factory_planning.inputs import describe
from factory_planning.plan_schema import is_name
from factory_planning.protocol import BORROW, LEND, Q1, Q2, Q3, AnswerCache, Commitment, Query
from factory_planning.scenario import DelayOverride, TransferSpec, transfer_delay

Progress = Callable[[str], None]
OnProgress = Callable[[Snapshot], None]     # typed progress (/mediator/progress)
Row = Tuple[str, int, str, int]       # (team, count, type, step) of lend_earliest / borrow_latest


@dataclass(frozen=True)
class Assignment:
    """A team's reply to its commitments: all the mediator learns of its local plan."""
    makespan: int
    optimal: bool = True           # the secondary cost was proven optimal


class TeamClient(Protocol):
    """How the mediator reaches one team."""

    name: str

    def answer_batch(self, queries: Sequence[Query]) -> List[bool]:
        """Answers to yes/no questions, in order."""

    def assign(self, commitments: Sequence[Commitment], horizon: int) -> Assignment:
        """The team plans under its commitments within `horizon` steps and keeps the plan;
        the reply is its makespan and whether its cost is proven optimal."""


class MediatorError(Exception):
    """A team failed to answer or the inputs are inconsistent; one line for the operator."""


class NoCollaboration(Exception):
    """No global plan within the factory's horizon; `own` holds each team's own best makespan
    (None where the team cannot finish alone)."""

    def __init__(self, horizon: int, own: Dict[str, Optional[int]]):
        alone = ", ".join(f"{team} {'cannot finish alone' if m is None else f'alone in {m}'}"
                          for team, m in own.items())
        super().__init__(f"no global plan within max_makespan {horizon}, even with transfers "
                         f"({alone}); raise max_makespan or add robots")
        self.horizon = horizon
        self.own = own


@dataclass
class PublicFactory:
    """The mediator's whole knowledge: DESIGN §3 `factory:` section and the team names."""
    name: str
    max_makespan: int
    transfer: TransferSpec
    teams: List[str]

    @classmethod
    def from_view(cls, view: Any) -> "PublicFactory":
        """Reads `cogfactory view --public`, checking every value it uses (names, integers
        within the limits), since a node's parameter is input like any other."""
        def fail(where: str, found: Any, rule: str) -> None:
            raise MediatorError(f"public factory parameters: {where}: {describe(found)} "
                                f"{rule}; pass the output of `cogfactory view SCENARIO "
                                "--public`")

        def name(value: Any, where: str) -> str:
            if not is_name(value):
                fail(where, value, "is not a name")
            return value

        def integer(value: Any, where: str, highest: int, lowest: int = 0) -> int:
            if isinstance(value, bool) or not isinstance(value, int) or not (
                    lowest <= value <= highest):
                fail(where, value, f"is not a whole number in {lowest}..{highest}")
            return value

        def mapping(value: Any, where: str) -> Dict[Any, Any]:
            if not isinstance(value, dict):
                fail(where, value, "is not a mapping")
            return value

        view = mapping(view, "<top level>")
        factory = mapping(view.get("factory"), "factory")
        teams = view.get("teams")
        if not isinstance(teams, list) or not 1 <= len(teams) <= limits.MAX_TEAMS:
            fail("teams", teams, f"is not a list of 1..{limits.MAX_TEAMS} team names")
        teams = [name(t, f"teams[{i}]") for i, t in enumerate(teams)]
        if len(set(teams)) != len(teams):
            fail("teams", teams, "names a team twice")
        transfer = mapping(factory.get("transfer", {}), "factory.transfer")
        bounds = mapping(transfer.get("max_robots", {}), "factory.transfer.max_robots")
        if len(bounds) > limits.MAX_ROBOT_TYPES:
            fail("factory.transfer.max_robots", bounds, f"has more than "
                 f"{limits.MAX_ROBOT_TYPES} types")
        max_robots = {name(x, "factory.transfer.max_robots"): integer(
            m, f"factory.transfer.max_robots.{x}", limits.MAX_TRANSFER_ROBOTS)
            for x, m in bounds.items()}
        raw_delays = transfer.get("delays", [])
        if not isinstance(raw_delays, list) or len(raw_delays) > (
                len(teams) ** 2 * max(1, len(max_robots))):
            fail("factory.transfer.delays", raw_delays, "is not a list of delay overrides")
        delays = []
        for i, d in enumerate(raw_delays):
            d = mapping(d, f"factory.transfer.delays[{i}]")
            delays.append(DelayOverride(name(d.get("from"), f"delays[{i}].from"),
                                        name(d.get("to"), f"delays[{i}].to"),
                                        name(d.get("type"), f"delays[{i}].type"),
                                        integer(d.get("steps"), f"delays[{i}].steps",
                                                limits.MAX_DELAY)))
        spec = TransferSpec(max_robots=max_robots, delays=tuple(delays),
                            delay=integer(transfer.get("delay", 0), "factory.transfer.delay",
                                          limits.MAX_DELAY))
        return cls(name=name(factory.get("name"), "factory.name"),
                   max_makespan=integer(factory.get("max_makespan"), "factory.max_makespan",
                                        limits.MAX_MAKESPAN, 1),
                   transfer=spec, teams=teams)

    @property
    def types(self) -> List[str]:
        return [x for x, m in self.transfer.max_robots.items() if m > 0]

    def delay(self, lender: str, borrower: str, robot_type: str) -> int:
        return transfer_delay(self.transfer, lender, borrower, robot_type)


@dataclass
class MediatorStats:
    queries: Dict[str, int] = field(default_factory=dict)     # questions asked, per team
    inferred: int = 0                                          # answered by monotonicity
    t_query_s: float = 0.0
    t_coord_s: float = 0.0
    t_local_s: float = 0.0
    horizons: List[int] = field(default_factory=list)          # global makespans examined
    # One computer per team: per round of questions the slowest team's CPU seconds, summed
    # (None once a client does not report its CPU time), and the slowest local plan.
    distributed_query_s: Optional[float] = 0.0
    distributed_local_s: Optional[float] = None
    rounds: int = 0                                            # rounds of questions

    def to_dict(self) -> Dict[str, Any]:
        def rounded(value: Optional[float]) -> Optional[float]:
            return None if value is None else round(value, 3)
        return {"queries": sum(self.queries.values()), "queries_per_team": dict(self.queries),
                "inferred": self.inferred, "t_query_s": round(self.t_query_s, 3),
                "t_coord_s": round(self.t_coord_s, 3), "t_local_s": round(self.t_local_s, 3),
                "horizons": list(self.horizons), "rounds": self.rounds,
                "distributed_query_s": rounded(self.distributed_query_s),
                "distributed_local_s": rounded(self.distributed_local_s)}


@dataclass
class Coordination:
    """The outcome of the search: the global makespan and the transfers f(i, j, l, u, x)."""
    makespan: int
    own: Dict[str, Optional[int]]
    transfers: List[Tuple[str, str, int, int, str]]    # (lender, borrower, lend step, count, type)

    def commitments(self, factory: PublicFactory) -> Dict[str, List[Commitment]]:
        result: Dict[str, List[Commitment]] = {team: [] for team in factory.teams}
        for lender, borrower, step, count, robot_type in self.transfers:
            result[lender].append(Commitment(LEND, robot_type, count, step))
            arrival = step + factory.delay(lender, borrower, robot_type)
            result[borrower].append(Commitment(BORROW, robot_type, count, arrival))
        return {team: sorted(c) for team, c in result.items()}


class _AnswerBook:
    """One team's answers so far; asks the team only what monotonicity does not settle."""

    def __init__(self, client: TeamClient, stats: MediatorStats):
        self.client = client
        self.stats = stats
        self.known = AnswerCache()
        self.last_cpu_s: Optional[float] = 0.0     # of the last `ask` (0: nothing was asked)
        stats.queries.setdefault(client.name, 0)

    def lookup(self, query: Query) -> Optional[bool]:
        return self.known.lookup(query)

    def ask(self, queries: Sequence[Query]) -> List[bool]:
        self.last_cpu_s = 0.0
        pending = []
        for query in dict.fromkeys(queries):
            if self.lookup(query) is None:
                pending.append(query)
            else:
                self.stats.inferred += 1
        if pending:
            try:
                answers = self.client.answer_batch(pending)
            except Exception as err:  # any transport failure names the team
                raise MediatorError(f"team {self.client.name} did not answer "
                                    f"{len(pending)} question(s): {err}") from None
            if len(answers) != len(pending):
                raise MediatorError(f"team {self.client.name} gave {len(answers)} answers to "
                                    f"{len(pending)} questions")
            self.stats.queries[self.client.name] += len(pending)
            self.last_cpu_s = getattr(self.client, "last_cpu_s", None)
            for query, answer in zip(pending, answers):
                self.known.add(query, answer)
        return [self.lookup(q) for q in queries]


@dataclass
class _Search:
    """A binary search for the boundary of a monotone yes/no function of the step l, over the
    candidate steps `steps` (ascending): the smallest candidate answered yes (Q2, want_min) or
    the largest (Q3)."""
    make: Callable[[int], Query]
    steps: Sequence[int]
    want_min: bool
    found: Optional[int] = None
    probes: int = 0
    lo: int = 0              # index range of the candidates still open
    hi: int = -1

    def __post_init__(self) -> None:
        self.hi = len(self.steps) - 1

    def probe(self) -> Optional[int]:
        if self.lo > self.hi:
            return None
        self.probes += 1
        if self.probes == 1:
            # The easiest step first: if even that is a no, there is nothing to search.
            return self.steps[self.hi if self.want_min else self.lo]
        middle = (self.lo + self.hi) // 2 if self.want_min else (self.lo + self.hi + 1) // 2
        return self.steps[middle]

    def update(self, step: int, yes: bool) -> None:
        index = self.steps.index(step)
        if yes:
            self.found = step
            if self.want_min:
                self.hi = index - 1
            else:
                self.lo = index + 1
        elif self.want_min:
            self.lo = index + 1
        else:
            self.hi = index - 1


class Mediator:
    """`from_step` s > 0: a re-coordination; every question is asked from step s (the teams
    answer about the remaining problem from their own state at s), lend steps are searched in
    s..L and arrivals in s+1..L (docs/coordination.md). `progress` gets a line for the log at
    each milestone; `on_progress` a `coordination_progress.Snapshot` at every change (the
    bound tried, each round of questions, each local plan ready)."""

    def __init__(self, factory: PublicFactory, clients: Sequence[TeamClient],
                 progress: Optional[Progress] = None, from_step: int = 0,
                 on_progress: Optional[OnProgress] = None):
        names = [c.name for c in clients]
        if sorted(names) != sorted(factory.teams):
            raise MediatorError(f"teams {', '.join(factory.teams)} expected, clients for "
                                f"{', '.join(names)} given")
        self.factory = factory
        self.clients = {c.name: c for c in clients}
        self.stats = MediatorStats()
        self.books = {c.name: _AnswerBook(c, self.stats) for c in clients}
        self.progress = progress or (lambda message: None)
        self.pool = ThreadPoolExecutor(max_workers=max(1, len(clients)))
        self.from_step = from_step
        self.tracker = ProgressTracker(on_progress, from_step)

    def _counted(self, **changes: Any) -> None:
        """A progress update with the questions counted so far."""
        self.tracker.update(questions=sum(self.stats.queries.values()),
                            inferred=self.stats.inferred, rounds=self.stats.rounds, **changes)

    # -- answering in parallel across teams ----------------------------------------------------

    def _parallel(self, work: Dict[str, Callable[[], Any]]) -> Dict[str, Any]:
        futures = {team: self.pool.submit(job) for team, job in work.items()}
        return {team: future.result() for team, future in futures.items()}

    def _run_searches(self, searches: Dict[str, List[_Search]]) -> None:
        """Advance every team's searches round by round; one batch per team per round."""
        while True:
            batches: Dict[str, List[Tuple[_Search, int]]] = {}
            for team, team_searches in searches.items():
                probes = [(s, s.probe()) for s in team_searches]
                probes = [(s, step) for s, step in probes if step is not None]
                if probes:
                    batches[team] = probes
            if not batches:
                return
            answers = self._ask_round({team: [search.make(step) for search, step in batch]
                                       for team, batch in batches.items()})
            for team, batch in batches.items():
                for (search, step), yes in zip(batch, answers[team]):
                    search.update(step, yes)

    def _add_distributed(self, cpu: Sequence[Optional[float]]) -> None:
        """One round on one computer per team takes as long as its slowest team."""
        if self.stats.distributed_query_s is not None:
            self.stats.distributed_query_s = (None if None in cpu else
                                              self.stats.distributed_query_s + max(cpu))

    # -- the search ----------------------------------------------------------------------------

    def own_makespans(self) -> Dict[str, Optional[int]]:
        k = self.factory.max_makespan
        s = self.from_step
        searches = {team: [_Search(lambda L: Query(Q1, L, from_step=s),
                                   range(max(1, s), k + 1), want_min=True)]
                    for team in self.factory.teams}
        self._run_searches(searches)
        return {team: s[0].found for team, s in searches.items()}

    def coordinate(self) -> Coordination:
        started = time.monotonic()
        self._counted(phase=OWN_MAKESPANS)
        own = self.own_makespans()
        k = self.factory.max_makespan
        self.progress("own makespans: " + ", ".join(
            f"{t} {m if m is not None else f'> {k}'}" for t, m in own.items()))
        alone = [m for m in own.values() if m is not None]
        best = Coordination(max(alone), own, []) if len(alone) == len(own) else None
        # The smallest L with a collaboration, by bisection (collaborating within L implies
        # collaborating within L + 1). Below every team's own makespan there is no lender.
        lo = min(alone) if alone else k + 1
        hi = best.makespan - 1 if best else k
        while lo <= hi:
            horizon = (lo + hi) // 2
            self._counted(phase=SEARCHING, horizon=horizon, lowest=lo, highest=hi,
                          best=best.makespan if best else 0)
            self.stats.horizons.append(horizon)
            transfers = self._collaboration_at(horizon, own)
            if transfers is None:
                self.progress(f"L = {horizon}: no collaboration")
                lo = horizon + 1
            else:
                self.progress(f"L = {horizon}: collaboration with {len(transfers)} transfer(s)")
                best = Coordination(horizon, own, transfers)
                hi = horizon - 1
        if best is not None and best.transfers:
            self._counted(phase=EARLIEST_LENDS, horizon=0, lowest=1, highest=0,
                          best=best.makespan)
            best.transfers = self._earliest_lends(best.makespan, best.transfers)
        self.stats.t_query_s = time.monotonic() - started - self.stats.t_coord_s
        if best is None:
            raise NoCollaboration(k, own)
        return best

    def _collaboration_at(self, horizon: int, own: Dict[str, Optional[int]]
                          ) -> Optional[List[Tuple[str, str, int, int, str]]]:
        lenders = [t for t, m in own.items() if m is not None and m <= horizon]
        borrowers = [t for t in self.factory.teams if t not in lenders]
        if not lenders or not borrowers:
            return None
        types = self.factory.types
        bounds = self.factory.transfer.max_robots
        # from step s: no lend before s, no arrival before s + 1 (both are under way or history)
        first_arrival = self.from_step + 1 if self.from_step else 0
        if first_arrival > horizon:
            return None
        # The side with fewer teams is searched exactly; the other only at the steps that
        # compare differently with those answers (docs/coordination.md, "Thresholds").
        if len(lenders) <= len(borrowers):
            rows = self._lenders_first(lenders, borrowers, horizon, first_arrival)
        else:
            rows = self._borrowers_first(lenders, borrowers, horizon, first_arrival)
        if rows is None:
            return None
        lend_earliest, borrow_latest = rows
        delays = [(i, j, x, self.factory.delay(i, j, x))
                  for i in lenders for j in borrowers for x in types]
        instance = CollaborationInstance(types=types, max_robots={x: bounds[x] for x in types},
                                         horizon=horizon, delay=delays,
                                         lend_earliest=lend_earliest, borrow_latest=borrow_latest,
                                         teams=list(self.factory.teams), source=f"L={horizon}")
        result = solve(instance)
        self.stats.t_coord_s += result.seconds
        if not result.exists:
            return None
        return sorted((str(i), str(j), int(l), int(u), str(x)) for i, j, l, u, x in result.f)

    def _lenders_first(self, lenders: List[str], borrowers: List[str], horizon: int,
                       first_arrival: int) -> Optional[Tuple[List[Row], List[Row]]]:
        """Exact earliest lends; latest borrows only among the arrivals the offers give.
        None when some borrower cannot be served."""
        types, bounds = self.factory.types, self.factory.transfer.max_robots
        self.progress(f"L = {horizon}: asking {len(borrowers)} borrower(s), then "
                      f"{len(lenders)} lender(s), then the borrowers at the offers' arrivals")
        # Which types can help each borrower at all: its easiest Q3 per type (the most robots,
        # arriving first). A borrower that no type helps cannot be served.
        easiest = {j: [Query(Q3, horizon, x, bounds[x], first_arrival, self.from_step)
                       for x in types] for j in borrowers}
        answers = self._ask_round(easiest)
        helps = {j: [q.robot_type for q, yes in zip(easiest[j], answers[j]) if yes]
                 for j in borrowers}
        if not all(helps.values()):
            return None
        needed = {x for xs in helps.values() for x in xs}
        lend_earliest = self._boundaries(
            {i: [(x, m, range(self.from_step, horizon + 1)) for x in types if x in needed
                 for m in range(1, bounds[x] + 1)] for i in lenders}, Q2, horizon, want_min=True)
        # An arrival before the first step a borrower is asked about compares like that step.
        arrivals = {(j, x): sorted({max(first_arrival, l + self.factory.delay(i, j, x))
                                    for i, _m, y, l in lend_earliest if y == x}
                                   & set(range(first_arrival, horizon + 1)))
                    for j in borrowers for x in helps[j]}
        borrow_latest = self._boundaries(
            {j: [(x, m, arrivals[(j, x)]) for x in helps[j] for m in range(1, bounds[x] + 1)]
             for j in borrowers}, Q3, horizon, want_min=False)
        if {row[0] for row in borrow_latest} != set(borrowers):
            return None                  # a borrower cannot finish with any offered help
        return lend_earliest, borrow_latest

    def _borrowers_first(self, lenders: List[str], borrowers: List[str], horizon: int,
                         first_arrival: int) -> Optional[Tuple[List[Row], List[Row]]]:
        """Exact latest borrows; earliest lends only among the departures the deadlines
        allow. None when some borrower cannot be served."""
        types, bounds = self.factory.types, self.factory.transfer.max_robots
        self.progress(f"L = {horizon}: asking {len(borrowers)} borrower(s), then "
                      f"{len(lenders)} lender(s) at the borrowers' deadlines")
        keys = [(x, m, range(first_arrival, horizon + 1)) for x in types
                for m in range(1, bounds[x] + 1)]
        borrow_latest = self._boundaries({j: keys for j in borrowers}, Q3, horizon,
                                         want_min=False)
        if {row[0] for row in borrow_latest} != set(borrowers):
            return None                  # a borrower cannot finish with any help
        needed = {row[2] for row in borrow_latest}
        # A lend after the last step that still meets a deadline is of no use.
        departures = {(i, x): sorted({l - self.factory.delay(i, j, x)
                                      for j, _m, y, l in borrow_latest if y == x}
                                     & set(range(self.from_step, horizon + 1)))
                      for i in lenders for x in needed}
        lend_earliest = self._boundaries(
            {i: [(x, m, departures[(i, x)]) for x in types if x in needed
                 for m in range(1, bounds[x] + 1)] for i in lenders}, Q2, horizon, want_min=True)
        return lend_earliest, borrow_latest

    def _earliest_lends(self, horizon: int, transfers: List[Tuple[str, str, int, int, str]]
                        ) -> List[Tuple[str, str, int, int, str]]:
        """The transfers with each lender's batch at its earliest lend step for its total
        (W1). Asked of the collaboration's lenders only, and only when they were asked at the
        borrowers' deadlines (a step they can lend at, not always their earliest); after an
        exact search every answer is known already and nothing is asked."""
        totals: Dict[str, Tuple[str, int, int]] = {}          # lender -> type, total, step
        for lender, _borrower, step, count, x in transfers:
            _x, total, _step = totals.get(lender, (x, 0, step))
            totals[lender] = (x, total + count, min(step, _step))
        searches = {lender: [_Search(lambda l, x=x, m=total: Query(Q2, horizon, x, m, l,
                                                                  self.from_step),
                                     range(self.from_step, step + 1), want_min=True)]
                    for lender, (x, total, step) in totals.items()}
        self._run_searches(searches)        # the answers known already are not asked again
        earliest = {lender: search[0].found for lender, search in searches.items()}
        return sorted((i, j, earliest[i] if earliest[i] is not None else l, u, x)
                      for i, j, l, u, x in transfers)

    def _ask_round(self, questions: Dict[str, List[Query]]) -> Dict[str, List[bool]]:
        """One round: each team's questions as one batch, the teams side by side (a round
        whose answers were all known asks nobody and is not counted)."""
        asked = sum(self.stats.queries.values())
        self._counted(teams_asked=list(questions))
        answers = self._parallel({team: (lambda t=team: self.books[t].ask(questions[t]))
                                  for team in questions})
        if sum(self.stats.queries.values()) > asked:
            self.stats.rounds += 1
            self._add_distributed([self.books[team].last_cpu_s for team in questions])
        self._counted(teams_asked=[])
        return answers

    def _boundaries(self, keys: Dict[str, List[Tuple[str, int, Sequence[int]]]], kind: str,
                    horizon: int, want_min: bool) -> List[Row]:
        """Earliest lend (Q2, want_min) or latest borrow (Q3) step per team, type and count
        among the candidate steps of each key (x, m, steps): rows (team, m, x, l) for the
        searches that found a step."""
        s = self.from_step
        searches = {team: [_Search(lambda l, m=m, x=x: Query(kind, horizon, x, m, l, s), steps,
                                   want_min=want_min) for x, m, steps in team_keys]
                    for team, team_keys in keys.items()}
        self._run_searches(searches)
        return [(team, m, x, search.found) for team, team_searches in searches.items()
                for (x, m, _steps), search in zip(keys[team], team_searches)
                if search.found is not None]

    # -- local plans ---------------------------------------------------------------------------

    def assign_all(self, coordination: Coordination) -> Dict[str, Any]:
        """Tell each team only its own commitments; each plans and keeps its plan, and replies
        with its makespan. Returns the mediator's summary of the global plan (everything it
        knows, nothing private): scenario, makespan, `makespan_optimal`, transfers (no robots),
        per-team makespan / own makespan / optimal, stats."""
        started = time.monotonic()
        commitments = coordination.commitments(self.factory)
        self.progress(f"assigning: global makespan {coordination.makespan}")

        replies = self._local_plans({
            team: (lambda t=team: checked_assign(self.clients[t], t, commitments[t],
                                                 coordination.makespan))
            for team in self.factory.teams}, coordination.makespan)
        self.stats.t_local_s = time.monotonic() - started
        local = [getattr(client, "last_cpu_s", None) for client in self.clients.values()]
        self.stats.distributed_local_s = None if None in local else max(local)
        transfers = []
        for lender, borrower, step, count, robot_type in coordination.transfers:
            transfers.append({"from": lender, "to": borrower, "type": robot_type,
                              "count": count, "lend_step": step,
                              "arrive_step": step + self.factory.delay(lender, borrower,
                                                                       robot_type)})
        return {"scenario": self.factory.name,
                "makespan": max(r.makespan for r in replies.values()),
                "makespan_optimal": True,     # the bisection proved no smaller L collaborates
                "transfers": transfers,
                "teams": {team: {"makespan": replies[team].makespan,
                                 "own_makespan": coordination.own.get(team),
                                 "optimal": replies[team].optimal}
                          for team in self.factory.teams},
                "stats": self.stats.to_dict()}

    def _local_plans(self, work: Dict[str, Callable[[], Assignment]], makespan: int
                     ) -> Dict[str, Assignment]:
        """The teams' assignments side by side, each team's progress told as it finishes."""
        self._counted(phase=ASSIGNING, horizon=0, lowest=1, highest=0, best=makespan,
                      teams_asked=[], teams_planning=list(work), teams_planned=[])

        def tracked(team: str, job: Callable[[], Assignment]) -> Assignment:
            try:
                return job()
            finally:
                self.tracker.planned(team)
        replies = self._parallel({team: (lambda t=team, j=job: tracked(t, j))
                                  for team, job in work.items()})
        self._counted(phase=DONE)
        return replies

    def close(self) -> None:
        self.pool.shutdown(wait=True)


def done_text(summary: Mapping[str, Any]) -> str:
    """The mediator's `done: …` status of a summary (`assign_all`), naming the teams whose
    local cost search stopped at its time cap (their cap, bound and gap are on their own
    `<team>/plan`: the mediator learns only that the cost is not proven)."""
    text = (f"done: global makespan {summary['makespan']}, "
            f"{len(summary['transfers'])} transfer(s)")
    capped = [team for team, v in summary["teams"].items() if not v.get("optimal", True)]
    if capped:
        text += (f"; local cost not proven optimal for {', '.join(capped)} (cost search "
                 "capped; the bound is on its plan)")
    return text


def checked_assign(client: TeamClient, team: str, commitments: Sequence[Commitment],
                   horizon: int, from_step: int = 0) -> Assignment:
    """`client.assign`, its failure and a makespan outside from_step..horizon each raised as a
    MediatorError naming the team and its commitments."""
    where = f" from step {from_step}" if from_step else ""
    try:
        reply = client.assign(commitments, horizon)
    except Exception as err:
        raise MediatorError(f"team {team} could not plan its commitments{where} "
                            f"({'; '.join(map(str, commitments)) or 'none'}): {err}") from None
    if (not isinstance(reply, Assignment) or isinstance(reply.makespan, bool)
            or not isinstance(reply.makespan, int)
            or not from_step <= reply.makespan <= horizon):
        raise MediatorError(f"team {team} answered its commitments{where} with makespan "
                            f"{describe(getattr(reply, 'makespan', reply))}; the global "
                            f"makespan is {horizon}")
    return reply


class TransferRelay:
    """Run-time addressing of transfers: a lender's `transfer_out` names the robot, its team
    and the step, never the borrower (a team knows only its own commitments). The relay picks
    the transfer (lender, step) with room left, in the summary's order, and the robot's
    `borrowed:<type>:<k>` name at the borrower (`assembly.borrowed_slots`). A lender's
    executor releases the robots of one step in robot-name order, which is the order
    `assembly.bind_transfers` binds them in, so the relay and an assembled plan agree."""

    def __init__(self, transfers: Sequence[Dict[str, Any]]):
        self.transfers = list(transfers)
        self.slots = borrowed_slots(self.transfers)
        self.filled: List[List[str]] = [[] for _ in self.transfers]
        self.routes: Dict[Tuple[str, int, str], Tuple[str, str, str]] = {}

    def route(self, from_team: Any, step: Any, robot: Any) -> Optional[Tuple[str, str, str]]:
        """(to_team, robot_type, borrowed_as) for a released robot, or None if it matches no
        transfer with room left. A repeated event gets the same route."""
        if not (is_name(from_team) and is_name(robot)) or isinstance(step, bool) or \
                not isinstance(step, int):
            return None
        key = (from_team, step, robot)
        if key in self.routes:
            return self.routes[key]
        for index, transfer in enumerate(self.transfers):
            if (transfer["from"] == from_team and transfer["lend_step"] == step
                    and len(self.filled[index]) < transfer["count"]):
                self.filled[index].append(robot)
                route = (transfer["to"], transfer["type"],
                         self.slots[index][len(self.filled[index]) - 1])
                self.routes[key] = route
                return route
        return None


class _FromStep:
    """A team client for a re-coordination from step s: its questions carry the team's kept
    commitments, its assignment the step."""

    def __init__(self, client: TeamClient, from_step: int, kept: Sequence[Commitment]):
        self.client = client
        self.name = client.name
        self.from_step = from_step
        self.kept = list(kept)
        self.last_cpu_s: Optional[float] = None

    def answer_batch(self, queries: Sequence[Query]) -> List[bool]:
        answers = self.client.answer_batch(queries, kept=self.kept)      # type: ignore[call-arg]
        self.last_cpu_s = getattr(self.client, "last_cpu_s", None)
        return answers

    def assign(self, commitments: Sequence[Commitment], horizon: int) -> Assignment:
        return self.client.assign(commitments, horizon,                  # type: ignore[call-arg]
                                  from_step=self.from_step)


def team_commitments(factory: PublicFactory, transfers: Sequence[Dict[str, Any]]
                     ) -> Dict[str, List[Commitment]]:
    """Each team's own commitments of a summary's transfers."""
    result: Dict[str, List[Commitment]] = {team: [] for team in factory.teams}
    for t in transfers:
        result[t["from"]].append(Commitment(LEND, t["type"], t["count"], t["lend_step"]))
        result[t["to"]].append(Commitment(BORROW, t["type"], t["count"], t["arrive_step"]))
    return {team: sorted(c) for team, c in result.items()}


def recoordinate(factory: PublicFactory, clients: Dict[str, TeamClient],
                 summary: Dict[str, Any], from_step: int, reporter: str,
                 broken: Sequence[Commitment], progress: Optional[Progress] = None,
                 also: Optional[Mapping[str, Sequence[Commitment]]] = None,
                 on_progress: Optional[OnProgress] = None) -> Dict[str, Any]:
    """Re-coordination from step s = `from_step` after `reporter` reported it cannot keep
    `broken` (docs/coordination.md). The teams still working at s (the reporter, and every team
    whose plan ends after s) are asked again, from their own states at s; transfers under way at
    s (lend step < s), except the broken ones, are kept as facts on both sides; transfers from
    s on are decided anew. Every team whose commitments from s change (the reporter always) is
    assigned them with `from_step` s. Returns the new summary: the kept and new transfers, the
    new makespans (the others' unchanged), `from_step` s, and `makespan_optimal` meaning optimal
    for the remaining problem from s under the kept transfers. Raises NoCollaboration or
    MediatorError naming the team. `also`: further reporting teams served by the same
    re-coordination (reports queued while another was under way), each with what it cannot
    keep; they are treated as the reporter is."""
    from factory_planning.recoordination import kept_commitments, under_way

    s = from_step
    reporters = {reporter: list(broken), **{t: list(c) for t, c in (also or {}).items()}}
    pairs = [(team, c) for team, cs in reporters.items() for c in cs]
    teams = summary["teams"]
    working = [t for t in factory.teams if t in reporters or teams[t]["makespan"] > s]
    kept = kept_commitments(summary["transfers"], s, pairs)
    stay = under_way(summary["transfers"], s, pairs)
    old = team_commitments(factory, summary["transfers"])
    sub = PublicFactory(name=factory.name, max_makespan=factory.max_makespan,
                        transfer=factory.transfer, teams=working)
    wrapped = [_FromStep(clients[t], s, kept.get(t, [])) for t in working]
    mediator = Mediator(sub, wrapped, progress=progress, from_step=s, on_progress=on_progress)
    try:
        coordination = mediator.coordinate()
        new = coordination.commitments(sub)
        commitments = {t: sorted(kept.get(t, []) + new[t]) for t in working}
        # a team whose commitments from s on stay the same keeps its plan
        affected = [t for t in working if t in reporters or sorted(
            c for c in old[t] if c.step > s or (c.kind == LEND and c.step >= s)) !=
            commitments[t]]
        progress = progress or (lambda message: None)
        progress(f"re-coordinated from step {s}: global makespan {coordination.makespan}; "
                 f"assigning {', '.join(affected)}")

        replies = mediator._local_plans({
            t: (lambda t=t: checked_assign(wrapped[working.index(t)], t, commitments[t],
                                           coordination.makespan, from_step=s))
            for t in affected}, coordination.makespan)
    finally:
        mediator.close()
    transfers = stay + [{"from": i, "to": j, "type": x, "count": u, "lend_step": l,
                         "arrive_step": l + factory.delay(i, j, x)}
                        for i, j, l, u, x in coordination.transfers]
    new_teams = {t: dict(v) for t, v in teams.items()}
    for t, reply in replies.items():
        new_teams[t].update(makespan=reply.makespan, optimal=reply.optimal)
    return {"scenario": summary["scenario"],
            "makespan": max(v["makespan"] for v in new_teams.values()),
            "makespan_optimal": True,    # for the remaining problem from s, kept transfers fixed
            "from_step": s,
            "transfers": sorted(transfers, key=lambda t: (t["from"], t["to"], t["lend_step"])),
            "teams": new_teams,
            "recoordinated": {"from_step": s, "team": reporter,
                              "broken": [str(c) for c in broken],
                              "reporters": {team: [str(c) for c in cs]
                                            for team, cs in reporters.items()},
                              "kept_transfers": len(stay), "assigned": affected,
                              "new_transfers": len(coordination.transfers)},
            "stats": mediator.stats.to_dict()}
