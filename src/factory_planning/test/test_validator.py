"""The independent plan validator: one valid plan and one hand-made invalid plan per rule."""
from __future__ import annotations

import copy
import json

import pytest

from factory_planning.cli import main
from factory_planning.plan_io import team_plan_from_json
from factory_planning.plan_schema import PlanFormatError, borrowed_arrivals
from factory_planning.protocol import Commitment
from factory_planning.scenario import parse_scenario
from factory_planning.validator import validate_plan, validate_team_plan
from scenario_builder import tiny_document, tiny_scenario


def act(t, robot, action, **fields):
    return {"t": t, "robot": robot, "action": action, **fields}


# w1 alone: cut then carve toy t1 (slot 2, processed from (2, 2)).
VALID = {"makespan": 7, "actions": [
    act(0, "w1", "change_tool", tool="cut"),
    act(1, "w1", "move", to=[2, 2]),
    act(2, "w1", "process", toy="t1", stage="cut"),
    act(3, "w1", "move", to=[1, 1]),
    act(4, "w1", "change_tool", tool="carve"),
    act(5, "w1", "move", to=[2, 2]),
    act(6, "w1", "process", toy="t1", stage="carve"),
]}

TWO_ROBOTS = [{"name": "w1", "type": "wet_worker", "start": [1, 1]},
              {"name": "w2", "type": "wet_worker", "start": [2, 1]}]


def first(scenario, plan, commitments=()):
    violations = validate_team_plan(scenario, "team1", plan, commitments)
    return str(violations[0]) if violations else None


def replaced(plan, index, action):
    plan = copy.deepcopy(plan)
    plan["actions"][index] = action
    return plan


def test_valid_plan_passes():
    assert first(tiny_scenario(), VALID) is None


@pytest.mark.parametrize("plan, message", [
    (replaced(VALID, 1, act(1, "w1", "move", to=[3, 2])),
     "move-adjacent: team1 step 1 w1: (1,1)->(3,2) is not a move to a neighbouring cell"),
    (replaced(VALID, 2, act(2, "w1", "process", toy="t1", stage="carve")),
     "process-tool: team1 step 2 w1: carve needs tool carve, robot holds cut"),
    (replaced(VALID, 3, act(3, "w1", "move", to=[2, 1])),
     "tool-pit-stop: team1 step 4 w1: tools are changed at the pit stop (1,1), robot is at (2,1)"),
    (replaced(VALID, 1, act(1, "w1", "move", to=[1, 2])),
     "process-position: team1 step 2 w1: t1 is processed from (2,2), robot is at (1,2)"),
    (replaced(VALID, 6, act(6, "w1", "process", toy="t9", stage="carve")),
     "unknown-toy: team1 step 6 w1: t9 is not a toy of the team"),
    ({"makespan": 7, "actions": VALID["actions"][:6]},
     "goal-incomplete: team1 step 7: t1 still needs carve at the makespan 7"),
    ({"makespan": 6, "actions": VALID["actions"]},
     "after-makespan: team1 step 6 w1: action after the plan's makespan 6"),
    ({"makespan": 7, "actions": VALID["actions"] + [act(6, "w1", "move", to=[1, 1])]},
     "one-action: team1 step 6 w1: a robot does at most one action per step"),
    (replaced(VALID, 0, act(0, "x9", "change_tool", tool="cut")),
     "unknown-robot: team1 step 0 x9: the robot is not in this team's plan"),
])
def test_single_robot_rules(plan, message):
    assert first(tiny_scenario(), plan).startswith(message)


def test_tool_must_be_a_team_stage():
    plan = replaced(VALID, 0, act(0, "w1", "change_tool", tool="paint"))
    assert first(tiny_scenario(), plan) == \
        "tool-unknown: team1 step 0 w1: paint is not a stage of the team"


def test_process_order():
    scenario = tiny_scenario()
    plan = {"makespan": 3, "actions": [act(0, "w1", "change_tool", tool="carve"),
                                       act(1, "w1", "move", to=[2, 2]),
                                       act(2, "w1", "process", toy="t1", stage="carve")]}
    assert first(scenario, plan) == \
        "process-order: team1 step 2 w1: next stage of t1 is cut, not carve"


def test_dry_worker_cannot_cut():
    scenario = tiny_scenario(robots=[{"name": "d1", "type": "dry_worker", "start": [1, 1]}])
    plan = {"makespan": 3, "actions": [act(0, "d1", "change_tool", tool="cut"),
                                       act(1, "d1", "move", to=[2, 2]),
                                       act(2, "d1", "process", toy="t1", stage="cut")]}
    assert first(scenario, plan) == "process-capability: team1 step 2 d1: a dry_worker cannot cut"


