"""Reproducible FINDCOLLABORATION_n instances for the `table2` benchmark (and the tests that
check the encoding against brute force on them)."""
from __future__ import annotations

import random
from typing import List, Tuple

from factory_planning.collaboration import CollaborationInstance, TeamId, TypeId


def generate_instance(num_teams: int, num_types: int, max_robots: int, seed: int,
                      horizon: int = 24, borrower_share: float = 0.4) -> CollaborationInstance:
    """A random but reproducible instance shaped like real query answers.

    Lend_earliest_{m,x} is non-decreasing in m (lending more is harder) and defined up to the
    robots a lender can spare; Borrow_latest_{m,x} is non-decreasing in m (more help may arrive
    later) and defined from the fewest robots that help. Delays are given for every lender,
    borrower and type (the pairs that can transfer).
    """
    rng = random.Random(seed)
    types = [f"type{k + 1}" for k in range(num_types)]
    teams = [f"team{k + 1}" for k in range(num_teams)]
    n_borrowers = max(1, min(num_teams - 1, round(num_teams * borrower_share)))
    borrowers = set(rng.sample(teams, n_borrowers))
    lend_rows: List[Tuple[TeamId, int, TypeId, int]] = []
    need_rows: List[Tuple[TeamId, int, TypeId, int]] = []
    for team in teams:
        # every team has robots of at least one type to lend or to ask for
        offered = [x for x in types if rng.random() < 0.6] or [rng.choice(types)]
        for x in offered:
            if team in borrowers:
                fewest = rng.randint(1, max_robots)
                step = rng.randint(horizon // 3, horizon)
                for m in range(fewest, max_robots + 1):
                    need_rows.append((team, m, x, step))
                    step = min(horizon, step + rng.randint(0, 2))
            else:
                spare = rng.randint(1, max_robots)
                step = rng.randint(0, horizon // 2)
                for m in range(1, spare + 1):
                    if step > horizon:
                        break
                    lend_rows.append((team, m, x, step))
                    step += rng.randint(0, 3)
    # A delay is drawn for every ordered pair and type (the stream of random numbers, and so
    # every instance, is the one the benchmark has always used), but only lender -> borrower
    # delays are kept: no other pair can transfer, and 1024 teams would otherwise hold 4
    # million rows.
    delays = [(i, j, x, t) for i, j, x, t in
              ((i, j, x, rng.randint(1, 4)) for i in teams for j in teams if i != j
               for x in types)
              if i not in borrowers and j in borrowers]
    return CollaborationInstance(types=types, max_robots={x: max_robots for x in types},
                                 horizon=horizon, delay=delays, lend_earliest=lend_rows,
                                 borrow_latest=need_rows, teams=teams,
                                 source=f"generated(teams={num_teams}, n={num_types}, "
                                        f"m={max_robots}, seed={seed})")


def generate_tight_instance(num_teams: int, num_types: int, max_robots: int,
                            seed: int) -> CollaborationInstance:
    """A hard, reproducible instance: time never binds, supply equals demand in total.

    Half the teams lend, half borrow; each team offers or accepts a random non-empty subset of
    the types, a lender can spare 1..m̄ robots from step 0, a borrower needs 1..m̄ by the horizon.
    Whether a collaboration exists then depends only on splitting lenders and borrowers among
    the types so that every type's supply covers its demand (a partition problem).
    """
    rng = random.Random(seed)
    types = [f"type{k + 1}" for k in range(num_types)]
    teams = [f"team{k + 1}" for k in range(num_teams)]
    lenders, borrowers = teams[:num_teams // 2], teams[num_teams // 2:]
    spare = {i: rng.randint(1, max_robots) for i in lenders}
    need = {j: rng.randint(1, max_robots) for j in borrowers}
    # move demand towards the total supply one robot at a time, within 1..m̄ per borrower
    gap = sum(spare.values()) - sum(need.values())
    while gap != 0:
        j = rng.choice(borrowers)
        if gap > 0 and need[j] < max_robots:
            need[j], gap = need[j] + 1, gap - 1
        elif gap < 0 and need[j] > 1:
            need[j], gap = need[j] - 1, gap + 1
        elif all(need[b] == (max_robots if gap > 0 else 1) for b in borrowers):
            break      # demand saturated: more supply than borrowers can take
    horizon = 10

    def subset() -> List[str]:
        return [x for x in types if rng.random() < 0.5] or [rng.choice(types)]

    lend_rows = [(i, m, x, 0) for i in lenders for x in subset() for m in range(1, spare[i] + 1)]
    need_rows = [(j, m, x, horizon) for j in borrowers for x in subset()
                 for m in range(need[j], max_robots + 1)]
    delays = [(i, j, x, 1) for i in lenders for j in borrowers for x in types]
    return CollaborationInstance(types=types, max_robots={x: max_robots for x in types},
                                 horizon=horizon, delay=delays, lend_earliest=lend_rows,
                                 borrow_latest=need_rows, teams=teams,
                                 source=f"tight(teams={num_teams}, n={num_types}, "
                                        f"m={max_robots}, seed={seed})")
