"""The team planner's service handlers (TeamPlannerHost.handle_*) and their message conversion:
every request is checked before any work, refused with one line, and leaves the host's state
as it was; a plan equal to the published one is not published again."""
from __future__ import annotations

import pytest
import yaml

from factory_planning.plan_io import TeamPlan
from factory_planning.protocol import Commitment, Query
from factory_planning.scenario import load_scenario, parse_scenario_text, team_view
from factory_planning.team_host import ReplanRobot, RequestError, TeamPlannerHost
from scenario_builder import REPO

TINY = REPO / "tests" / "scenarios" / "tiny_two_teams.yaml"


def share(team: str):
    return parse_scenario_text(yaml.safe_dump(team_view(load_scenario(str(TINY)), team)),
                               f"{team} share")


@pytest.fixture(scope="module")
def idle():
    host = TeamPlannerHost(share("idle"))
    yield host
    host.close()


def state(host):
    return (id(host.planner), tuple(host.commitments), host.perceived, host.published)


IW = [ReplanRobot("iw1", (1, 1)), ReplanRobot("iw2", (3, 1))]


@pytest.mark.parametrize("args, match", [
    ((-1, IW, [], []), "from_step -1 is outside 0..14"),
    ((0, IW + [ReplanRobot("bw1", (2, 1))], [], []), "3 robots; the team has 2"),
    ((0, [ReplanRobot("bw1", (2, 1))], [], []), "robot 'bw1' is neither a robot of idle"),
    ((0, [ReplanRobot("borrowed:wet_worker:1", (1, 1))], [], []), "is neither a robot"),
    ((0, [ReplanRobot("iw1", (1, 1)), ReplanRobot("iw1", (2, 1))], [], []), "listed twice"),
    ((0, [ReplanRobot("iw1", (4, 1))], [], []), "cell [4, 1] is not a free cell of the 3x2"),
    ((0, [ReplanRobot("iw1", (1, 1), "cut")], [], []), "tool 'cut' is not none or a stage"),
    ((0, [ReplanRobot("iw1", (1, 1), "none", 5)], [], []), "has no battery model (send -1)"),
    ((0, IW, ["i1:cut"], []), "done 'i1:cut' is not <toy>:<stage> of idle"),
    ((0, IW, ["x9:paint"], []), "done 'x9:paint'"),
    ((0, IW, ["i1:paint", "i1:paint"], []), "2 done stages; the team has 1 toys of 1 stages"),
    ((0, IW, [], [(x, 9) for x in range(7)]), "7 extra obstacles on a 3x2 grid"),
])
def test_bad_replans_are_refused_on_one_line_and_change_nothing(idle, args, match):
    before = state(idle)
    reply = idle.handle_replan(*args)
    assert not reply.ok and not reply.publish
    assert match in reply.error and "\n" not in reply.error
    assert state(idle) == before


@pytest.mark.parametrize("commitments, horizon, optimize, match", [
    ([Commitment("steal", "wet_worker", 1, 2)], None, None, "kind 'steal' is not lend or borrow"),
    ([Commitment("lend", "charger", 1, 2)], None, None, "'charger' is not an exchangeable type"),
    ([Commitment("lend", "wet_worker", 3, 2)], None, None, "commitments lend 3 wet_worker, the "
                                                            "team has 2"),
    ([Commitment("borrow", "wet_worker", 2, 2)], None, None, "above the transfer bound 1"),
    ([Commitment("lend", "wet_worker", 1, 15)], None, None, "at step 15: outside 0..14"),
    ([], 15, None, "horizon 15 is outside 0..14"),
    ([], None, "beauty", "optimize 'beauty' is not makespan, actions"),
    ([Commitment("lend", "wet_worker", 1, 1)] * 65, None, None, "65 commitments (limit 64)"),
])
def test_bad_assignments_are_refused_before_planning(idle, commitments, horizon, optimize, match):
    before = state(idle)
    reply = idle.handle_assign(commitments, horizon=horizon, optimize=optimize)
    assert not reply.ok and match in reply.error and "\n" not in reply.error
    assert state(idle) == before


def test_query_batches_are_bounded_and_checked_as_a_whole(idle):
    answers, error = idle.handle_query([Query("Q1", 14)] * 1025)
    assert answers == [] and "1025 questions in one batch (limit 1024)" in error
    answers, error = idle.handle_query([Query("Q1", 14), Query("Q3", 14, "wet_worker", 9, 1)])
    assert answers == [] and "count 9 exceeds the transfer bound 1" in error
    assert idle.handle_query([Query("Q1", 14), Query("Q1", 2)]) == ([True, False], "")


class StubPlanner:
    """Plans without clingo: always the same plan (what a no-op replan gives)."""
    def __init__(self, *_args):
        self.closed = False

    def check_commitments(self, commitments, horizon, from_step=0):
        pass

    def plan(self, commitments, horizon=None, optimize=None, timeout_s=None):
        return TeamPlan("idle", 1, {"actions": 1},
                        [{"t": 0, "robot": "iw1", "action": "change_tool", "tool": "paint"}])

    def replan(self, from_step, state, commitments, timeout_s=None):
        return self.plan(commitments)

    def close(self):
        self.closed = True