def test_move_into_obstacle_and_outside():
    scenario = tiny_scenario(obstacles=[(2, 1)])
    into = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 1])]}
    assert first(scenario, into) == "move-obstacle: team1 step 0 w1: (2,1) is an obstacle"
    outside = {"makespan": 1, "actions": [act(0, "w1", "move", to=[0, 1])]}
    assert first(scenario, outside).startswith("move-outside: team1 step 0 w1: (0,1) is outside")


def test_corner_cut():
    scenario = tiny_scenario(obstacles=[(2, 1)])
    plan = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 2])]}
    assert first(scenario, plan) == \
        "corner-cut: team1 step 0 w1: (1,1)->(2,2) cuts obstacle (2,1)"


def test_diagonal_without_obstacle_is_fine_but_goal_is_checked():
    plan = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 2])]}
    assert first(tiny_scenario(), plan).startswith("goal-incomplete")


def test_vertex_collision_outside_pit_stop_only():
    scenario = tiny_scenario(robots=TWO_ROBOTS)
    collide = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 2]),
                                          act(0, "w2", "move", to=[2, 2])]}
    assert first(scenario, collide) == \
        "vertex-collision: team1 step 0 w2: w2 and w1 are both at (2,2) at step 1"
    # Both robots may stand in the pit stop.
    pit = {"makespan": 1, "actions": [act(0, "w2", "move", to=[1, 1])]}
    assert first(scenario, pit).startswith("goal-incomplete")


def test_edge_swap():
    scenario = tiny_scenario(robots=TWO_ROBOTS)
    plan = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 1]),
                                       act(0, "w2", "move", to=[1, 1])]}
    assert first(scenario, plan) == "edge-swap: team1 step 0 w1: w1 and w2 swap (1,1)<->(2,1)"


def test_crossing_diagonals():
    scenario = tiny_scenario(robots=TWO_ROBOTS)
    plan = {"makespan": 1, "actions": [act(0, "w1", "move", to=[2, 2]),
                                       act(0, "w2", "move", to=[1, 2])]}
    assert first(scenario, plan).startswith(
        "diagonal-cross: team1 step 0 w1: w1 (1,1)->(2,2) crosses w2 (2,1)->(1,2)")


def test_parallel_moves_are_fine():
    scenario = tiny_scenario(robots=TWO_ROBOTS)
    plan = {"makespan": 1, "actions": [act(0, "w1", "move", to=[1, 2]),
                                       act(0, "w2", "move", to=[2, 2])]}
    assert first(scenario, plan).startswith("goal-incomplete")


BATTERY_ROBOTS = [{"name": "w1", "type": "wet_worker", "start": [1, 1], "battery": 2},
                  {"name": "c1", "type": "charger", "start": [2, 1]}]


def test_battery_runs_out():
    scenario = tiny_scenario(robots=BATTERY_ROBOTS)
    assert first(scenario, VALID) == \
        "battery-empty: team1 step 2 w1: battery is empty, cannot process"


def test_charging_refills_and_the_worker_waits():
    scenario = tiny_scenario(robots=BATTERY_ROBOTS)
    charged = {"makespan": 3, "actions": [act(0, "w1", "change_tool", tool="cut"),
                                          act(1, "c1", "charge", target="w1"),
                                          act(2, "w1", "move", to=[2, 2])]}
    assert first(scenario, charged).startswith("goal-incomplete")   # no battery violation
    busy = {"makespan": 2, "actions": [act(1, "c1", "charge", target="w1"),
                                       act(1, "w1", "move", to=[1, 2])]}
    assert first(scenario, busy) == \
        "charge-busy: team1 step 1 w1: the robot is charged and cannot move"


def test_charge_rules():
    scenario = tiny_scenario(robots=BATTERY_ROBOTS + [
        {"name": "c2", "type": "charger", "start": [4, 2]}])
    far = {"makespan": 1, "actions": [act(0, "c2", "charge", target="w1")]}
    assert first(scenario, far) == ("charge-distance: team1 step 0 c2: w1 at (1,1) is not in the "
                                    "same or a neighbouring cell of (4,2)")
    worker = {"makespan": 1, "actions": [act(0, "w1", "charge", target="c1")]}
    assert first(scenario, worker) == "charge-not-charger: team1 step 0 w1: only chargers charge"
    tool = {"makespan": 1, "actions": [act(0, "c1", "change_tool", tool="cut")]}
    assert first(scenario, tool) == "tool-charger: team1 step 0 c1: chargers do not change tools"


def lending_scenario():
    return tiny_scenario(robots=TWO_ROBOTS, toys=[])


def test_lend_commitment_must_be_met():
    scenario = lending_scenario()
    lend = [Commitment("lend", "wet_worker", 1, 1)]
    plan = {"makespan": 2, "actions": [act(1, "w1", "lend")]}
    assert first(scenario, plan, lend) is None
    assert first(scenario, {"makespan": 2, "actions": []}, lend) == \
        "commitment-lend: team1 step 1: lends 0 wet_worker at this step, committed to 1"


