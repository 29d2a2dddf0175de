"""Query answers on random small instances: what the query engine says (one long-lived Control,
the answer cache, the yes answers read from models, the searches and every speed lever of
solver.py / query_engine.py) equals the answer of a fresh Control that gets the question as
facts (`limit/1`, `lend/3`, `arrive/2`), the path of `TeamPlanner.plan` with commitments,
which shares none of the question machinery. Seeded, tiny instances (no roscore)."""
from __future__ import annotations

import random
from typing import Dict, List, Optional

import pytest

from factory_planning.instance import borrowed_term, team_facts
from factory_planning.scenario import Scenario, parse_scenario
from factory_planning.solver import TeamSolver
from factory_planning.team_planner import Query, TeamPlanner
from scenario_builder import tiny_document

WET = "wet_worker"
DRY = "dry_worker"
SEEDS = range(1, 9)


def random_scenario(seed: int, max_makespan: int = 12) -> Scenario:
    """A 3x2 or 4x2 grid, 2-3 workers (wet and dry, some holding a tool), 1-3 toys."""
    rng = random.Random(seed)
    width = rng.choice((3, 4))
    cells = [(x, y) for x in range(1, width + 1) for y in (1, 2) if (x, y) != (1, 1)]
    starts = rng.sample(cells, rng.choice((2, 3)))
    robots = []
    for i, cell in enumerate(starts):
        kind = WET if i == 0 or rng.random() < 0.5 else DRY
        robot = {"name": f"r{i + 1}", "type": kind, "start": list(cell)}
        if rng.random() < 0.3:
            robot["tool"] = "carve"
        robots.append(robot)
    toys = [{"id": f"t{i + 1}", "slot": rng.randint(1, width)}
            for i in range(rng.choice((1, 2, 3)))]
    doc = tiny_document(width=width, height=2, robots=robots, toys=toys,
                        max_makespan=max_makespan)
    doc["factory"]["transfer"] = {"max_robots": {WET: 2, DRY: 1}, "delay": 1}
    return parse_scenario(doc, f"random-{seed}.yaml")


def reference(sc: Scenario, q: Query) -> bool:
    """The question as facts on a fresh Control (lend by l = lend at min(l, L - 1))."""
    team = sc.teams[0]
    borrowable: Dict[str, int] = {q.robot_type: q.count} if q.kind == "Q3" else {}
    instance = team_facts(team, sc.robot_types, q.horizon, borrowable=borrowable)
    facts: List[str] = [f"limit({q.horizon})."]
    if q.kind == "Q2":
        facts.append(f"lend({q.robot_type},{q.count},{min(q.step, q.horizon - 1)}).")
    elif q.kind == "Q3":
        facts += [f"arrive({borrowed_term(q.robot_type, i)},{q.step})."
                  for i in range(1, q.count + 1)]
    return TeamSolver(instance, "\n".join(facts) + "\n").solve(q.horizon) is not None


def boundary_questions(planner: TeamPlanner, opt: int) -> Dict[Query, Optional[bool]]:
    """The engine's searches (as the mediator's batch asks them) turned into the questions at
    and one step past each answer, with the engine's own answers."""
    asked: Dict[Query, Optional[bool]] = {}
    asked[Query("Q1", opt)] = True
    if opt > 0:
        asked[Query("Q1", opt - 1)] = False
    for x in (WET, DRY):
        lendable = planner.lendable.get(x, 0)
        for m in range(1, min(2, lendable) + 1):
            for horizon in (opt, opt + 1):
                lend = planner.earliest_lend(horizon, m, x)
                if lend is None:
                    asked[Query("Q2", horizon, x, m, horizon - 1)] = False
                    continue
                asked[Query("Q2", horizon, x, m, lend)] = True
                if lend > 0:
                    asked[Query("Q2", horizon, x, m, lend - 1)] = False
        for m in range(1, planner.max_borrow.get(x, 0) + 1):
            horizon = opt - 1
            if horizon < 1:
                continue
            borrow = planner.latest_borrow(horizon, m, x)
            if borrow is None:
                asked[Query("Q3", horizon, x, m, 0)] = False
                continue
            asked[Query("Q3", horizon, x, m, borrow)] = True
            if borrow < horizon:
                asked[Query("Q3", horizon, x, m, borrow + 1)] = False
    return asked


@pytest.mark.parametrize("seed", SEEDS)
def test_search_boundaries_equal_fresh_answers_from_facts(seed):
    sc = random_scenario(seed)
    planner = TeamPlanner(sc, "team1")
    opt = planner.min_makespan()
    assert opt is not None, "every random instance has a wet worker, so a plan"
    for query, expected in boundary_questions(planner, opt).items():
        assert reference(sc, query) == expected, f"seed {seed}: {query}"


@pytest.mark.parametrize("seed", SEEDS)
def test_single_questions_equal_fresh_answers_from_facts(seed):
    sc = random_scenario(seed)
    rng = random.Random(100 + seed)
    planner = TeamPlanner(sc, "team1")
    questions = [Query("Q1", rng.randint(1, 12)) for _ in range(3)]
    for _ in range(6):
        horizon = rng.randint(2, 12)
        x = rng.choice((WET, DRY))
        if rng.random() < 0.5 and planner.lendable.get(x, 0):
            questions.append(Query("Q2", horizon, x, 1, rng.randint(0, horizon)))
        elif planner.max_borrow.get(x, 0):
            count = rng.randint(1, planner.max_borrow[x])
            questions.append(Query("Q3", horizon, x, count, rng.randint(0, horizon)))
    answers = planner.answer_batch(questions)
    for query, answer in zip(questions, answers):
        assert reference(sc, query) == answer, f"seed {seed}: {query}"


def test_mediator_style_q1_search_is_settled_by_one_makespan_search():
    """The mediator's own-makespan search asks Q1(k) first, then bisects: the first question
    (above the first grounding, lower bound + 7) runs the team's minimum-makespan search, every
    later Q1 comes from the cache."""
    sc = random_scenario(3, max_makespan=20)
    planner = TeamPlanner(sc, "team1")
    assert sc.max_makespan > planner.lower_bound + 7
    assert planner.answer(Query("Q1", sc.max_makespan))
    solved = planner.stats.solved
    for horizon in range(sc.max_makespan + 1):
        assert planner.answer(Query("Q1", horizon)) == reference(sc, Query("Q1", horizon))
    assert planner.stats.solved == solved
