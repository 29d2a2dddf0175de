"""Teams as worker processes on this machine: what `cogfactory plan` and the benchmarks use in
place of ROS services. Each worker is given only its team's share of the scenario (the same
text a team node receives), so the privacy split holds in one process tree too: the mediator
gets an `Assignment` (makespan, optimal) from `assign`, while the team's plan stays with its
client (`plan`), which only the operator's code that owns every team reads."""
from __future__ import annotations

import multiprocessing
import time
import traceback
from typing import Any, Dict, List, Optional, Sequence

import yaml

from factory_planning.logs import to_stderr
from factory_planning.mediator import Assignment
from factory_planning.plan_io import team_plan_to_json
from factory_planning.protocol import Commitment, Query
from factory_planning.scenario import Scenario, parse_scenario_text, team_view


class TeamWorkerError(Exception):
    """The team's worker failed; the message names the team and the reason (one line)."""


def _serve(team_text: str, team_name: str, jobs: int, optimize: Optional[str],
           timeout_s: Optional[float], connection) -> None:
    from factory_planning.team_planner import TeamPlanner   # imported in the worker only
    to_stderr("cogfactory")                                 # a spawned process starts bare
    cpu = time.process_time()
    try:
        planner = TeamPlanner(parse_scenario_text(team_text, f"{team_name} share"), team_name,
                              jobs=jobs)
    except Exception as err:                                  # reported to the parent
        connection.send(("error", f"{type(err).__name__}: {err}"))
        return
    connection.send(("ready", None, time.process_time() - cpu))
    while True:
        request = connection.recv()
        cpu = time.process_time()
        if request[0] == "close":
            planner.close()
            connection.send(("closed", None))
            return
        try:
            if request[0] == "answer_batch":
                result: Any = planner.answer_batch(request[1])
            else:
                commitments, horizon = request[1], request[2]
                plan = planner.plan(commitments, horizon=horizon, optimize=optimize,
                                    timeout_s=timeout_s)
                result = (team_plan_to_json(plan), plan.optimal)
            connection.send(("ok", result, time.process_time() - cpu))
        except Exception as err:
            connection.send(("error", f"{type(err).__name__}: {err}".splitlines()[0]
                             if str(err) else traceback.format_exc().splitlines()[-1]))


class ProcessTeamClient:
    """A TeamClient (see factory_planning.mediator) whose team planner runs in its own process."""

    def __init__(self, scenario: Scenario, team_name: str, jobs: int = 1,
                 optimize: Optional[str] = None, timeout_s: Optional[float] = 60.0):
        self.name = team_name
        self.plan: Optional[Dict[str, Any]] = None      # the team's plan after `assign`
        # [s] CPU time the worker spent on its last request (its grounding, then each batch or
        # assign): what the team would need on a computer of its own (`bench scale`)
        self.last_cpu_s: Optional[float] = None
        share = yaml.safe_dump(team_view(scenario, team_name), sort_keys=False)
        context = multiprocessing.get_context("spawn")
        self.connection, child = context.Pipe()
        self.process = context.Process(target=_serve, name=f"team-{team_name}", daemon=True,
                                       args=(share, team_name, jobs, optimize, timeout_s,
                                             child))
        self.process.start()
        child.close()          # so that a dead worker shows as end-of-file, not as silence
        self._reply()                                          # wait until grounded

    def _request(self, *request: Any) -> Any:
        try:
            self.connection.send(request)
        except OSError:
            raise self._ended() from None
        return self._reply()

    def _ended(self) -> TeamWorkerError:
        self.process.join(timeout=1.0)
        return TeamWorkerError(f"team {self.name}: planner process ended unexpectedly "
                               f"(exit code {self.process.exitcode})")

    def _reply(self) -> Any:
        try:
            status, value, *cpu = self.connection.recv()
        except (EOFError, OSError):
            raise self._ended() from None
        if status == "error":
            raise TeamWorkerError(f"team {self.name}: {value}")
        self.last_cpu_s = cpu[0] if cpu else None
        return value

    def answer_batch(self, queries: Sequence[Query]) -> List[bool]:
        return self._request("answer_batch", list(queries))

    def assign(self, commitments: Sequence[Commitment], horizon: int) -> Assignment:
        self.plan, optimal = self._request("assign", list(commitments), horizon)
        return Assignment(makespan=self.plan["makespan"], optimal=optimal)

    def close(self) -> None:
        if self.process.is_alive():
            try:
                self._request("close")
            except TeamWorkerError:
                pass
        self.process.join(timeout=10.0)
        if self.process.is_alive():
            self.process.terminate()
