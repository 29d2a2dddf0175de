"""Report of a factory bag: a folder with the summary text, the recorded plan, the Gantt chart
of planned against executed actions per robot, a top-down picture per team with the robots'
trajectories, the plan's own Gantt chart, and an HTML page tying them together.

The bag is read by factory_monitoring.bag, planned and executed are lined up by
factory_monitoring.execution, pictures drawn by factory_monitoring.charts. A bag of an aborted
run gives a report of what happened until it ended. ROS-free (no roscore).
"""
from __future__ import annotations

import html
import json
import os
from collections import Counter
from typing import Any, Callable, Dict, List, Optional, Tuple

from factory_monitoring.bag import (LOG_ERROR, BagReport, ReportError, ThrottledProgress,
                                    change_text, operator_text, read_bag, require_plan)
from factory_monitoring.execution import (Fault, TeamExecution, TransferOutcome, team_executions,
                                          transfer_outcomes)
from factory_planning.coordination_progress import progress_text
from factory_planning.plan_io import cost_text

__all__ = ["ReportError", "ThrottledProgress", "read_bag", "require_plan", "summary",
           "write_report", "full_plan"]

Validate = Callable[[Dict[str, Any]], List[str]]
MAX_LOG_LINES = 12          # distinct warning/error lines listed in the summary


def full_plan(report: BagReport) -> Dict[str, Any]:
    """The global plan with every team's actions (DESIGN section 5): the JSON of older bags,
    else assembled from the mediator's GlobalPlan and each team's own plan (`require_plan`)."""
    return require_plan(report)


def _step_text(step: Optional[int]) -> str:
    return "?" if step is None else str(step)


def _transfer_line(t: TransferOutcome) -> str:
    planned = (f"lend step {_step_text(t.planned_lend)}, arrival step "
               f"{_step_text(t.planned_arrival)}") if t.planned_lend is not None else "not planned"
    if t.lent_s is None:
        actual = "not lent (no transfer_out recorded)"
    else:
        actual = f"lent at step {_step_text(t.lent_step)} ({t.lent_s:.1f} s)"
        if t.arrived_s is None:
            actual += ", not arrived"
        else:
            where = (f"during {t.to_team}'s step {t.arrival_step}" if t.arrival_step is not None
                     else f"before {t.to_team} started")
            actual += f", arrived at {t.arrived_s:.1f} s ({where})"
    return (f"  {t.robot or '?'}: {t.from_team} -> {t.to_team} ({t.robot_type}): planned "
            f"{planned}; actual: {actual}")


def recorded_line(report: BagReport) -> str:
    """What the bag holds of what the report and a replay use, and what it lacks."""
    kinds = [("global plan", 1 if report.global_plan else 0),
             ("coordination progress", len(report.progress)),
             ("team plans", sum(len(v) for v in report.plans.values())),
             ("execution statuses", sum(len(v) for v in report.statuses.values())),
             ("transfer events", len(report.transfers)),
             ("robot poses", len(report.trajectories)),
             ("obstacle grids", sum(len(v) for v in report.obstacles.values())),
             ("workspace frames", len(report.workspaces)),
             ("workspace markers", len(report.pit_stops))]
    units = {"robot poses": "robot(s)", "workspace frames": "team(s)",
             "workspace markers": "team(s)"}
    held = [f"{name} ({count}{' ' + units[name] if name in units else ''})"
            for name, count in kinds if count]
    missing = [name for name, count in kinds if not count]
    return "recorded: " + (", ".join(held) or "nothing the report reads") + \
        (f"; not in the bag: {', '.join(missing)}" if missing else "")


def fault_text(fault: Fault) -> str:
    """`[cause: robots] detail`; a bag of an older release has no cause: the detail alone."""
    robots = f": {', '.join(fault.robots)}" if fault.robots else ""
    tag = f"[{fault.cause}{robots}] " if fault.cause else ""
    return tag + (fault.detail or "(no detail given)")