def test_lend_from_pit_stop_and_absent_after():
    scenario = lending_scenario()
    lend = [Commitment("lend", "wet_worker", 1, 0)]
    away = {"makespan": 1, "actions": [act(0, "w2", "lend")]}
    assert first(scenario, away, lend).startswith("lend-position: team1 step 0 w2")
    gone = {"makespan": 2, "actions": [act(0, "w1", "lend"), act(1, "w1", "move", to=[1, 2])]}
    assert first(scenario, gone, lend).startswith("absent-robot: team1 step 1 w1")


def test_borrowed_robots_appear_at_the_pit_stop():
    scenario = tiny_scenario(robots=[{"name": "d1", "type": "dry_worker", "start": [3, 1]}])
    borrow = [Commitment("borrow", "wet_worker", 1, 2)]
    assert [a.robot for a in borrowed_arrivals(borrow)] == ["borrowed:wet_worker:1"]
    b = "borrowed:wet_worker:1"
    actions = [act(2 + a["t"], b, a["action"], **{k: v for k, v in a.items()
                                                   if k not in ("t", "robot", "action")})
               for a in VALID["actions"]]
    assert first(scenario, {"makespan": 9, "actions": actions}, borrow) is None
    early = [dict(a, t=a["t"] - 1) for a in actions]
    assert first(scenario, {"makespan": 9, "actions": early}, borrow).startswith(
        "absent-robot: team1 step 1 borrowed:wet_worker:1")


def two_team_scenario():
    document = tiny_document(robots=TWO_ROBOTS, toys=[])
    team2 = copy.deepcopy(document["teams"][0])
    team2.update(name="team2", robots=[{"name": "d2", "type": "dry_worker", "start": [3, 1]}],
                 toys=[{"id": "t1", "slot": 2}])
    team2["workspace"]["origin"] = [3.0, 0.0, 0.0]      # beside team1's floor, not on it
    document["teams"].append(team2)
    return parse_scenario(document, "two.yaml")


def global_plan(arrive_step):
    shifted = [dict(a, t=a["t"] + arrive_step) for a in VALID["actions"]]
    return {"scenario": "tiny", "makespan": 7 + arrive_step,
            "transfers": [{"from": "team1", "to": "team2", "type": "wet_worker", "count": 1,
                           "lend_step": 0, "arrive_step": arrive_step, "robots": ["w1"]}],
            "teams": {"team1": {"makespan": 1, "actions": [act(0, "w1", "lend", to="team2")]},
                      "team2": {"makespan": 7 + arrive_step, "actions": shifted}}}


def test_global_plan_with_bound_transfer(tmp_path, capsys):
    scenario = two_team_scenario()
    assert validate_plan(scenario, global_plan(1)) == []
    assert str(validate_plan(scenario, global_plan(0))[0]) == (
        "transfer-delay: team2 step 0: robots lent by team1 at 0 cannot arrive before step 1 "
        "(delay 1)")


def test_validate_command(tmp_path, capsys):
    scenario_file = tmp_path / "tiny.yaml"
    import yaml
    scenario_file.write_text(yaml.safe_dump(tiny_document()))
    good = tmp_path / "good.json"
    good.write_text(json.dumps({"scenario": "tiny", "makespan": 7, "transfers": [],
                                "teams": {"team1": VALID}}))
    assert main(["validate", str(scenario_file), str(good)]) == 0
    assert capsys.readouterr().out.startswith("valid: 1 team plan(s), makespan 7")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"scenario": "tiny", "makespan": 7,
                               "teams": {"team1": replaced(VALID, 1, act(1, "w1", "move",
                                                                         to=[3, 2]))}}))
    assert main(["validate", str(scenario_file), str(bad)]) == 1
    assert capsys.readouterr().out.startswith("move-adjacent: team1 step 1 w1")
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    assert main(["validate", str(scenario_file), str(broken)]) == 2
    assert "malformed JSON" in capsys.readouterr().err
    shapeless = tmp_path / "shapeless.json"
    shapeless.write_text(json.dumps({"scenario": "tiny", "makespan": 1,
                                     "teams": {"team1": {"makespan": 1, "actions": [
        {"t": 0, "robot": "w1", "action": "fly"}]}}}))
    assert main(["validate", str(scenario_file), str(shapeless)]) == 2
    assert "unknown action 'fly'" in capsys.readouterr().err


# -- rules that had no bad-input test ---------------------------------------------------------

def test_charge_target_must_be_a_present_worker():
    scenario = tiny_scenario(robots=BATTERY_ROBOTS + [
        {"name": "c2", "type": "charger", "start": [3, 1]}])
    absent = {"makespan": 1, "actions": [act(0, "c1", "charge", target="w9")]}
    assert first(scenario, absent) == "charge-target: team1 step 0 c1: w9 is not in the workspace"
    charger = {"makespan": 1, "actions": [act(0, "c1", "charge", target="c2")]}
    assert first(scenario, charger) == \
        "charge-target: team1 step 0 c1: c2 is a charger, not a worker"


