"""What the mediator and a team say to each other (DESIGN §4): yes/no questions and commitments.

Nothing else crosses between them, which is what keeps workspaces private. The monotonicity of
the answers (:func:`yes_implies`, :func:`no_implies`) and the store of known answers closed
under it (:class:`AnswerCache`) live here, so the team's query engine and the mediator apply
one rule.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, List, Optional, Tuple

Q1, Q2, Q3 = "Q1", "Q2", "Q3"
LEND, BORROW = "lend", "borrow"


@dataclass(frozen=True, order=True)
class Query:
    """Q1: finish within `horizon` steps? Q2: ... lending `count` robots of `robot_type` leaving
    at some step <= `step`? Q3: ... borrowing `count` robots of `robot_type` arriving at `step`?"""
    kind: str
    horizon: int
    robot_type: Optional[str] = None
    count: int = 0
    step: int = 0
    # 0: from the start; s > 0: a re-coordination asks about the remaining problem from the
    # team's own state at step s (answers from different s are never compared)
    from_step: int = 0

    def __str__(self) -> str:
        since = f", from {self.from_step}" if self.from_step else ""
        if self.kind == Q1:
            return f"Q1(L={self.horizon}{since})"
        return (f"{self.kind}(L={self.horizon}, m={self.count}, {self.robot_type}, "
                f"l={self.step}{since})")


@dataclass(frozen=True, order=True)
class Commitment:
    """A team's own part of the coordination; the other team is never named.

    lend: `count` robots of `robot_type` leave from the pit stop at step `step`.
    borrow: `count` robots of `robot_type` appear at the pit stop at step `step`.
    """
    kind: str
    robot_type: str
    count: int
    step: int

    def __str__(self) -> str:
        return f"{self.kind} {self.count} {self.robot_type} at step {self.step}"


def yes_implies(known: Query, query: Query) -> bool:
    """A yes to `known` implies a yes to `query` (monotonicity, DESIGN §4).

    A larger horizon always helps; lending fewer robots or leaving later helps (Q2); borrowing
    more robots or receiving them earlier helps (Q3). A robot not lent can wait at the pit stop
    and a borrowed one can stay idle there, so Q2 is never easier than Q1, nor Q1 than Q3.
    """
    if known.horizon > query.horizon or known.from_step != query.from_step:
        return False
    if query.kind == Q1:
        return known.kind in (Q1, Q2)
    if query.kind == Q2:
        return (known.kind == Q2 and known.robot_type == query.robot_type
                and known.count >= query.count and known.step <= query.step)
    return known.kind in (Q1, Q2) or (
        known.kind == Q3 and known.robot_type == query.robot_type
        and known.count <= query.count and known.step >= query.step)


def no_implies(known: Query, query: Query) -> bool:
    """A no to `known` implies a no to `query` (the converse of :func:`yes_implies`)."""
    if known.horizon < query.horizon or known.from_step != query.from_step:
        return False
    if query.kind == Q1:
        return known.kind in (Q1, Q3)
    if query.kind == Q2:
        return known.kind in (Q1, Q3) or (
            known.kind == Q2 and known.robot_type == query.robot_type
            and known.count <= query.count and known.step >= query.step)
    return (known.kind == Q3 and known.robot_type == query.robot_type
            and known.count >= query.count and known.step <= query.step)


class AnswerCache:
    """Known yes/no answers; `lookup` derives others by monotonicity. Only the strongest known
    answers are kept: a yes (no) implied by another known yes (no) is dropped."""

    def __init__(self) -> None:
        self.yes: List[Query] = []
        self.no: List[Query] = []

    def facts(self) -> Tuple[List[Query], List[Query]]:
        return list(self.yes), list(self.no)

    def merge(self, yes: Iterable[Query], no: Iterable[Query]) -> None:
        for q in yes:
            self.add(q, True)
        for q in no:
            self.add(q, False)

    def lookup(self, q: Query) -> Optional[bool]:
        if any(yes_implies(k, q) for k in self.yes):
            return True
        if any(no_implies(k, q) for k in self.no):
            return False
        return None

    def add(self, q: Query, answer: bool) -> None:
        if answer:
            if any(yes_implies(k, q) for k in self.yes):
                return
            self.yes = [k for k in self.yes if not yes_implies(q, k)] + [q]
        else:
            if any(no_implies(k, q) for k in self.no):
                return
            self.no = [k for k in self.no if not no_implies(q, k)] + [q]