def run_ending(report: BagReport) -> str:
    """How the run ended, one line: the watchdog's verdict on /factory/run (completed, stopped
    by watchdog, fatal fault, aborted by SIGINT), or, in a bag without one, what the statuses
    show (a bag closed while teams were still executing was stopped from outside)."""
    ends = [(t, verdict) for t, verdict in report.run_states if verdict.ended]
    if ends:
        time_s, verdict = ends[0]
        return f"run: {verdict.text()} (at {time_s:.1f} s of the bag)"
    if report.mediator_failed:
        return (f"run: fatal fault: the mediator: {report.last_mediator_status} "
                "(no verdict recorded)")
    states = {team: record.state for team, record in report.executions.items()}
    if not states:
        return ("run: no execution recorded (planning only, or the bag was closed before the "
                "teams started) and no watchdog verdict")
    if all(state == "done" for state in states.values()):
        return "run: completed (every team done; no watchdog verdict recorded)"
    failed = sorted(team for team, state in states.items() if state == "failed")
    if failed:
        return (f"run: ended with {', '.join(failed)} failed and no watchdog verdict recorded "
                "(the bag was closed before the watchdog decided)")
    return ("run: aborted: the bag was closed while the run was still going and no watchdog "
            "verdict was recorded (stopped from outside: SIGINT, Ctrl-C or a killed launch)")


def optimality_line(global_summary: Optional[Dict[str, Any]]) -> Optional[str]:
    """What the mediator's last GlobalPlan claims about its makespan, honestly: after a
    re-coordination from step s only the remaining problem from s, with the transfers under
    way at s kept, was solved optimally (the whole run's makespan is not proven optimal)."""
    if not global_summary:
        return None
    s = global_summary.get("from_step", 0)
    proven = global_summary.get("makespan_optimal")
    if s:
        return (f"  re-coordinated from step {s}: the global makespan is "
                f"{'optimal' if proven else 'not proven optimal'} for the remaining problem "
                f"from step {s} under the transfers kept then, not proven optimal for the "
                "whole run")
    return ("  global makespan proven optimal (no smaller one admits a collaboration)"
            if proven else "  global makespan not proven optimal")


