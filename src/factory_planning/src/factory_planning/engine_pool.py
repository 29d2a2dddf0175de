"""Several query engines in forked worker processes (`--jobs N`): the searches of one batch
run side by side, each worker with its own clingo Control; answers flow back into the parent's
cache and on to every worker with its next task."""
from __future__ import annotations

import multiprocessing
from multiprocessing.connection import wait
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from factory_planning.protocol import AnswerCache
from factory_planning.query_engine import EngineStats, QueryEngine


def _worker_main(conn: Any, engine_args: Tuple[Any, ...]) -> None:
    engine = QueryEngine(*engine_args)
    while True:
        message = conn.recv()
        if message is None:
            break
        task, yes, no = message
        engine.cache.merge(yes, no)
        before = (engine.stats.asked, engine.stats.solved)
        try:
            result = ("ok", engine.run_task(task))
        except Exception as err:  # noqa: BLE001 - reported to the parent as one line
            result = ("error", f"{type(err).__name__}: {err}")
        yes_facts, no_facts = engine.cache.facts()
        conn.send((result, yes_facts, no_facts,
                   engine.stats.asked - before[0], engine.stats.solved - before[1]))


class EnginePool:
    """`jobs` QueryEngines in forked worker processes; tasks run in parallel, answers merge into
    the parent's cache (and go back to every worker with its next task)."""

    def __init__(self, engine_args: Tuple[Any, ...], jobs: int, cache: AnswerCache,
                 stats: EngineStats):
        context = multiprocessing.get_context("fork")
        self.cache = cache
        self.stats = stats
        self.workers = []
        for _ in range(jobs):
            parent, child = context.Pipe()
            process = context.Process(target=_worker_main, args=(child, engine_args),
                                      daemon=True)
            process.start()
            child.close()
            self.workers.append((process, parent))

    def run(self, tasks: Sequence[Tuple[Any, ...]],
            progress: Optional[Callable[[Tuple[Any, ...], Any], None]] = None) -> List[Any]:
        results: List[Any] = [None] * len(tasks)
        pending = list(enumerate(tasks))
        busy: Dict[int, int] = {}
        while pending or busy:
            for index, (_process, conn) in enumerate(self.workers):
                if index not in busy and pending:
                    task_index, task = pending.pop(0)
                    yes, no = self.cache.facts()
                    conn.send((task, yes, no))
                    busy[index] = task_index
            ready = wait([self.workers[i][1] for i in busy])
            for conn in ready:
                index = next(i for i in busy if self.workers[i][1] is conn)
                (status, value), yes, no, asked, solved = conn.recv()
                task_index = busy.pop(index)
                self.cache.merge(yes, no)
                self.stats.asked += asked
                self.stats.solved += solved
                if status == "error":
                    raise RuntimeError(value)
                results[task_index] = value
                if progress:
                    progress(tasks[task_index], value)
        return results

    def close(self) -> None:
        for _process, conn in self.workers:
            try:
                conn.send(None)
            except (BrokenPipeError, OSError):
                pass
        for process, _conn in self.workers:
            process.join(timeout=5)
            if process.is_alive():
                process.terminate()
        self.workers = []
