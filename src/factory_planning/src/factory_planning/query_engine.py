"""The team's query engine: answers the mediator's yes/no questions (DESIGN §4, Q1-Q3) with one
long-lived `solver.TeamSolver` and a `protocol.AnswerCache`, and runs the searches built on
them: the minimum makespan, earliest lend and latest borrow steps (binary searches).

Every model found is read for further yes answers (`QueryEngine.model_facts`): its completion
time; robots idle at the pit stop from step l could have been lent at l; borrowed robots that
never act were not needed, and borrowed robots first acting at l' could have arrived at l'.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning.instance import Instance
from factory_planning.model import Model
from factory_planning.plan_schema import borrowed_name, parse_borrowed
from factory_planning.protocol import Q1, Q2, Q3, AnswerCache, Query
from factory_planning.solver import DEFAULT_OPTIONS, TeamSolver

QUERY_KINDS = (Q1, Q2, Q3)
GROUND_AHEAD = 7             # first query grounding: lower bound + this (QueryEngine.solver_for)


class QueryError(ValueError):
    """A query the team cannot even consider (one line, meant for the mediator's log)."""


def _q1(horizon: int) -> Query:
    return Query(Q1, horizon)


@dataclass
class EngineStats:
    asked: int = 0          # questions answered (mediator-level yes/no queries)
    solved: int = 0         # of these, the ones that needed the solver


class QueryEngine:
    """Answers the mediator's questions for one team with one TeamSolver and a cache."""

    def __init__(self, facts_for: Callable[[int], Instance], horizon: int,
                 max_borrow: Dict[str, int], lendable: Dict[str, int],
                 options: Sequence[str] = DEFAULT_OPTIONS, threads: int = 1,
                 lower_bound: int = 0):
        self.facts_for = facts_for            # the instance translator: horizon -> facts
        self.instance = facts_for(horizon)
        self.max_borrow = dict(max_borrow)
        self.lendable = dict(lendable)
        self.options = tuple(options)
        self.threads = threads
        self.lower_bound = lower_bound
        self.cache = AnswerCache()
        self.stats = EngineStats()
        self._solver: Optional[TeamSolver] = None
        self._searching_makespan = False

    def solver_for(self, limit: int) -> TeamSolver:
        """A Control grounded for a horizon H >= limit. A grounding for H answers every
        question with L <= H exactly (nothing happens after L), and a short horizon makes every
        solve cheaper: the first Control is grounded for the lower bound + GROUND_AHEAD (the
        galloping probes lb, lb+1, lb+3, lb+7 fit), a question above it rebuilds once for the
        smallest known yes + 2 (a batch asks at most opt + 2), or for k if none is known."""
        k = self.instance.horizon
        if self._solver is not None and limit <= self._solver.instance.horizon:
            return self._solver
        if self._solver is None:
            h = max(limit, self.lower_bound + GROUND_AHEAD)
        else:
            known = [q.horizon for q in self.cache.yes if q.kind in ("Q1", "Q2")]
            h = max(limit, min(known) + 2) if known else k
        h = min(k, h)
        instance = self.instance if h == k else self.facts_for(h)
        self._solver = TeamSolver(instance, options=self.options, threads=self.threads)
        return self._solver

    def check(self, q: Query) -> None:
        """Raise QueryError for a question outside the team's grounding."""
        k = self.instance.horizon
        if q.kind not in QUERY_KINDS:
            raise QueryError(f"unknown query kind {q.kind!r}; use Q1, Q2 or Q3")
        if not isinstance(q.horizon, int) or q.horizon < 0 or q.horizon > k:
            raise QueryError(f"{q}: horizon {q.horizon} is outside 0..{k} (max makespan)")
        if q.kind == "Q1":
            return
        if q.robot_type not in self.max_borrow and q.robot_type not in self.lendable:
            known = ", ".join(sorted(set(self.max_borrow) | set(self.lendable))) or "none"
            raise QueryError(f"{q}: unknown or non-exchangeable robot type "
                             f"{q.robot_type!r}; exchangeable types: {known}")
        if not isinstance(q.count, int) or q.count <= 0:
            raise QueryError(f"{q}: count {q.count} must be at least 1")
        if not isinstance(q.step, int) or q.step < 0 or q.step > q.horizon:
            raise QueryError(f"{q}: step {q.step} is outside 0..{q.horizon} (the horizon)")
        if q.kind == "Q3" and q.count > self.max_borrow.get(q.robot_type, 0):
            raise QueryError(f"{q}: count {q.count} exceeds the transfer bound "
                             f"{self.max_borrow.get(q.robot_type, 0)} for {q.robot_type}")

    def answer(self, q: Query) -> bool:
        self.check(q)
        self.stats.asked += 1
        known = self._trivial(q)
        if known is None:
            known = self.cache.lookup(q)
        if known is not None:
            return known
        if (q.kind == Q1 and not self._searching_makespan
                and q.horizon > self.lower_bound + GROUND_AHEAD):
            return self._q1_by_search(q)
        self.stats.solved += 1
        lend = borrow = None
        if q.kind == "Q2":
            lend = (q.robot_type, q.count, min(q.step, q.horizon - 1))
        elif q.kind == "Q3":
            borrow = (q.robot_type, q.count, q.step)
        model = self.solver_for(q.horizon).solve(q.horizon, lend, borrow,
                                                 needed=self._needed(q))
        if model is None:
            self.cache.add(q, False)
            return False
        self.cache.add(q, True)
        for fact in self.model_facts(model, q):
            self.cache.add(fact, True)
        return True

    def _q1_by_search(self, q: Query) -> bool:
        """A Q1 above the first grounding (lb + GROUND_AHEAD) that the cache cannot settle is
        settled by the minimum-makespan search (Q1(L) is yes exactly for L >= the optimum): it
        gallops up from the lower bound on a Control grounded for lb + GROUND_AHEAD, where the
        question itself (the mediator's first probe is Q1(k)) would ground for k and be a
        loose, slow yes; the mediator's further Q1 questions are then answered from the
        cache."""
        opt = self.min_makespan()
        return opt is not None and q.horizon >= opt

    def _needed(self, q: Query) -> bool:
        """Q3 with one borrowed robot fewer (Q1 for one) is known to be no: then every
        borrowed robot has to process (an exact redundant constraint, query.lp q_needed)."""
        if q.kind != "Q3":
            return False
        fewer = (_q1(q.horizon) if q.count == 1
                 else Query("Q3", q.horizon, q.robot_type, q.count - 1, q.step))
        return self._trivial(fewer) is False or self.cache.lookup(fewer) is False

    def _trivial(self, q: Query) -> Optional[bool]:
        if q.kind != "Q3" and q.horizon < self.lower_bound:
            return False
        if q.kind == "Q2" and (q.count > self.lendable.get(q.robot_type, 0) or q.horizon == 0):
            return False
        return None

    def model_facts(self, model: Model, q: Query) -> List[Query]:
        """Further yes answers shown by one plan (see module docstring)."""
        c = model.completion
        facts: List[Query] = []
        last_action: Dict[str, int] = {}
        first_action: Dict[str, int] = {}
        for robot, t in ([(a[0], a[-1]) for a in model.mv] + [(a[0], a[-1]) for a in model.chg]
                         + [(a[0], a[-1]) for a in model.proc]
                         + [(a[0], a[-1]) for a in model.charge]):
            last_action[robot] = max(last_action.get(robot, -1), t)
            first_action[robot] = min(first_action.get(robot, 10 ** 9), t)
        if q.kind in ("Q1", "Q2"):
            facts.append(_q1(c))
            leaving = dict(model.leave)
            at_pit = self._pit_times(model)
            for x, count in self.lendable.items():
                robots = [n for n, tx in self.instance.robot_type.items()
                          if tx == x and parse_borrowed(n) is None]
                for l in range(0, c):
                    free = 0
                    for name in robots:
                        term = self.instance.term_of[name]
                        if term in leaving:
                            free += leaving[term] <= l
                        elif last_action.get(term, -1) < l and at_pit(term, l):
                            free += 1
                    if free:
                        facts.append(Query("Q2", c, x, min(free, count), l))
        if q.kind == "Q3":
            x, m, l = q.robot_type, q.count, q.step
            used = [t for t in (self.instance.term_of[borrowed_name(x, i)]
                                for i in range(1, m + 1)) if t in first_action]
            if not used:
                facts.append(_q1(c))
            else:
                facts.append(Query("Q3", c, x, len(used), max(l, min(first_action[t]
                                                                      for t in used))))
        return facts

    def _pit_times(self, model: Model) -> Callable[[str, int], bool]:
        """at_pit(robot term, t): whether the robot is at the pit stop at t in the model."""
        pit = self.instance.pit_stop
        starts = {self.instance.term_of[n]: c for n, c in self.instance.start.items()}
        moves: Dict[str, List[Tuple[int, Tuple[int, int]]]] = {}
        for robot, _c1, c2, t in model.mv:
            moves.setdefault(robot, []).append((t, c2))
        for robot in moves:
            moves[robot].sort()

        def at_pit(term: str, t: int) -> bool:
            cell = starts.get(term, pit)
            for step, to in moves.get(term, []):
                if step >= t:
                    break
                cell = to
            return cell == pit
        return at_pit

    # -- searches -------------------------------------------------------------------------------

    def min_makespan(self) -> Optional[int]:
        """Smallest L <= k with Q1(L) yes, None if none.

        Galloping upwards from the lower bound (lb, lb+1, lb+3, lb+7, ...), then a binary search
        between the last no and the first yes: questions far below the optimum are cheap
        (the redundant bounds refute them), loose yes-questions high above it are not."""
        searching, self._searching_makespan = self._searching_makespan, True
        try:
            return self._min_makespan()
        finally:
            self._searching_makespan = searching

    def _min_makespan(self) -> Optional[int]:
        k = self.instance.horizon
        lo, step, hi = self.lower_bound, 1, None
        while hi is None:
            probe = min(lo, k)
            if self.answer(_q1(probe)):
                hi = probe
            elif probe >= k:
                return None
            else:
                lo, step = probe + step, step * 2
                lo = min(lo, k)
        lo = max([self.lower_bound] + [q.horizon + 1 for q in self.cache.no
                                       if q.kind in ("Q1", "Q3")])
        while lo < hi:
            hi = min([hi] + [q.horizon for q in self.cache.yes if q.kind in ("Q1", "Q2")])
            if lo >= hi:
                break
            mid = (lo + hi) // 2
            if self.answer(_q1(mid)):
                hi = mid
            else:
                lo = mid + 1
        return hi

    def earliest_lend(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        """Smallest l with Q2(horizon, count, robot_type, l) yes, None if none."""
        last = horizon - 1
        if last < 0 or not self.answer(Query("Q2", horizon, robot_type, count, last)):
            return None
        lo, hi = 0, last
        while lo < hi:
            for q in self.cache.yes:
                if (q.kind == "Q2" and q.robot_type == robot_type and q.count >= count
                        and q.horizon <= horizon):
                    hi = min(hi, q.step)
            if lo >= hi:
                break
            mid = (lo + hi) // 2
            if self.answer(Query("Q2", horizon, robot_type, count, mid)):
                hi = mid
            else:
                lo = mid + 1
        return hi

    def latest_borrow(self, horizon: int, count: int, robot_type: str) -> Optional[int]:
        """Largest l with Q3(horizon, count, robot_type, l) yes, None if none."""
        if not self.answer(Query("Q3", horizon, robot_type, count, 0)):
            return None
        lo, hi = 0, horizon           # Q3(lo) yes; answer in lo..hi
        while lo < hi:
            for q in self.cache.yes:
                if q.horizon <= horizon and (q.kind in ("Q1", "Q2") or (
                        q.kind == "Q3" and q.robot_type == robot_type and q.count <= count)):
                    lo = max(lo, horizon if q.kind != "Q3" else min(q.step, horizon))
            if lo >= hi:
                break
            mid = (lo + hi + 1) // 2
            if self.answer(Query("Q3", horizon, robot_type, count, mid)):
                lo = mid
            else:
                hi = mid - 1
        return lo

    def run_task(self, task: Tuple[Any, ...]) -> Any:
        name, args = task[0], task[1:]
        if name == "answer":
            return self.answer(args[0])
        if name == "min_makespan":
            return self.min_makespan()
        if name == "earliest_lend":
            return self.earliest_lend(*args)
        if name == "latest_borrow":
            return self.latest_borrow(*args)
        raise ValueError(f"unknown task {name}")