def test_lent_robots_are_exchangeable_workers():
    scenario = tiny_scenario(robots=BATTERY_ROBOTS, toys=[])
    plan = {"makespan": 1, "actions": [act(0, "c1", "lend")]}
    assert first(scenario, plan) == \
        "lend-type: team1 step 0 c1: charger robots are not exchanged"


def test_one_process_per_toy_and_step():
    # the line cell of slot 1 on a one-row grid is the pit stop, which holds both robots
    robots = [{"name": "w1", "type": "wet_worker", "start": [1, 1], "tool": "cut"},
              {"name": "w2", "type": "wet_worker", "start": [1, 1], "tool": "cut"}]
    scenario = tiny_scenario(height=1, robots=robots, toys=[{"id": "t1", "slot": 1}])
    plan = {"makespan": 1, "actions": [act(0, "w1", "process", toy="t1", stage="cut"),
                                       act(0, "w2", "process", toy="t1", stage="cut")]}
    assert first(scenario, plan) == \
        "process-concurrent: team1 step 0 w1: t1 is also processed by w2 at this step"


def with_transfer(**changes):
    plan = global_plan(1)
    plan["transfers"][0].update(changes)
    return plan


@pytest.mark.parametrize("changes, message", [
    ({"type": "charger"}, "transfer-type: team1 step 0: charger robots are not exchanged"),
    ({"count": 2, "robots": ["w1", "w2"]},
     "transfer-count: team1 step 0: 2 wet_worker to team2; allowed 1..1"),
    ({"robots": ["d2"]}, "transfer-robot: team1 step 0 d2: d2 is not a wet_worker of team1"),
    ({"type": "dry_worker"}, "transfer-robot: team1 step 0 w1: w1 is not a dry_worker of team1"),
])
def test_transfer_rules(changes, message):
    violations = validate_plan(two_team_scenario(), with_transfer(**changes))
    assert violations and str(violations[0]) == message


# -- the plan's shape (plan_schema, shared with plan I/O) -------------------------------------

@pytest.mark.parametrize("team_plan, message", [
    ([], "teams.team1: expected an object"),
    ({"makespan": -1, "actions": []},
     "teams.team1.makespan: expected a step count >= 0, found -1"),
    ({"makespan": 1, "actions": [act(0, ["w1"], "move", to=[1, 2])]},
     "teams.team1.actions[0].robot: expected a robot name, found [w1]"),
    ({"makespan": 1, "actions": [act(0, "w1", "move")]},
     "teams.team1.actions[0]: move needs 'to'"),
    ({"makespan": 1, "actions": [act(0, "w1", "move", to=[1])]},
     "teams.team1.actions[0].to: expected a cell [x, y], found [1]"),
    ({"makespan": 1, "actions": [act(0, "w1", "change_tool", tool=["cut"])]},
     "teams.team1.actions[0].tool: expected a name, found [cut]"),
    ({"makespan": 1, "actions": [act(0, "w1", "lend", to=2)]},
     "teams.team1.actions[0].to: expected a name or null, found 2"),
    ({"makespan": 1, "actions": [{"t": True, "robot": "w1", "action": "lend"}]},
     "teams.team1.actions[0].t: expected a step >= 0, found true"),
])
def test_malformed_team_plans_name_the_field(team_plan, message):
    with pytest.raises(PlanFormatError) as err:
        validate_team_plan(tiny_scenario(), "team1", team_plan)
    assert str(err.value) == message
    with pytest.raises(PlanFormatError) as err:           # the same check when plans are read
        team_plan_from_json("team1", team_plan)
    assert str(err.value) == message


@pytest.mark.parametrize("changes, message", [
    ({"count": "1"}, "transfers[0].count: expected a whole number >= 0, found '1'"),
    ({"to": None}, "transfers[0].to: expected a name, found nothing"),
    ({"robots": [1]}, "transfers[0].robots: expected 1 robot names"),
])
def test_malformed_transfers_name_the_field(changes, message):
    with pytest.raises(PlanFormatError) as err:
        validate_plan(two_team_scenario(), with_transfer(**changes))
    assert str(err.value) == message


def test_plan_io_and_validator_agree_on_lend():
    # a team plan's lend names no borrower; both readers accept it with or without "to"
    entry = {"makespan": 2, "actions": [act(1, "w1", "lend")]}
    assert team_plan_from_json("team1", entry).actions == [act(1, "w1", "lend", to=None)]
    assert first(lending_scenario(), entry, [Commitment("lend", "wet_worker", 1, 1)]) is None