def summary(report: BagReport, plan: Dict[str, Any],
            executions: Optional[Dict[str, TeamExecution]] = None,
            step_s: Optional[float] = None) -> str:
    """The human summary: what the bag holds, global makespan, transfers, per-team makespans,
    then (when the bag has execution) planned against executed, replans and their causes,
    faults, perceived obstacle changes with the replans after them, transfers planned against
    actual, and the status timeline."""
    if executions is None:
        executions, step_s = team_executions(report)
    lines = [f"factory report: {report.path} ({report.duration_s:.1f} s, "
             f"{report.messages} messages)", recorded_line(report), run_ending(report),
             f"{plan.get('scenario', '?')}: global makespan {plan['makespan']}, "
             f"{len(plan.get('transfers', []))} transfer(s)"]
    claim = optimality_line(report.global_summary)
    if claim:
        lines.append(claim)
    if report.progress:
        time_s, last = report.progress[-1]
        lines.append(f"  coordination ({len(report.progress)} progress update(s), the last at "
                     f"{time_s:.1f} s): {progress_text(last)}")
    for t in plan.get("transfers", []):
        robots = f" ({', '.join(t['robots'])})" if t.get("robots") else ""
        lines.append(f"  transfer: {t['from']} lends {t['count']} {t['type']}{robots} at step "
                     f"{t['lend_step']}, arriving at {t['to']} at step {t['arrive_step']}")
    for team, entry in plan["teams"].items():
        costs = cost_text(entry)       # a capped cost search: its cap, bound and gap
        actions = f", {len(entry['actions'])} actions" if entry.get("actions") else ""
        line = f"  {team}: makespan {entry.get('makespan', '?')}{actions}" + \
            (f", {costs}" if costs else "")
        published = report.team_plans.get(team)
        if published is None:
            line += f"; no plan recorded on /{team}/plan"
        elif published.makespan != entry.get("makespan") or published.updates > 1:
            line += (f"; /{team}/plan: makespan {published.makespan}, "
                     f"{published.updates} plan(s) published")
        lines.append(line)
    executed = {t: e for t, e in executions.items() if e.final_state}
    if report.executions:
        lines.append("execution:")
        for team in plan["teams"]:
            record = report.executions.get(team)
            if record is None:
                lines.append(f"  {team}: no execution status recorded")
                continue
            wall = (f", {record.ended_s - record.started_s:.1f} s wall time"
                    if record.started_s is not None and record.ended_s is not None else "")
            steps = record.step if record.state == "done" else max(0, record.step)
            line = f"  {team}: {record.state}, {steps}/{record.makespan} steps executed{wall}"
            if record.state not in ("done",) and record.detail:
                line += f": {record.detail}"
            lines.append(line)
        unfinished = [t for t in plan["teams"] if t in report.executions
                      and report.executions[t].state not in ("done", "failed")]
        if unfinished:
            lines.append(f"  the run was interrupted: the bag ends while {', '.join(unfinished)} "
                         f"{'was' if len(unfinished) == 1 else 'were'} still executing")
    if executed:
        lines.append(f"planned vs executed (planned step: {step_s:g} s):")
        for team, e in executed.items():
            planned = (f"planned makespan {e.planned_makespan} "
                       f"({e.planned_makespan * step_s:.1f} s)"
                       if e.planned_makespan is not None else "no plan")
            wall = (e.ended_s if e.ended_s is not None else report.duration_s) - \
                (e.started_s if e.started_s is not None else 0.0)
            final = (f", final plan makespan {e.final_makespan}"
                     if e.final_makespan != e.planned_makespan else "")
            lines.append(f"  {team}: {planned}; executed {e.steps_done} step(s) in {wall:.1f} s"
                         f"{final}, {e.final_state}; {len(e.replans)} replan(s)")
        replans = [(r.time_s, t, r) for t, e in executed.items() for r in e.replans]
        lines.append("replans:" if replans else "replans: none")
        for time_s, team, r in sorted(replans, key=lambda x: x[0]):
            lines.append(f"  {team} at {time_s:.1f} s, step {r.step}: {fault_text(r)}")
    faults = [(f.time_s, team, f.step, fault_text(f)) for team, e in executions.items()
              for f in e.failures]
    errors = [p for p in report.problems if p.level >= LOG_ERROR]
    warnings = Counter(p.node for p in report.problems if p.level < LOG_ERROR)
    if faults or report.problems:
        lines.append("faults:")
        for time_s, team, step, detail in sorted(faults):
            lines.append(f"  {team} failed at {time_s:.1f} s, step {step}: {detail}")
        seen = Counter((p.level_name, p.node, p.text) for p in errors)
        for (level, node, text), count in list(seen.items())[:MAX_LOG_LINES]:
            lines.append(f"  {level} {node}{f' (x{count})' if count > 1 else ''}: {text}")
        if len(seen) > MAX_LOG_LINES:
            lines.append(f"  ... {len(seen) - MAX_LOG_LINES} more distinct error line(s)")
        if warnings:
            lines.append("  warnings: " + ", ".join(f"{n} {c}" for n, c in warnings.most_common()))
    elif executed:
        lines.append("faults: none")
    if report.obstacle_changes:
        lines.append("perceived obstacles (changes, and the replans until the team's next "
                     "change):")
        for c in report.obstacle_changes:
            replans = (f"; {len(c.replans)} replan(s) after it: {'; '.join(c.replans)}"
                       if c.replans else "; no replan after it")
            lines.append(f"  {c.time_s:7.1f}  {c.team}: {change_text(c)}{replans}")
    elif report.obstacles:
        lines.append("perceived obstacles: no change")
    outcomes = transfer_outcomes(report, executions)
    if outcomes and (report.transfers or executed):
        lines.append("transfers (planned; actual):")
        lines.extend(_transfer_line(t) for t in outcomes)
    if report.operator:
        lines.append("operator:")
        paused_at = None
        for time_s, state, reason in report.operator:
            held = (f" after {time_s - paused_at:.1f} s paused"
                    if state != "paused" and paused_at is not None else "")
            lines.append(f"  {time_s:7.1f}  {operator_text(state, reason)}{held}")
            paused_at = time_s if state == "paused" else None
    lines.append("status timeline [s since the bag start]:")
    lines.extend(f"  {e.time_s:7.1f}  {e.source}: {e.text}" for e in report.events)
    return "\n".join(lines)


