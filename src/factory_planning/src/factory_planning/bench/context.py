"""What every benchmark prints and writes about the run itself, so a figure can be judged and
repeated: the machine, the date, the load while it ran, clingo's version and the settings.

The machine is shared by several people; wall-clock figures move with their load, CPU seconds
of the solving process much less. Benchmarks therefore report CPU seconds where a process does
the solving alone, and the load average before and after the run beside every figure.
"""
from __future__ import annotations

import datetime
import os
import platform
import resource
from typing import Any, Dict, Optional

import clingo


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as stream:
            for line in stream:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def load_average() -> Optional[float]:
    """The 1-minute load average (None where the system does not report one)."""
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:
        return None


def machine() -> Dict[str, Any]:
    """Cores, processor, memory, Python and clingo versions, UTC date and the load now."""
    try:
        memory_gib = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2 ** 30, 1)
    except (OSError, ValueError):
        memory_gib = None
    return {"cores": os.cpu_count(), "processor": cpu_model(), "memory_gib": memory_gib,
            "python": platform.python_version(), "clingo": clingo.__version__,
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "load": load_average()}


def describe(settings: Dict[str, Any]) -> str:
    """One line for the top of a benchmark's printout: machine, date, load, settings."""
    m = machine()
    shown = ", ".join(f"{k} {v}" for k, v in settings.items())
    return (f"{m['date']}: {m['cores']} cores ({m['processor']}), {m['memory_gib']} GiB, "
            f"load {m['load']}, Python {m['python']}, clingo {m['clingo']}"
            + (f"; {shown}" if shown else ""))


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far [MB] (Linux reports KiB)."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)