def test_a_plan_equal_to_the_published_one_is_not_published_again():
    host = TeamPlannerHost(share("idle"), make_planner=StubPlanner)
    first = host.handle_assign([])
    assert first.ok and first.publish and first.makespan == 1
    again = host.handle_replan(0, IW, [], [])
    assert again.ok and not again.publish              # the same plan: the latch is left alone
    other = host.handle_assign([Commitment("lend", "wet_worker", 1, 0)])
    assert other.ok and other.publish                  # new commitments: a new plan message


def test_a_failed_replan_with_new_obstacles_keeps_the_old_planner():
    class Failing(StubPlanner):
        def replan(self, *args, **kwargs):
            from factory_planning.team_planner import NoPlanError
            raise NoPlanError("idle: no plan within 14 steps")
    made = []

    def factory(*args):
        made.append(Failing() if made else StubPlanner())
        return made[-1]
    host = TeamPlannerHost(share("idle"), make_planner=factory)
    reply = host.handle_replan(0, IW, [], [(2, 1)])
    assert not reply.ok and "no plan within 14 steps" in reply.error
    assert host.planner is made[0] and not made[0].closed and made[1].closed
    assert host.perceived == frozenset()


def test_an_unexpected_error_is_ok_false_not_a_crash(caplog):
    class Broken(StubPlanner):
        def plan(self, *args, **kwargs):
            raise KeyError("boom")
    host = TeamPlannerHost(share("idle"), make_planner=Broken)
    reply = host.handle_assign([])
    assert not reply.ok and reply.error == ("internal error in assign (KeyError); the planner is "
                                            "unchanged")
    assert "assign failed unexpectedly (KeyError: 'boom')" in caplog.text


def test_a_perceived_grid_larger_than_the_workspace_is_refused(idle):
    with pytest.raises(RequestError, match="7 perceived cells on a 3x2 grid"):
        idle.handle_obstacles([(1, 1)] * 7)


def test_messages_are_checked_on_conversion():
    from factory_msgs.msg import Cell, Commitment as CommitmentMsg, Query as QueryMsg, RobotState
    from factory_msgs.srv import ReplanRequest
    from factory_planning.ros.convert import (MessageError, commitments_from_msgs,
                                              queries_from_msgs, replan_request)
    with pytest.raises(MessageError, match="query kind 9 is not Q1"):
        queries_from_msgs([QueryMsg(kind=9)])
    with pytest.raises(MessageError, match="robot_type 'xxxx"):
        queries_from_msgs([QueryMsg(kind=2, robot_type="x" * 200)])
    with pytest.raises(MessageError, match="1025 questions in one batch"):
        queries_from_msgs([QueryMsg(kind=1)] * 1025)
    with pytest.raises(MessageError, match="commitment kind 'give' is not lend or borrow"):
        commitments_from_msgs([CommitmentMsg(kind="give")])
    with pytest.raises(MessageError, match="battery -7; send -1"):
        replan_request(ReplanRequest(robots=[RobotState(robot="iw1", battery=-7)]))
    step, robots, done, cells = replan_request(ReplanRequest(
        from_step=2, robots=[RobotState(robot="iw1", cell=Cell(1, 2), tool="", battery=-1)],
        done=["i1:paint"], extra_obstacles=[Cell(3, 2)]))
    assert (step, robots, done, cells) == (2, [ReplanRobot("iw1", (1, 2), "none", None)],
                                           ["i1:paint"], [(3, 2)])


class RecordingPlanner:
    """Stands in for TeamPlanner where only the state a replan is given matters."""

    def __init__(self, *_):
        self.states = []

    def replan(self, from_step, state, commitments, timeout_s=None):
        self.states.append(state)
        return TeamPlan(team="team1", makespan=from_step, actions=[], cost={})

    def check_commitments(self, *_):
        pass

    def close(self):
        pass


def test_an_unknown_battery_is_planned_as_full_and_a_wrong_one_refused():
    # the executor sends -1 (None) unless it is given the robot's capacity (docs/execution.md);
    # toy_factory's robots have batteries of 12: this used to refuse every replan there
    toy = load_scenario(str(REPO / "config" / "scenarios" / "toy_factory.yaml"))
    host = TeamPlannerHost(parse_scenario_text(yaml.safe_dump(team_view(toy, "team1")), "t1"),
                           make_planner=RecordingPlanner)
    robots = [ReplanRobot("w1", (1, 2)), ReplanRobot("d1", (2, 1), battery=7),
              ReplanRobot("c1", (5, 1))]
    reply = host.handle_replan(3, robots, [], [])
    assert reply.ok, reply.error
    batteries = {name: rs.battery for name, rs in host.planner.states[-1].robots.items()}
    assert batteries == {"w1": 12, "d1": 7, "c1": None}
    reply = host.handle_replan(3, [ReplanRobot("w1", (1, 2), battery=13)] + robots[1:], [], [])
    assert not reply.ok and "battery 13 is outside 0..12" in reply.error