def write_report(report: BagReport, out_dir: str, validate: Optional[Validate] = None,
                 progress: Optional[Callable[[str], None]] = None
                 ) -> Tuple[str, Dict[str, str]]:
    """Writes the report folder `out_dir`: summary.txt, plan.json, gantt.png (planned against
    executed), plan_gantt.png (the plan alone), topdown_<team>.png and index.html. Returns
    the summary and the files by kind. `validate` (plan -> violations) adds a validation
    line."""
    from factory_monitoring.charts import draw_execution_gantt, draw_topdown, robot_colours
    from factory_planning.gantt import draw_gantt     # matplotlib only when a chart is drawn
    say = progress or (lambda _: None)
    plan = full_plan(report)
    executions, step_s = team_executions(report)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as err:
        raise ReportError(f"{out_dir}: cannot create the report folder "
                          f"({err.strerror})") from None
    files = {"page": os.path.join(out_dir, "index.html"),
             "summary": os.path.join(out_dir, "summary.txt"),
             "plan": os.path.join(out_dir, "plan.json"),
             "gantt": os.path.join(out_dir, "gantt.png"),
             "plan_gantt": os.path.join(out_dir, "plan_gantt.png")}
    text = summary(report, plan, executions, step_s)
    if validate is not None:
        violations = validate(plan)
        text += "\nvalidation: " + (f"FAILED: {violations[0]}" if violations else
                                    "the global plan satisfies every rule of DESIGN section 4")
    transfers = transfer_outcomes(report, executions)
    try:
        with open(files["summary"], "w", encoding="utf-8") as stream:
            stream.write(text + "\n")
        with open(files["plan"], "w", encoding="utf-8") as stream:
            json.dump(plan, stream, indent=2)
            stream.write("\n")
        say("drawing the Gantt charts")
        draw_execution_gantt(executions, transfers, files["gantt"],
                             f"{plan.get('scenario', '')}: planned against executed", step_s)
        draw_gantt(plan, files["plan_gantt"])
        colours = robot_colours(list(report.trajectories))
        for team, execution in executions.items():
            path = os.path.join(out_dir, f"topdown_{team}.png")
            if team in report.workspaces and team in report.obstacles:
                say(f"drawing {team}'s workspace")
            if draw_topdown(report, execution, path, colours):
                files[f"topdown_{team}"] = path
        files.update(write_ar_frames(report, out_dir, say))
        with open(files["page"], "w", encoding="utf-8") as stream:
            stream.write(page(report, plan, executions, transfers, text, files))
    except OSError as err:
        raise ReportError(f"{out_dir}: cannot write the report ({err.strerror})") from None
    return text, files


def write_ar_frames(report: BagReport, out_dir: str,
                    say: Callable[[str], None]) -> Dict[str, str]:
    """Each team's last recorded AR view as ar_<team>.jpg (the JPEG as recorded, once it is
    known to decode); a frame that does not is left out and said."""
    from factory_monitoring.images import ImageError, decode_jpeg
    files = {}
    for team, (time_s, fmt, data) in sorted(report.ar_frames.items()):
        try:
            decode_jpeg(fmt, data)
        except ImageError as err:
            say(f"{team}'s AR view at {time_s:.1f} s left out: {err}")
            continue
        path = os.path.join(out_dir, f"ar_{team}.jpg")
        with open(path, "wb") as stream:
            stream.write(data)
        files[f"ar_{team}"] = path
    return files


