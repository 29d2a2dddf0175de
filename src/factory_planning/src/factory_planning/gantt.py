"""Gantt chart of a plan (DESIGN §5 JSON): one row per robot, grouped by team, one bar per
action coloured by kind, and an arrow for each transfer from the lender's row to the
borrower's."""
from __future__ import annotations

from typing import Any, Dict, List, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt                        # noqa: E402  (after choosing Agg)
from matplotlib.patches import Patch                   # noqa: E402

COLOURS = {"move": "#8ecae6", "change_tool": "#ffb703", "process": "#219ebc",
           "charge": "#90be6d", "lend": "#e63946"}


def rows_of(plan: Dict[str, Any]) -> List[Tuple[str, str]]:
    """(team, robot) rows in team order, robots in order of first appearance."""
    rows: List[Tuple[str, str]] = []
    for team, entry in plan["teams"].items():
        for action in sorted(entry["actions"], key=lambda a: (a["robot"], a["t"])):
            if (team, action["robot"]) not in rows:
                rows.append((team, action["robot"]))
    return rows


def draw_gantt(plan: Dict[str, Any], path: str, title: str = "") -> None:
    rows = rows_of(plan)
    index = {row: i for i, row in enumerate(rows)}
    height = max(2.5, 0.38 * len(rows) + 1.4)
    figure, axes = plt.subplots(figsize=(max(8.0, 0.32 * plan["makespan"] + 3), height))
    for team, entry in plan["teams"].items():
        for action in entry["actions"]:
            y = index[(team, action["robot"])]
            axes.barh(y, 1.0, left=action["t"], height=0.7, color=COLOURS[action["action"]],
                      edgecolor="white", linewidth=0.5)
            if action["action"] == "process":
                axes.text(action["t"] + 0.5, y, action["toy"], ha="center", va="center",
                          fontsize=6, color="white")
    for transfer in plan.get("transfers", []):
        for robot in transfer.get("robots", []):
            lender = (transfer["from"], robot)
            borrower = (transfer["to"], robot)
            if lender in index and borrower in index:
                axes.annotate("", xy=(transfer["arrive_step"], index[borrower]),
                              xytext=(transfer["lend_step"] + 1, index[lender]),
                              arrowprops={"arrowstyle": "->", "color": COLOURS["lend"],
                                          "lw": 1.2})
    axes.set_yticks(range(len(rows)))
    axes.set_yticklabels([f"{team}: {robot}" for team, robot in rows], fontsize=8)
    axes.invert_yaxis()
    axes.set_xlim(0, max(plan["makespan"], 1))
    axes.set_xlabel("plan step")
    axes.axvline(plan["makespan"], color="black", linewidth=0.8, linestyle="--")
    axes.grid(axis="x", linewidth=0.3)
    axes.legend(handles=[Patch(color=c, label=k) for k, c in COLOURS.items()],
                loc="upper center", bbox_to_anchor=(0.5, -0.12 - 0.4 / height), ncol=5,
                fontsize=8, frameon=False)
    axes.set_title(title or f"{plan.get('scenario', '')}: global makespan {plan['makespan']}")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
