"""The independent check of Definition 1 (the seeds' coordination problem) in plain Python.

It never uses the mediator's encoding, so a bug in `encodings/mediator/collaboration.lp` cannot
hide here (the same reason the plan validator stands apart from the team encodings).
"""
from __future__ import annotations

from typing import Any, Dict, List, Sequence, Set, Tuple

from factory_planning.collaboration import (CollaborationInstance, TeamId, TypeId, is_int,
                                            show_list)


def check_collaboration(inst: CollaborationInstance, f: Sequence[Sequence[Any]]) -> List[str]:
    """Violations of Definition 1 by transfers f = [(i, j, l, u, x), ...]; empty if f is valid.

    Plain Python, never the encoding. Each violation is one line ``rule: detail``.
    """
    errors: List[str] = []
    lend = {(r[0], r[1], r[2]): r[3] for r in inst.lend_earliest}
    need = {(r[0], r[1], r[2]): r[3] for r in inst.borrow_latest}
    lenders = set(inst.lenders())
    borrowers = set(inst.borrowers())
    given: Dict[TeamId, List[Tuple[int, int, TypeId]]] = {}     # lender -> (l, u, x)
    received: Dict[TeamId, List[Tuple[int, int, TypeId]]] = {}  # borrower -> (l + t, u, x)
    batches: Set[Tuple[TeamId, TeamId]] = set()
    for k, row in enumerate(f):
        if len(row) != 5:
            errors.append(f"shape: f[{k}] = {list(row)}; expected [lender, borrower, l, u, type]")
            continue
        i, j, step, count, x = row
        if x not in inst.max_robots:
            errors.append(f"domain: f[{k}]: unknown type {x!r}")
            continue
        if i not in lenders or (i, x) not in {(r[0], r[2]) for r in inst.lend_earliest}:
            errors.append(f"domain: f[{k}]: {i!r} is not a lender of type {x!r}")
            continue
        if j not in borrowers or (j, x) not in {(r[0], r[2]) for r in inst.borrow_latest}:
            errors.append(f"domain: f[{k}]: {j!r} is not a borrower of type {x!r}")
            continue
        if not is_int(step) or not 0 <= step <= inst.horizon:
            errors.append(f"domain: f[{k}]: step {step!r} outside 0..{inst.horizon}")
            continue
        if not is_int(count) or not 1 <= count <= inst.max_robots[x]:
            errors.append(f"max-robots: f[{k}]: {i!r} -> {j!r} moves {count!r} robots of type "
                          f"{x!r}; allowed 1..{inst.max_robots[x]}")
            continue
        if (i, j) in batches:
            errors.append(f"single-batch: {i!r} -> {j!r} has more than one transfer")
            continue
        batches.add((i, j))
        t = inst.delay_of(i, j, x)
        if t is None:
            errors.append(f"delay: f[{k}]: no delay for {i!r} -> {j!r} type {x!r}")
            continue
        given.setdefault(i, []).append((step, count, x))
        received.setdefault(j, []).append((step + t, count, x))
    for i, rows in given.items():
        kinds = {x for _, _, x in rows}
        if len(kinds) > 1:
            errors.append(f"lender-one-type: {i!r} lends types {show_list(sorted(kinds, key=str))}")
            continue
        x = kinds.pop()
        total, first = sum(u for _, u, _ in rows), min(s for s, _, _ in rows)
        if not any(lend.get((i, m, x), first + 1) <= first
                   for m in range(total, inst.max_robots[x] + 1)):
            errors.append(f"condition-b: {i!r} lends {total} robots of type {x!r} from step "
                          f"{first}; no m >= {total} with Lend_earliest <= {first}")
    for j in sorted(borrowers, key=str):
        rows = received.get(j, [])
        kinds = {x for _, _, x in rows}
        if not kinds:
            errors.append(f"borrower-served: {j!r} borrows nothing")
            continue
        if len(kinds) > 1:
            errors.append(f"borrower-one-type: {j!r} borrows types "
                          f"{show_list(sorted(kinds, key=str))}")
            continue
        x = kinds.pop()
        total, last = sum(u for _, u, _ in rows), max(a for a, _, _ in rows)
        if not any(need.get((j, m, x), last - 1) >= last
                   for m in range(1, min(total, inst.max_robots[x]) + 1)):
            errors.append(f"condition-a: {j!r} receives {total} robots of type {x!r} by step "
                          f"{last}; no m <= {total} with Borrow_latest >= {last}")
    return errors
