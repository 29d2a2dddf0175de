"""What the mediator and a team say to each other (DESIGN §4): yes/no questions and commitments.

Nothing else crosses between them, which is what keeps workspaces private.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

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

    def __str__(self) -> str:
        if self.kind == Q1:
            return f"Q1(L={self.horizon})"
        return f"{self.kind}(L={self.horizon}, m={self.count}, {self.robot_type}, l={self.step})"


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


def implied_answer(known: Query, answer: bool, query: Query) -> Optional[bool]:
    """The answer to `query` that follows from `known` by monotonicity, or None.

    A larger horizon always helps; lending fewer robots or leaving later helps (Q2); borrowing
    more robots or receiving them earlier helps (Q3). Borrowed robots can stay idle at the pit
    stop and a robot not lent can stay there too, so Q1 lies between Q2 and Q3.
    """
    if query.kind == known.kind and query.robot_type == known.robot_type:
        if query.kind == Q1:
            easier = query.horizon >= known.horizon
        elif query.kind == Q2:
            easier = (query.horizon >= known.horizon and query.count <= known.count
                      and query.step >= known.step)
        else:
            easier = (query.horizon >= known.horizon and query.count >= known.count
                      and query.step <= known.step)
        harder = (query.horizon <= known.horizon and (
            query.kind == Q1
            or (query.kind == Q2 and query.count >= known.count and query.step <= known.step)
            or (query.kind == Q3 and query.count <= known.count and query.step >= known.step)))
        if answer and easier:
            return True
        if not answer and harder:
            return False
        return None
    # Across kinds: lending only makes things harder and borrowing only easier than Q1.
    if query.horizon >= known.horizon and answer and (
            (known.kind == Q1 and query.kind == Q3) or (known.kind == Q2 and query.kind == Q1)):
        return True
    if query.horizon <= known.horizon and not answer and (
            (known.kind == Q1 and query.kind == Q2) or (known.kind == Q3 and query.kind == Q1)):
        return False
    return None
