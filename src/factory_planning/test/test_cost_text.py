"""plan_io.cost_text: a plan's cost as the team planner's log, the factory report and the rviz
label show it, saying what is proven and, for a capped cost search, the cap, bound and gap."""
from factory_planning.plan_io import TeamPlan, cost_text, team_plan_to_json


def test_a_proven_cost_says_so():
    assert cost_text({"makespan": 9, "cost": {"actions": 23}, "optimal": True}) == \
        "actions 23 (proven optimal)"


def test_a_capped_cost_gives_the_cap_the_bound_and_the_gap():
    plan = TeamPlan(team="woodshop", makespan=18, cost={"actions": 66}, optimal=False,
                    cost_bound={"actions": 47}, cost_cap_s=60.0)
    assert cost_text(team_plan_to_json(plan)) == \
        "actions 66 (cost search capped at 60 s; bound 47, gap 29 %)"


def test_a_gap_missing_from_an_entry_is_computed_from_the_bound():
    entry = {"cost": {"fuel": 40.0}, "optimal": False, "cost_bound": {"fuel": 30.0},
             "cost_cap_s": 2.5}
    assert cost_text(entry) == "fuel 40 (cost search capped at 2.5 s; bound 30, gap 25 %)"


def test_not_proven_without_a_cap_or_a_bound_is_not_called_proven():
    assert cost_text({"cost": {"early": 12}, "optimal": False}) == \
        "early 12 (cost search stopped early; no bound known)"


def test_a_plan_without_a_secondary_cost_has_no_cost_text():
    assert cost_text({"makespan": 4, "cost": {}, "optimal": True}) == ""