def team_problems(report: BagReport, team: str) -> int:
    """How many WARN-or-worse lines the team's own nodes logged (a lost robot, a dead sensor:
    what a team can survive without failing still shows)."""
    return sum(1 for p in report.problems if p.node.startswith(f"/{team}/"))


def _rel(path: str, files: Dict[str, str]) -> str:
    return html.escape(os.path.relpath(path, os.path.dirname(files["page"])))


def page(report: BagReport, plan: Dict[str, Any], executions: Dict[str, TeamExecution],
         transfers: List[TransferOutcome], text: str, files: Dict[str, str]) -> str:
    """The HTML page of the report: per-team table, the pictures, transfers, the summary."""
    esc = html.escape
    rows = []
    for team, e in executions.items():
        record = report.executions.get(team)
        wall = (f"{record.ended_s - record.started_s:.1f} s" if record and record.started_s
                is not None and record.ended_s is not None else "")
        rows.append(f"<tr><td>{esc(team)}</td><td>{_step_text(e.planned_makespan)}</td>"
                    f"<td>{e.steps_done}</td><td>{_step_text(e.final_makespan)}</td>"
                    f"<td>{esc(e.final_state or 'not executed')}</td><td>{wall}</td>"
                    f"<td>{len(e.replans)}</td><td>{len(e.failures)}</td>"
                    f"<td>{team_problems(report, team)}</td></tr>")
    transfer_rows = [
        f"<tr><td>{esc(t.robot)}</td><td>{esc(t.from_team)} &rarr; {esc(t.to_team)}</td>"
        f"<td>{_step_text(t.planned_lend)} / {_step_text(t.planned_arrival)}</td>"
        f"<td>{_step_text(t.lent_step)} / {_step_text(t.arrival_step)}</td></tr>"
        for t in transfers]
    pictures = [("Planned against executed", files["gantt"])] + [
        (f"{team}: workspace and trajectories", files[f"topdown_{team}"])
        for team in executions if f"topdown_{team}" in files] + [
        (f"{team}: overhead camera, augmented view (last recorded frame)", files[f"ar_{team}"])
        for team in executions if f"ar_{team}" in files] + [
        ("The plan (plan steps)", files["plan_gantt"])]
    figures = "\n".join(f'<figure><img src="{_rel(p, files)}" alt="{esc(c)}">'
                        f"<figcaption>{esc(c)}</figcaption></figure>" for c, p in pictures)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Factory report: {esc(plan.get('scenario', ''))}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1400px; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
td, th {{ border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: left; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; border: 1px solid #eee; }}
pre {{ background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.85em; }}
</style></head><body>
<h1>Factory report: {esc(plan.get('scenario', ''))}</h1>
<p>Bag <code>{esc(report.path)}</code>, {report.duration_s:.1f} s, {report.messages} messages.
Global makespan {plan['makespan']}, {len(plan.get('transfers', []))} transfer(s).
Files: <a href="{_rel(files['summary'], files)}">summary.txt</a>,
<a href="{_rel(files['plan'], files)}">plan.json</a>.</p>
<h2>Teams</h2>
<table><tr><th>team</th><th>planned makespan</th><th>steps executed</th>
<th>final plan makespan</th><th>state</th><th>wall time</th><th>replans</th><th>failures</th>
<th>warnings and errors of its nodes</th></tr>
{''.join(rows)}</table>
<h2>Transfers</h2>
<table><tr><th>robot</th><th>from &rarr; to</th><th>planned lend / arrival step</th>
<th>actual lend / arrival step</th></tr>
{''.join(transfer_rows) or '<tr><td colspan="4">none</td></tr>'}</table>
<h2>Pictures</h2>
{figures}
<h2>Summary</h2>
<pre>{esc(text)}</pre>
</body></html>
"""
