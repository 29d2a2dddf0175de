// Unit tests of the Executor control loop: no roscore, no sleeps. A scripted ExecutorIo
// (fake_executor_io.h) plays the drivers, localisation, obstacle grids, the mediator and the
// team planner's `replan`; its clock moves only when the executor sleeps, so every run is
// deterministic and ends (the fake shuts the executor down after `limit_s` of fake time).
#include <gtest/gtest.h>

#include <algorithm>

#include "factory_execution/executor.h"
#include "fake_executor_io.h"

using namespace factory_execution;
using factory_execution::testing_io::Behaviour;
using factory_execution::testing_io::FakeExecutorIo;
using factory_execution::testing_io::FakeRobot;

namespace
{
PlanAction mv(int t, const std::string& robot, int x, int y)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = "move";
  a.to = makeCell(x, y);
  return a;
}

PlanAction tool(int t, const std::string& robot, const std::string& name)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = "change_tool";
  a.tool = name;
  return a;
}

PlanAction proc(int t, const std::string& robot, const std::string& toy, const std::string& stage)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = "process";
  a.toy = toy;
  a.stage = stage;
  return a;
}

PlanAction lendAct(int t, const std::string& robot)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = "lend";
  return a;
}

PlanAction chargeAct(int t, const std::string& robot, const std::string& target)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = "charge";
  a.target = target;
  return a;
}

Commitment commit(const std::string& kind, const std::string& type, int count, int step)
{
  Commitment c;
  c.kind = kind;
  c.robot_type = type;
  c.count = count;
  c.step = step;
  return c;
}

// A plan latched under the mediator's assignment `assignment_ns` (Plan.assignment).
PlanData underAssignment(PlanData p, long long assignment_ns)
{
  p.assignment_ns = assignment_ns;
  return p;
}

// The mediator's status as CoordinationStatus carries it.
MediatorStatus status(const char* state, int from_step = 0, std::vector<std::string> teams = {},
                      std::vector<std::string> assigned = {}, long long assignment_ns = 0, std::string detail = "")
{
  MediatorStatus m;
  m.state = state;
  m.from_step = from_step;
  m.teams = std::move(teams);
  m.assigned = std::move(assigned);
  m.assignment_ns = assignment_ns;
  m.detail = detail.empty() ? std::string(state) + " from step " + std::to_string(from_step) : detail;
  return m;
}

PlanData plan(int makespan, const std::vector<PlanAction>& actions, const std::vector<Commitment>& commitments = {},
              const std::map<std::string, std::string>& types = {})
{
  PlanData p;
  p.makespan = makespan;
  p.actions = actions;
  p.commitments = commitments;
  p.robot_types = types;
  return p;
}

ReplanReply answer(const PlanData& p)
{
  ReplanReply r;
  r.ok = true;
  r.plan = p;
  return r;
}

Behaviour fails(const std::string& reason, double after_s = 0.5)
{
  Behaviour b;
  b.kind = Behaviour::FAIL;
  b.reason = reason;
  b.duration_s = after_s;
  return b;
}

Behaviour fails(const std::string& reason, TaskFailure code, double after_s = 0.5)
{
  Behaviour b = fails(reason, after_s);
  b.failure = code;
  return b;
}

Behaviour succeeds(double after_s = 1.0)
{
  Behaviour b;
  b.duration_s = after_s;
  return b;
}

Behaviour hangs()
{
  Behaviour b;
  b.kind = Behaviour::HANG;
  return b;
}

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

bool hasCell(const std::vector<Cell>& cells, int x, int y)
{
  return std::find(cells.begin(), cells.end(), makeCell(x, y)) != cells.end();
}

const RobotSnapshot* inRequest(const ReplanRequest& r, const std::string& robot)
{
  for (const auto& s : r.robots)
    if (s.robot == robot)
      return &s;
  return nullptr;
}

std::vector<std::string> actions(const FakeRobot& r)
{
  std::vector<std::string> out;
  for (const auto& t : r.sent)
    out.push_back(std::to_string(t.step) + ":" + describeTask(t));
  return out;
}

class ExecutorTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ws.cell_size = 0.5;
    ws.width = 5;
    ws.height = 3;
    io.reset(new FakeExecutorIo(ws));
    s.team = "team1";
    s.start_mode = "plan";
    s.settle_s = 0.1;
    s.step_duration_s = 0.5;
  }

  RunOutcome run()
  {
    Executor e(s, *io);
    e.setGeometry(ws);
    RunOutcome out = e.run();
    EXPECT_LT(io->clock(), io->limit_s) << "the run did not end by itself";
    return out;
  }

  // A failed status is one line: the step, what failed and when.
  void expectOneLineFailure(const RunOutcome& out, int step)
  {
    EXPECT_EQ(out.state, "failed");
    EXPECT_EQ(io->last().state, state::FAILED);
    EXPECT_EQ(io->last().step, step);
    EXPECT_EQ(io->last().detail.find('\n'), std::string::npos);
    EXPECT_TRUE(contains(io->last().detail, "s into the run)")) << io->last().detail;
  }

  WorkspaceGeometry ws;
  std::unique_ptr<FakeExecutorIo> io;
  ExecutorSettings s;
};
}  // namespace

// ---------------------------------------------------------------- the plan runs

TEST_F(ExecutorTest, RunsThePlanStepByStepBehindTheBarrier)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->robot("w2").script = { succeeds(3.0) };  // w2's step 0 takes longer than w1's
  bool w2_done_when_w1_step1_sent = false;
  Behaviour second = succeeds();
  second.on_send = [&] { w2_done_when_w1_step1_sent = io->robot("w2").finished; };
  io->robot("w1").script = { succeeds(0.5), second };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(0, "w2", 4, 1), tool(1, "w1", "cut"), proc(2, "w2", "t1", "cut") }));
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done");
  EXPECT_EQ(io->last().state, state::DONE);
  EXPECT_EQ(io->last().step, 3);
  EXPECT_TRUE(contains(io->last().detail, "all 3 step(s) executed in")) << io->last().detail;
  EXPECT_EQ(actions(io->robot("w1")), (std::vector<std::string>{ "0:move to (2,1)", "1:change_tool to cut" }));
  EXPECT_EQ(actions(io->robot("w2")), (std::vector<std::string>{ "0:move to (4,1)", "2:process t1/cut" }));
  EXPECT_TRUE(w2_done_when_w1_step1_sent) << "step 1 started before every task of step 0 ended";
  EXPECT_EQ(io->robot("w1").sent[0].team, "team1");
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, StepsTakeAtLeastTheStepDuration)
{
  s.step_duration_s = 2.0;
  io->addRobot("w1", 1, 1);
  io->robot("w1").usual = succeeds(0.1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  run();
  EXPECT_GE(io->clock(), 6.0);
}

TEST_F(ExecutorTest, RejectsAnInvalidPlan)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), tool(0, "w1", "cut") }));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "step 0: plan rejected: step 0 w1: two actions in one step"))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::PLAN_REJECTED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{}));
  EXPECT_EQ(out.cause.kind, cause::PLAN_REJECTED);
  EXPECT_TRUE(io->robot("w1").sent.empty());
}

TEST_F(ExecutorTest, RejectsAPlanThatBreaksItsOwnCommitments)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1) }, { commit("lend", "wet_worker", 1, 2) }, { { "w1", "wet_worker" } }));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "plan rejected: lend 1 wet_worker at step 2: the plan lends 0 wet_worker"))
      << io->last().detail;
}

// ---------------------------------------------------------------- start

TEST_F(ExecutorTest, MediatorModeStartsOnlyOnDone)
{
  s.start_mode = "mediator";
  io->addRobot("w1", 1, 1);
  io->offerPlan(underAssignment(plan(1, { mv(0, "w1", 2, 1) }), 1));
  io->at(5.0, [&] { io->say(status(mediator::DONE, 0, {}, { "team1" }, 1)); });
  double first_sent = -1;
  Behaviour b = succeeds();
  b.on_send = [&] { first_sent = io->clock(); };
  io->robot("w1").script = { b };
  EXPECT_EQ(run().state, "done");
  EXPECT_GE(first_sent, 5.0 + s.settle_s);
}

// The plan this team starts on is the one of the assignment DONE names (its stamp), not an older
// latched one, however late it comes.
TEST_F(ExecutorTest, MediatorModeStartsOnThePlanOfTheAssignmentDoneNames)
{
  s.start_mode = "mediator";
  s.start_timeout_s = 60.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(underAssignment(plan(1, { mv(0, "w1", 3, 1) }), 1));  // an earlier assignment's
  io->say(status(mediator::DONE, 0, {}, { "team1", "team2" }, 2));
  io->at(20.0, [&] { io->offerPlan(underAssignment(plan(1, { mv(0, "w1", 2, 1) }), 2)); });
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->robot("w1").sent.size(), 1u);
  EXPECT_EQ(io->robot("w1").sent[0].to, makeCell(2, 1));
  EXPECT_GE(io->clock(), 20.0);
}

TEST_F(ExecutorTest, MediatorErrorMeansNotStarted)
{
  s.start_mode = "mediator";
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(1, { mv(0, "w1", 2, 1) }));
  io->say(status(mediator::ERROR, 0, { "team2" }, {}, 0, "error: team2 cannot plan"));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "not started: mediator reports error: team2 cannot plan"));
  EXPECT_EQ(io->last().cause.kind, cause::NOT_STARTED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{}));
  EXPECT_EQ(out.cause.kind, cause::NOT_STARTED);
  EXPECT_TRUE(io->robot("w1").sent.empty());
}

TEST_F(ExecutorTest, TheStartWaitIsBounded)
{
  s.start_timeout_s = 60.0;
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "not started: no plan on `plan` within 60 s (~start_timeout)"))
      << io->last().detail;
  EXPECT_NEAR(io->clock(), 60.0, 0.2);
}

TEST_F(ExecutorTest, AMissingDriverAtTheStartIsReportedAfterServerTimeout)
{
  s.server_timeout_s = 5.0;
  io->addRobot("w1", 1, 1).connected = false;
  io->offerPlan(plan(1, { mv(0, "w1", 2, 1) }));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "w1: action server /w1/execute not available after 5 s (~server_timeout); "
                                          "is its driver running?"))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::SERVER_LOST);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::SERVER_LOST);
}

// ---------------------------------------------------------------- task failures and replans

TEST_F(ExecutorTest, TaskAbortReplansFromTheTrackedState)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->robot("w1").script = { succeeds(0.5), fails("w1: cell (9,9) is outside the workspace", 0.2) };
  io->robot("w2").script = { succeeds(0.5), hangs() };  // cancelled when w1 fails
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), tool(0, "w2", "cut"), mv(1, "w1", 9, 9), mv(1, "w2", 4, 1),
                          proc(2, "w2", "t1", "cut") }));
  io->on_replan = [](const ReplanRequest&) {
    return answer(plan(3, { mv(1, "w1", 1, 1), mv(1, "w2", 4, 1), proc(2, "w2", "t1", "cut") }));
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  const ReplanRequest& r = io->replans[0];
  EXPECT_EQ(r.from_step, 1);
  ASSERT_NE(inRequest(r, "w1"), nullptr);
  EXPECT_EQ(inRequest(r, "w1")->cell, makeCell(2, 1));  // its last good move
  ASSERT_NE(inRequest(r, "w2"), nullptr);
  EXPECT_EQ(inRequest(r, "w2")->cell, makeCell(5, 1));  // its cancelled move did not happen
  EXPECT_EQ(inRequest(r, "w2")->tool, "cut");
  EXPECT_TRUE(hasCell(r.extra_obstacles, 9, 9));   // the failed move's target is blocked
  EXPECT_FALSE(hasCell(r.extra_obstacles, 4, 1));  // a cancelled move blocks nothing
  EXPECT_GE(io->robot("w2").cancels, 1);
  EXPECT_TRUE(io->sawState(state::REPLANNING));
  EXPECT_GE(io->firstDetail("step 1: replanning (1/2) after w1: cell (9,9) is outside the workspace"), 0.0);
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::TASK_FAILED, { "w1" }));
  EXPECT_EQ(io->last().cause.kind, cause::NONE);  // done
  EXPECT_TRUE(
      contains(io->last().detail, "after 1 replan(s); replanned at step 1 (w1: cell (9,9) is outside the workspace)"))
      << io->last().detail;
  EXPECT_EQ(io->last().makespan, 3);
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (9,9)", "1:move to (1,1)" }));
}

TEST_F(ExecutorTest, OnlyMovesThatCouldNotGetThereBlockTheirTarget)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->robot("w1").script = { fails("w1: battery 19.8 V below 20.0 V", TaskFailure::LOW_BATTERY) };
  io->robot("w2").script = { fails("w2: STALLED: no progress", TaskFailure::STALLED, 0.2) };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(0, "w2", 4, 1), mv(1, "w1", 3, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(1, {})); };
  run();
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_TRUE(hasCell(io->replans[0].extra_obstacles, 4, 1));   // w2 could not get there
  EXPECT_FALSE(hasCell(io->replans[0].extra_obstacles, 2, 1));  // w1's battery says nothing about (2,1)
}

TEST_F(ExecutorTest, AReplanMayUseACellOnlyAFailedMoveBlocked)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), fails("w1: STALLED: no progress", TaskFailure::STALLED) };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 2, 2), proc(2, "w1", "t1", "cut") }));
  // (2,2) is a line cell: the planner keeps it free and tries again
  io->on_replan = [](const ReplanRequest&) {
    return answer(plan(3, { mv(1, "w1", 2, 2), proc(2, "w1", "t1", "cut") }));
  };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_TRUE(hasCell(io->replans[0].extra_obstacles, 2, 2));
}

TEST_F(ExecutorTest, ATaskWhoseDriverCannotReachItsRobotIsTriedAgain)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { fails("w1: no odom from the youBot yet", TaskFailure::LINK_LOST, 0.1),
                             fails("w1: no odom from the youBot yet", TaskFailure::LINK_LOST, 0.1), succeeds(1.0) };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
  EXPECT_GE(io->firstDetail("step 0: w1: no odom from the youBot yet; trying its move to (2,1) again every 1 s"), 0.0);
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::ROBOT_UNREACHABLE, { "w1" }));
  EXPECT_LT(io->firstDetail("w1: w1:"), 0.0);
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "0:move to (2,1)", "0:move to (2,1)", "1:move to (3,1)" }));
}

TEST_F(ExecutorTest, ARobotItsDriverNeverReachesLeavesThePlan)
{
  s.reconnect_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->robot("w1").usual = fails("w1: NXT link lost: no reply", TaskFailure::LINK_LOST, 0.1);
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(0, "w2", 5, 2), mv(1, "w1", 3, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(2, { mv(1, "w2", 4, 2) })); };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(inRequest(io->replans[0], "w1"), nullptr);
  EXPECT_TRUE(hasCell(io->replans[0].extra_obstacles, 1, 1));   // where w1 stands
  EXPECT_FALSE(hasCell(io->replans[0].extra_obstacles, 2, 1));  // its target is not blocked
  EXPECT_TRUE(contains(io->last().detail, "w1: NXT link lost: no reply (still after 5 s, ~reconnect_timeout)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::ROBOT_UNREACHABLE, { "w1" }));
}

TEST_F(ExecutorTest, ReplanFailureEndsTheRunWithOneLine)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), fails("STALLED: no progress for 2.0 s") };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    return r;
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "step 1: w1: STALLED: no progress for 2.0 s; replan failed: team1: no plan "
                                          "within 12 steps under the commitments ("))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::REPLAN_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::REPLAN_FAILED);
}

TEST_F(ExecutorTest, NoReplanServiceEndsTheRun)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { fails("w1: blocked") };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "step 0: w1: blocked; replan failed: no replan: service"));
}

TEST_F(ExecutorTest, ReplanningOffFailsAtOnce)
{
  s.max_replans = 0;
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { fails("w1: blocked") };
  io->on_replan = [](const ReplanRequest&) { return answer(plan(1, {})); };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "w1: blocked; replanning is off (~max_replans 0)"));
  // a fault it cannot replan around stays the failure's cause
  EXPECT_EQ(io->last().cause.kind, cause::TASK_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::TASK_FAILED);
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, StepTimeoutCancelsAndReplans)
{
  s.step_timeout_s = 10.0;
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), hangs() };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w1", 2, 2), mv(2, "w1", 3, 2) })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_TRUE(hasCell(io->replans[0].extra_obstacles, 3, 1));
  EXPECT_GE(io->robot("w1").cancels, 1);
  EXPECT_TRUE(contains(io->last().detail, "step barrier: w1 not done within 10 s (~step_timeout)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::STEP_TIMEOUT, { "w1" }));
  EXPECT_LT(io->clock(), 20.0);
}

TEST_F(ExecutorTest, ASecondFailureAfterAReplanIsReplannedWhileReplansAreLeft)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), fails("w1: first"), fails("w1: second") };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  int calls = 0;
  io->on_replan = [&](const ReplanRequest& r) {
    ++calls;
    if (calls == 1)  // around (3,1), which is blocked now
      return answer(plan(r.from_step + 2, { mv(r.from_step, "w1", 2, 2), mv(r.from_step + 1, "w1", 3, 2) }));
    // (2,2) is blocked too now
    EXPECT_TRUE(hasCell(r.extra_obstacles, 3, 1));
    EXPECT_TRUE(hasCell(r.extra_obstacles, 2, 2));
    return answer(plan(r.from_step + 2, { mv(r.from_step, "w1", 1, 2), mv(r.from_step + 1, "w1", 1, 3) }));
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(out.replans, 2);
  EXPECT_TRUE(contains(io->last().detail, "after 2 replan(s); replanned at step 1 (w1: first); replanned at step 1 "
                                          "(w1: second)"))
      << io->last().detail;
}

TEST_F(ExecutorTest, ASecondFailureWithNoReplanLeftFails)
{
  s.max_replans = 1;
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), fails("w1: first"), succeeds(0.5), fails("w1: second") };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(4, { mv(1, "w1", 2, 2), mv(2, "w1", 3, 2) })); };
  const RunOutcome out = run();
  expectOneLineFailure(out, 2);
  EXPECT_TRUE(contains(io->last().detail, "step 2: w1: second; no replan left (~max_replans 1)")) << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::TASK_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::TASK_FAILED);
  EXPECT_EQ(io->replans.size(), 1u);
}

// ---------------------------------------------------------------- replans that break commitments

class CommitmentTest : public ExecutorTest
{
protected:
  void SetUp() override
  {
    ExecutorTest::SetUp();
    io->addRobot("w1", 1, 1);
    io->addRobot("w2", 1, 1);
    io->robot("w1").script = { succeeds(0.5), fails("w1: blocked") };
    types = { { "w1", "wet_worker" }, { "w2", "wet_worker" } };
    commitments = { commit("lend", "wet_worker", 1, 3), commit("borrow", "dry_worker", 1, 4) };
    io->offerPlan(plan(6,
                       { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), lendAct(3, "w2"), mv(4, "borrowed:dry_worker:1", 2, 1) },
                       commitments, types));
  }
  std::map<std::string, std::string> types;
  std::vector<Commitment> commitments;
};

TEST_F(CommitmentTest, AReplanThatDropsALendIsRejected)
{
  io->on_replan = [&](const ReplanRequest&) {
    return answer(plan(6, { mv(1, "w1", 2, 2), mv(4, "borrowed:dry_worker:1", 2, 1) },
                       { commit("borrow", "dry_worker", 1, 4) }, types));
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "replanned plan rejected: it changes the team's commitments: lend 1 "
                                          "wet_worker at step 3 is missing"))
      << io->last().detail;
  EXPECT_TRUE(io->transfers.empty());
}

TEST_F(CommitmentTest, AReplanThatMovesALendIsRejected)
{
  io->on_replan = [&](const ReplanRequest&) {
    return answer(
        plan(6, { mv(1, "w1", 2, 2), lendAct(4, "w2"), mv(4, "borrowed:dry_worker:1", 2, 1) }, commitments, types));
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "replanned plan rejected: it breaks a commitment: step 4 w2: lend without a "
                                          "commitment at that step"))
      << io->last().detail;
}

TEST_F(CommitmentTest, AReplanThatUsesABorrowedRobotBeforeItArrivesIsRejected)
{
  io->on_replan = [&](const ReplanRequest&) {
    return answer(
        plan(6, { mv(1, "w1", 2, 2), lendAct(3, "w2"), mv(2, "borrowed:dry_worker:1", 2, 1) }, commitments, types));
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "step 2 borrowed:dry_worker:1: acts before its arrival at step 4"))
      << io->last().detail;
}

TEST_F(CommitmentTest, AReplanThatKeepsTheCommitmentsIsTaken)
{
  io->at(3.0, [&] {
    Arrival a;
    a.robot = "dw7";
    a.robot_type = "dry_worker";
    a.from_team = "team2";
    a.borrowed_as = "borrowed:dry_worker:1";
    io->addRobot("dw7", 1, 1);
    io->arrive(a);
  });
  io->on_replan = [&](const ReplanRequest&) {
    return answer(
        plan(6, { mv(1, "w1", 2, 2), lendAct(3, "w2"), mv(5, "borrowed:dry_worker:1", 2, 1) }, commitments, types));
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->transfers.size(), 1u);
  EXPECT_EQ(io->transfers[0], std::make_pair(std::string("w2"), 3));
  EXPECT_EQ(actions(io->robot("dw7")), (std::vector<std::string>{ "5:move to (2,1)" }));
}

// ---------------------------------------------------------------- new plans while running

TEST_F(ExecutorTest, ANewPlanFromTheCurrentStepIsTakenAtTheNextBoundary)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1) }));
  io->at(2.0, [&] { io->offerPlan(plan(5, { mv(3, "w1", 3, 2), mv(4, "w1", 3, 3) })); });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(io->last().makespan, 5);
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "3:move to (3,2)", "4:move to (3,3)" }));
  EXPECT_TRUE(contains(io->last().detail, "; new plan taken at step 2")) << io->last().detail;
}

TEST_F(ExecutorTest, ANewPlanWithStepsAlreadyPastIsIgnoredWithAWarning)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->at(1.5, [&] { io->offerPlan(plan(3, { mv(0, "w1", 1, 2), mv(1, "w1", 1, 3), mv(2, "w1", 2, 3) })); });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done");
  EXPECT_TRUE(io->logged(LogLevel::WARN, "arrived while executing step 2; it is ignored: step 0 w1: action before "
                                         "the replan step 2"));
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "2:move to (4,1)" }));
}

// The review's defect: after the first replan every later plan was dropped silently.
TEST_F(ExecutorTest, ANewPlanAfterAReplanIsStillTaken)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { succeeds(0.5), fails("w1: blocked") };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) {
    return answer(
        plan(6, { mv(1, "w1", 2, 2), mv(2, "w1", 3, 2), mv(3, "w1", 4, 2), mv(4, "w1", 5, 2), mv(5, "w1", 5, 3) }));
  };
  // once the replanned plan runs (its echo on `plan` came first), another plan is published
  io->at(4.0, [&] { io->offerPlan(plan(7, { mv(5, "w1", 4, 3), mv(6, "w1", 3, 3) })); });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(io->last().makespan, 7);
  const std::vector<std::string> sent = actions(io->robot("w1"));
  ASSERT_GE(sent.size(), 2u);
  EXPECT_EQ(sent[sent.size() - 2], "5:move to (4,3)");
  EXPECT_EQ(sent.back(), "6:move to (3,3)");
  EXPECT_FALSE(io->logged(LogLevel::WARN, "it is ignored"));  // the echo of the answer is not a new plan
}

// ---------------------------------------------------------------- deviations and lost robots

TEST_F(ExecutorTest, ADeviationReplansFromWhereTheRobotIs)
{
  io->addRobot("w1", 1, 1);
  Behaviour off = succeeds(0.5);
  off.end_dx = 0.3;  // [m]: more than half a 0.5 m cell
  io->robot("w1").script = { off };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w1", 3, 2), tool(2, "w1", "cut") })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);  // not again at the next boundary: it stands where it deviated to
  EXPECT_EQ(inRequest(io->replans[0], "w1")->cell, makeCell(3, 1));
  EXPECT_TRUE(contains(io->last().detail, "deviation: w1 is 0.30 m from the centre of (2,1) (tolerance 0.25 m = 0.5 "
                                          "cell), in (3,1)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::DEVIATION, { "w1" }));
}

TEST_F(ExecutorTest, WithinHalfACellIsNoDeviation)
{
  io->addRobot("w1", 1, 1);
  Behaviour near = succeeds(0.5);
  near.end_dx = 0.2;
  near.end_dy = -0.1;
  io->robot("w1").script = { near };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), tool(1, "w1", "cut") }));
  EXPECT_EQ(run().state, "done");
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, ARobotOnItsParkingSpotInThePitStopIsNoDeviation)
{
  // Robots sharing the pit stop park off its centre, up to its corners: 0.33 m from the centre
  // of a 0.5 m cell is still in it (soak seeds 9 and 15 stopped on this after two replans).
  // The same offset in any other cell is a deviation (ADeviationReplansFromWhereTheRobotIs).
  io->addRobot("w1", 2, 1);
  Behaviour parked = succeeds(0.5);
  parked.end_dx = -0.23;
  parked.end_dy = 0.23;
  io->robot("w1").script = { parked };
  io->offerPlan(plan(3, { mv(0, "w1", 1, 1), tool(1, "w1", "cut"), mv(2, "w1", 2, 1) }));
  io->on_replan = [](const ReplanRequest& r) { return answer(plan(3, { tool(r.from_step, "w1", "cut") })); };
  Executor e(s, *io);
  e.setGeometry(ws);
  e.setPitStop(makeCell(1, 1));
  const RunOutcome out = e.run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, ALatePoseAfterAMoveIsWaitedForNotCalledADeviation)
{
  // The camera's pose comes 1.2 s late (a loaded machine: soak seed 13 had 1-1.9 s): at the
  // boundary the pose at hand still shows the robot on its way, a cell short.
  io->addRobot("w1", 1, 1);
  io->robot("w1").pose_latency_s = 1.2;
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 3, 2) }));
  io->on_replan = [](const ReplanRequest& r) { return answer(plan(3, { mv(r.from_step, "w1", 3, 2) })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty()) << io->last().detail;
  const Cell end = io->robot("w1").sent.back().to;
  EXPECT_EQ(end, makeCell(3, 2));
}

TEST_F(ExecutorTest, AnOperatorsPauseHoldsEveryRobotAtTheNextBoundaryUntilResumed)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 3, 2) }));
  size_t sent_at_pause = 0;
  io->at(0.5, [&] {
    io->paused = true;  // during step 0: the move in flight ends, step 1 waits
    io->pause_reason = "inspect the pit stop";
  });
  io->at(10.0, [&] { sent_at_pause = io->robot("w1").sent.size(); });
  io->at(20.0, [&] { io->paused = false; });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(sent_at_pause, 1u);  // only step 0's move went out before the resume
  EXPECT_EQ(io->robot("w1").sent.size(), 3u);
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::PAUSED, {}));
  EXPECT_GT(io->firstDetail("step 1: paused by the operator (inspect the pit stop)"), 0.0);
  EXPECT_TRUE(io->logged(LogLevel::INFO, "step 1: resumed by the operator after"));
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, AnIdleRobotPushedOffItsCellIsADeviation)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 3, 2), mv(3, "w2", 5, 2) }));
  io->at(1.8, [&] { io->placeOn("w2", makeCell(4, 1)); });
  io->on_replan = [](const ReplanRequest& r) {
    return answer(plan(4, { mv(r.from_step, "w1", 3, 2), mv(3, "w2", 4, 2) }));
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(inRequest(io->replans[0], "w2")->cell, makeCell(4, 1));
  EXPECT_TRUE(contains(io->last().detail, "deviation: w2 is 0.50 m from the centre of (5,1)")) << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::DEVIATION, { "w2" }));
}

TEST_F(ExecutorTest, ARobotNotSeenForPoseTimeoutIsLostAndLeftOut)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->offerPlan(plan(9, { mv(0, "w1", 2, 1), mv(1, "w1", 1, 1), mv(2, "w1", 2, 1), mv(3, "w1", 1, 1), mv(4, "w1", 2, 1),
                          mv(5, "w1", 1, 1), mv(8, "w2", 5, 2) }));
  io->at(1.0, [&] { io->robot("w2").visible = false; });
  io->on_replan = [](const ReplanRequest& r) { return answer(plan(r.from_step + 1, { mv(r.from_step, "w1", 2, 2) })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  const ReplanRequest& r = io->replans[0];
  EXPECT_EQ(inRequest(r, "w2"), nullptr);
  EXPECT_TRUE(hasCell(r.extra_obstacles, 5, 1));  // it is still somewhere there
  EXPECT_TRUE(contains(io->last().detail, "robot lost: w2 not seen for 3.")) << io->last().detail;
  EXPECT_TRUE(contains(io->last().detail, "(~pose_timeout 3 s); last on (5,1)")) << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::ROBOT_LOST, { "w2" }));
}

TEST_F(ExecutorTest, APoseSourceSilentForAWhileIsWaitedForAndNoRobotIsLost)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->offerPlan(plan(6, { mv(0, "w1", 2, 1), mv(1, "w1", 1, 1), mv(2, "w1", 2, 1), mv(3, "w1", 1, 1), mv(4, "w1", 2, 1),
                          mv(5, "w2", 5, 2) }));
  // every pose stops for 6 s (> ~pose_timeout 3 s): ar_localization restarted, not the robots
  io->at(1.2, [&] { io->robot("w1").visible = io->robot("w2").visible = false; });
  io->at(7.2, [&] { io->robot("w1").visible = io->robot("w2").visible = true; });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty()) << "robots called lost while only their pose source was gone";
  EXPECT_TRUE(io->logged(LogLevel::WARN, "the pose source is silent"));
  EXPECT_TRUE(io->logged(LogLevel::INFO, "robot poses back after"));
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::POSE_SOURCE_SILENT, {}));
}

TEST_F(ExecutorTest, APoseSourceThatStaysSilentMeansTheRobotsAreLostAfterReconnectTimeout)
{
  s.reconnect_timeout_s = 10.0;
  s.step_duration_s = 3.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 1, 1), mv(2, "w1", 2, 1), mv(3, "w1", 1, 1) }));
  io->at(1.2, [&] { io->robot("w1").visible = false; });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "failed");
  EXPECT_TRUE(contains(io->last().detail, "robot lost: w1 not seen for 1")) << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::ROBOT_LOST, { "w1" }));
  // no replan service here: the replan of the lost robot fails
  EXPECT_EQ(io->last().cause.kind, cause::REPLAN_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::REPLAN_FAILED);
  EXPECT_GE(io->firstDetail("robot lost"), io->firstDetail("the pose source is silent") + 10.0);
}

TEST_F(ExecutorTest, ARobotThePoseSourceNeverSawIsOnlyUnchecked)
{
  io->addRobot("w1", 1, 1);
  io->robot("w2").has_pose = false;  // e.g. no tag on it
  io->offerPlan(plan(6, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1), mv(4, "w1", 5, 2),
                          mv(5, "w2", 1, 2) }));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
  EXPECT_TRUE(io->logged(LogLevel::WARN, "no pose of w2 yet"));
}

TEST_F(ExecutorTest, PosesAreNotCheckedWhenDeviationChecksAreOff)
{
  s.check_deviation = false;
  io->addRobot("w1", 1, 1);
  Behaviour off = succeeds(0.5);
  off.end_dx = 0.3;
  io->robot("w1").script = { off };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  EXPECT_EQ(run().state, "done");
  EXPECT_TRUE(io->replans.empty());
}

// ---------------------------------------------------------------- borrowed robots

TEST_F(ExecutorTest, ABorrowedRobotIsBoundOnArrivalAndCommandedByItsRealName)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("c1", 2, 2);
  io->at(2.0, [&] {
    io->addRobot("iw1", 1, 1);
    Arrival a;
    a.robot = "iw1";
    a.robot_type = "wet_worker";
    a.from_team = "team2";
    a.borrowed_as = "borrowed:wet_worker:1";
    io->arrive(a);
  });
  io->offerPlan(
      plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), chargeAct(3, "c1", "borrowed:wet_worker:1") },
           { commit("borrow", "wet_worker", 1, 2) }));
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(actions(io->robot("iw1")), (std::vector<std::string>{ "2:move to (1,2)" }));
  ASSERT_EQ(io->robot("c1").sent.size(), 1u);
  EXPECT_EQ(io->robot("c1").sent[0].target, "iw1");
  EXPECT_TRUE(io->logged(LogLevel::INFO, "iw1 arrived from team2, bound as borrowed:wet_worker:1"));
}

TEST_F(ExecutorTest, ABorrowedRobotThatNeverArrivesIsReplannedWithout)
{
  s.arrival_timeout_s = 20.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 3, 1) },
                     { commit("borrow", "wet_worker", 1, 2) }));
  io->on_replan = [](const ReplanRequest&) {
    return answer(
        plan(5, { mv(2, "w1", 3, 1), mv(3, "w1", 3, 2), mv(4, "w1", 2, 2) }, { commit("borrow", "wet_worker", 1, 2) }));
  };
  io->at(23.0, [&] {  // too late: the team goes on without it
    Arrival a;
    a.robot = "iw1";
    a.robot_type = "wet_worker";
    a.borrowed_as = "borrowed:wet_worker:1";
    io->arrive(a);
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_GE(io->firstDetail("waiting for borrowed:wet_worker:1 to arrive"), 0.0);
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::ARRIVAL, { "borrowed:wet_worker:1" }));
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::ARRIVAL_TIMEOUT, { "borrowed:wet_worker:1" }));
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(io->replans[0].from_step, 2);
  EXPECT_EQ(inRequest(io->replans[0], "borrowed:wet_worker:1"), nullptr);
  EXPECT_TRUE(contains(io->last().detail, "borrowed:wet_worker:1 did not arrive within 20 s (~arrival_timeout; no "
                                          "robot_arrived for team team1)"))
      << io->last().detail;
  EXPECT_TRUE(io->logged(LogLevel::WARN, "after it was given up"));
}

TEST_F(ExecutorTest, AnUnexpectedArrivalFailsClearly)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->at(1.0, [&] {
    Arrival a;
    a.robot = "x9";
    a.robot_type = "wet_worker";
    a.borrowed_as = "borrowed:wet_worker:3";
    io->arrive(a);
  });
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "x9 arrived as borrowed:wet_worker:3, which the plan does not use"));
  EXPECT_EQ(io->last().cause.kind, cause::UNEXPECTED_ARRIVAL);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "x9" }));
  EXPECT_EQ(out.cause.kind, cause::UNEXPECTED_ARRIVAL);
}

TEST_F(ExecutorTest, ALendIsPublishedAndTheRobotLeavesTheTeam)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 1, 1);
  io->robot("w1").script = { succeeds(0.5), succeeds(0.5), succeeds(0.5), fails("w1: blocked") };
  const std::vector<Commitment> lend = { commit("lend", "wet_worker", 1, 1) };
  io->offerPlan(
      plan(5, { mv(0, "w1", 2, 1), lendAct(1, "w2"), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1) }, lend));
  io->on_replan = [&](const ReplanRequest&) { return answer(plan(5, { mv(3, "w1", 4, 2) }, lend)); };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->transfers.size(), 1u);
  EXPECT_EQ(io->transfers[0], std::make_pair(std::string("w2"), 1));
  EXPECT_TRUE(io->robot("w2").sent.empty());
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(inRequest(io->replans[0], "w2"), nullptr);
}

// ---------------------------------------------------------------- drivers that die and come back

TEST_F(ExecutorTest, AVanishedServerIsSeenInSecondsAndTheTaskReissuedWhenItIsBack)
{
  io->addRobot("w1", 1, 1);
  double killed_at = -1;
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] {
    killed_at = io->clock() + 0.5;
    io->at(killed_at, [&] { io->killDriver("w1"); });
    io->at(killed_at + 8.0, [&] { io->restartDriver("w1"); });
  };
  io->robot("w1").script = { succeeds(0.5), doomed };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  const double seen = io->firstDetail("w1: action server /w1/execute lost (disconnected for");
  ASSERT_GE(seen, 0.0);
  EXPECT_LE(seen - killed_at, s.server_lost_s + 0.1) << "a dead driver must cost seconds, not the step timeout";
  EXPECT_GE(io->firstDetail("move to (3,1) re-issued after its action server came back"), killed_at + 8.0);
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::SERVER_LOST, { "w1" }));
  EXPECT_TRUE(io->sawCause(state::RUNNING, cause::SERVER_LOST, { "w1" }));
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "1:move to (3,1)", "2:move to (4,1)" }));
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, ADriverRestartedFasterThanTheLostTimeoutStillGetsItsTaskAgain)
{
  io->addRobot("w1", 1, 1);
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] {
    const double t0 = io->clock();
    io->at(t0 + 0.5, [&] { io->killDriver("w1"); });
    io->at(t0 + 1.0, [&] { io->restartDriver("w1"); });  // the new server does not know the goal
  };
  io->robot("w1").script = { doomed };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_GE(io->firstDetail("lost (it no longer knows the goal)"), 0.0);
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "0:move to (2,1)", "1:move to (3,1)" }));
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ExecutorTest, AServerThatStaysAwayIsReplannedWithoutItsRobot)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] { io->at(io->clock() + 0.5, [&] { io->killDriver("w1"); }); };
  io->robot("w1").script = { succeeds(0.5), doomed };
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(1, "w2", 5, 2), mv(2, "w1", 4, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w2", 5, 2), mv(2, "w2", 4, 2) })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(inRequest(io->replans[0], "w1"), nullptr);
  EXPECT_TRUE(hasCell(io->replans[0].extra_obstacles, 2, 1));  // the dead robot stays where it was
  EXPECT_TRUE(contains(io->last().detail, "w1: action server /w1/execute lost during its move to (3,1) and not back "
                                          "within 30 s (~reconnect_timeout)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::SERVER_LOST, { "w1" }));
}

TEST_F(ExecutorTest, AReplanThatStillUsesADeadRobotIsRejected)
{
  s.reconnect_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] { io->killDriver("w1"); };
  io->robot("w1").script = { doomed };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) })); };
  const RunOutcome out = run();
  expectOneLineFailure(out, 0);
  EXPECT_TRUE(contains(io->last().detail, "replanned plan rejected: it uses w1, which left the team's plan"))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::PLAN_REJECTED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::PLAN_REJECTED);
}

TEST_F(ExecutorTest, ARestartedDriverWithTheRobotOffItsPathIsReplanned)
{
  io->addRobot("w1", 1, 1);
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] {
    const double t0 = io->clock();
    io->at(t0 + 0.5, [&] { io->killDriver("w1"); });
    io->at(t0 + 1.0, [&] { io->placeOn("w1", makeCell(1, 2)); });  // it slid away
    io->at(t0 + 6.0, [&] { io->restartDriver("w1"); });
  };
  io->robot("w1").script = { doomed };
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  io->on_replan = [](const ReplanRequest&) { return answer(plan(2, { mv(0, "w1", 2, 2), mv(1, "w1", 3, 1) })); };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(inRequest(io->replans[0], "w1")->cell, makeCell(1, 2));
  EXPECT_TRUE(contains(io->last().detail, "w1: its driver restarted during its move to (2,1) and the robot is on "
                                          "(1,2), off its path (1,1)->(2,1)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::DEVIATION, { "w1" }));
}

TEST_F(ExecutorTest, ASilentServerIsLostToo)
{
  io->addRobot("w1", 1, 1);
  Behaviour doomed = succeeds(3.0);
  doomed.on_send = [&] {
    const double t0 = io->clock();
    io->at(t0 + 0.5, [&] { io->silence("w1"); });
    io->at(t0 + 5.0, [&] { io->restartDriver("w1"); });
  };
  io->robot("w1").script = { doomed };
  io->offerPlan(plan(1, { mv(0, "w1", 2, 1) }));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_GE(io->firstDetail("lost (no status for"), 0.0);
  EXPECT_EQ(io->robot("w1").sent.size(), 2u);
}

TEST_F(ExecutorTest, AServerDownBetweenStepsIsWaitedForBoundedly)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w2", 5, 2) }));
  io->at(1.0, [&] { io->killDriver("w2"); });
  io->at(6.0, [&] { io->restartDriver("w2"); });
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_GE(io->firstDetail("step 2: w2: action server /w2/execute not connected; waiting up to 30 s"), 0.0);
  EXPECT_EQ(actions(io->robot("w2")), (std::vector<std::string>{ "2:move to (5,2)" }));
  EXPECT_TRUE(io->replans.empty());
}

// ---------------------------------------------------------------- obstacles at run time

namespace
{
ObstacleSnapshot perceived(const std::vector<Cell>& cells)
{
  ObstacleSnapshot g;
  g.static_cells = { makeCell(3, 3) };
  g.perceived_cells = std::set<Cell>(cells.begin(), cells.end());
  return g;
}
}  // namespace

class ObstacleTest : public ExecutorTest
{
protected:
  void SetUp() override
  {
    ExecutorTest::SetUp();
    io->addRobot("w1", 1, 1);
    io->robot("w1").usual = succeeds(1.0);
    io->grid(perceived({}));
    io->offerPlan(
        plan(5, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1), mv(4, "w1", 5, 2) }));
  }
};

TEST_F(ObstacleTest, AnObstacleOnTheRemainingPlanStopsTheTeamAtTheNextBoundaryAndReplans)
{
  io->at(0.6, [&] { io->grid(perceived({ makeCell(4, 1) })); });  // during step 0
  io->on_replan = [](const ReplanRequest&) {
    return answer(plan(6, { mv(1, "w1", 3, 2), mv(2, "w1", 4, 2), mv(3, "w1", 5, 2), mv(4, "w1", 5, 1) }));
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  const ReplanRequest& r = io->replans[0];
  EXPECT_EQ(r.from_step, 1);  // the step in flight finished first
  EXPECT_EQ(inRequest(r, "w1")->cell, makeCell(2, 1));
  EXPECT_TRUE(hasCell(r.extra_obstacles, 4, 1));
  EXPECT_EQ(io->robot("w1").cancels, 0);
  EXPECT_TRUE(
      contains(io->last().detail, "replanned at step 1 (obstacle at (4,1) on the plan: w1 enters (4,1) at step 2)"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::OBSTACLE, { "w1" }));
  for (const auto& t : io->robot("w1").sent)
    EXPECT_FALSE(t.action == "move" && t.to == makeCell(4, 1)) << "w1 was sent into the obstacle";
}

TEST_F(ObstacleTest, AnObstacleADiagonalMovePassesIsOnThePlan)
{
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 2), mv(2, "w1", 4, 2) }));
  io->at(0.6, [&] { io->grid(perceived({ makeCell(3, 1) })); });
  io->on_replan = [](const ReplanRequest&) {
    return answer(plan(4, { mv(1, "w1", 2, 2), mv(2, "w1", 3, 2), mv(3, "w1", 4, 2) }));
  };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_TRUE(contains(io->last().detail, "w1's diagonal move (2,1)->(3,2) at step 1 passes (3,1)"))
      << io->last().detail;
}

TEST_F(ExecutorTest, APerceivedObstacleOnALineCellOrThePitStopIsNoObstacleAsForThePlanner)
{
  // The team planner keeps the pit stop and its toys' line cells free whatever perception says
  // (team_host): a replan would come back through them and be refused, so they do not block.
  io->addRobot("w1", 1, 1);
  io->robot("w1").usual = succeeds(1.0);
  io->grid(perceived({}));
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 2), mv(3, "w1", 5, 3) }));
  io->at(0.6, [&] { io->grid(perceived({ makeCell(5, 3), makeCell(1, 1) })); });
  Executor e(s, *io);
  e.setGeometry(ws);
  e.setPitStop(makeCell(1, 1));
  e.setLineCells({ makeCell(5, 3) });
  const RunOutcome out = e.run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
  EXPECT_TRUE(io->logged(LogLevel::WARN, "perceived obstacle at (5,3) ignored: the pit stop and the line cells"));
}

TEST_F(ObstacleTest, AnObstacleAwayFromThePlanOrRemovedCausesNoReplan)
{
  io->at(0.6, [&] { io->grid(perceived({ makeCell(1, 3), makeCell(2, 1) })); });  // away, and behind w1 at step 1
  io->at(2.5, [&] { io->grid(perceived({})); });                                  // removed
  io->on_replan = [](const ReplanRequest&) { return answer(plan(5, {})); };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
  EXPECT_TRUE(io->logged(LogLevel::INFO, "away from the remaining plan: no replan"));
}

TEST_F(ObstacleTest, ACellUnderARobotIsNoObstacleForIt)
{
  io->addRobot("w2", 1, 3);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w2", 2, 3), mv(2, "w2", 1, 3), mv(3, "w1", 3, 1) }));
  io->at(0.6, [&] { io->grid(perceived({ makeCell(1, 3) })); });  // w2 stands there
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty());
}

TEST_F(ObstacleTest, WhenNoPlanKeepsTheCommitmentsTheStatusSaysWhy)
{
  io->at(0.6, [&] { io->grid(perceived({ makeCell(4, 1) })); });
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    return r;
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "step 1: obstacle at (4,1) on the plan: w1 enters (4,1) at step 2; replan "
                                          "failed: team1: no plan within 12 steps under the commitments"))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::REPLAN_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::REPLAN_FAILED);
}

TEST_F(ObstacleTest, AReplannedPlanThatEntersTheObstacleIsRejected)
{
  io->at(0.6, [&] { io->grid(perceived({ makeCell(4, 1) })); });
  io->on_replan = [](const ReplanRequest&) { return answer(plan(4, { mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) })); };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "replanned plan rejected: in it w1 enters (4,1) at step 2, which is blocked "
                                          "or an obstacle"))
      << io->last().detail;
}

TEST_F(ObstacleTest, AReplannedPlanNotFromTheTrackedStateIsRejected)
{
  io->at(0.6, [&] { io->grid(perceived({ makeCell(4, 1) })); });
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w1", 5, 3) })); };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(io->last().detail, "it does not start from the team's state: step 1 w1: first move goes to "
                                          "(5,3), not a neighbour of (2,1) where the robot is"))
      << io->last().detail;
}

TEST_F(ExecutorTest, ABorrowedRobotNoCameraSeesYetIsAtThePitStopWithAFullBatteryInAReplan)
{
  // The transport left it at the pit stop; a camera that has not found its tag yet must not
  // make its cell unknown ("cannot replan: the cell of ... is unknown"), and its battery is
  // the type's capacity (the scenario's), not unknown.
  io->addRobot("w1", 1, 1);
  io->robot("w1").usual = succeeds(1.0);
  io->grid(perceived({}));
  io->at(0.3, [&] {
    io->robot("iw1");  // its driver is up, no pose of it
    Arrival a;
    a.robot = "iw1";
    a.robot_type = "wet_worker";
    a.from_team = "team2";
    a.borrowed_as = "borrowed:wet_worker:1";
    io->arrive(a);
  });
  io->at(1.6, [&] { io->grid(perceived({ makeCell(4, 1) })); });
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1) },
                     { commit("borrow", "wet_worker", 1, 1) }));
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply no;
    no.error = "test: no plan";
    return no;
  };
  Executor e(s, *io);
  e.setGeometry(ws);
  e.setPitStop(makeCell(1, 2));
  e.setBorrowedCapacity("wet_worker", 14);
  e.run();
  ASSERT_EQ(io->replans.size(), 1u) << io->last().detail;
  const RobotSnapshot* borrowed = inRequest(io->replans[0], "borrowed:wet_worker:1");
  ASSERT_NE(borrowed, nullptr) << io->last().detail;
  EXPECT_EQ(borrowed->cell, makeCell(1, 2));
  EXPECT_EQ(borrowed->battery, 14);
  EXPECT_FALSE(contains(io->last().detail, "is unknown")) << io->last().detail;
}

// ---------------------------------------------------------------- restarts (run store)

namespace
{
// A plan with its stamp [ns] (the planner's header stamp).
PlanData stamped(PlanData p, long long stamp_ns)
{
  p.stamp_ns = stamp_ns;
  return p;
}

// The executor's process dies when `robot` is sent its `n`-th task (1-based): the fake shuts it
// down 0.2 s later, in the middle of that step, without anything written after.
void killOnTask(FakeExecutorIo& io, const std::string& robot, size_t n)
{
  FakeRobot& r = io.robot(robot);
  while (r.script.size() < n)
    r.script.push_back(r.usual);
  FakeExecutorIo* fake = &io;
  r.script[n - 1].on_send = [fake] {
    if (fake->limit_s > fake->clock() + 0.2)
      fake->limit_s = fake->clock() + 0.2;
  };
}
}  // namespace

class RestartTest : public ExecutorTest
{
protected:
  void SetUp() override
  {
    ExecutorTest::SetUp();
    s.run_id = "run-1";
  }
  // The first process runs until the kill; the drivers go on while the executor is down (3 s,
  // longer than roslaunch's respawn_delay of 2 s); the latched plan is there for the new one.
  RunOutcome killed(const PlanData& latched_after)
  {
    Executor first(s, *io);
    first.setGeometry(ws);
    const RunOutcome out = first.run();
    EXPECT_EQ(out.state, "stopped") << "the first process was not killed mid-run: " << out.detail;
    io->limit_s = 20000.0;
    io->sleep(3.0);
    io->offerPlan(latched_after);
    return out;
  }
  ExecutorProgress kept() const
  {
    ExecutorProgress p;
    EXPECT_EQ(parseProgress(io->stored, "store", p), "");
    return p;
  }
};

TEST_F(RestartTest, AKilledExecutorResumesAtTheBoundaryOfTheStepInFlight)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 5, 1);
  const PlanData p = stamped(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), proc(1, "w2", "t1", "cut"),
                                       mv(2, "w1", 4, 1), tool(2, "w2", "paint"), mv(3, "w1", 5, 2) }),
                             100);
  io->offerPlan(p);
  killOnTask(*io, "w1", 3);  // during step 2
  killed(p);
  EXPECT_EQ(kept().step, 2);
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(io->last().step, 4);
  // steps 0 and 1 are not run again; step 2's tasks are re-issued (w1's move was finished by its
  // driver while the executor was down: the move to where it stands succeeds again)
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "2:move to (4,1)", "2:move to (4,1)",
                                       "3:move to (5,2)" }));
  EXPECT_EQ(actions(io->robot("w2")),
            (std::vector<std::string>{ "1:process t1/cut", "2:change_tool to paint", "2:change_tool to paint" }));
  EXPECT_TRUE(io->logged(LogLevel::WARN, "restarted: resuming at step 2 of 4 (1 stage(s) done"));
  EXPECT_TRUE(io->logged(LogLevel::INFO, "w1 is already on (4,1), the target of its move of step 2"));
  EXPECT_TRUE(io->replans.empty()) << "no deviation: it stands where its move of step 2 goes";
  EXPECT_TRUE(contains(io->last().detail, "restarted at step 2")) << io->last().detail;
  EXPECT_EQ(kept().done, (std::vector<std::string>{ "t1:cut" }));
  EXPECT_EQ(kept().ended, "done");
}

TEST_F(RestartTest, ALendDoneBeforeTheRestartIsNotSentAgain)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 1, 1);
  const PlanData p = stamped(plan(3, { mv(0, "w1", 2, 1), lendAct(1, "w2"), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) },
                                  { commit("lend", "wet_worker", 1, 1) }),
                             100);
  io->offerPlan(p);
  killOnTask(*io, "w1", 2);  // step 1: w2's transfer_out is out, w1's move runs
  killed(p);
  ASSERT_EQ(io->transfers.size(), 1u);
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->transfers.size(), 1u) << "the lend was published again";
  EXPECT_TRUE(io->logged(LogLevel::INFO, "w2 was lent before the restart"));
}

TEST_F(RestartTest, AStoreFromAnOlderPlanTakesTheLaterLatchedPlanWhenItFits)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100));
  killOnTask(*io, "w1", 2);
  // while it was down, the planner latched a later plan (from step 1, from the tracked state)
  killed(stamped(plan(4, { mv(1, "w1", 3, 1), mv(2, "w1", 3, 2), mv(3, "w1", 4, 2) }), 200));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "1:move to (3,1)", "2:move to (3,2)",
                                       "3:move to (4,2)" }));
  EXPECT_TRUE(io->logged(LogLevel::WARN, "took the later latched plan, makespan 4"));
  EXPECT_EQ(io->last().step, 4);
  EXPECT_EQ(kept().plan.stamp_ns, 200);
}

TEST_F(RestartTest, ALaterPlanThatDoesNotFitTheTrackedStateIsReplannedFromTheStepInFlight)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100));
  killOnTask(*io, "w1", 2);
  killed(stamped(plan(3, { mv(1, "w1", 5, 3), mv(2, "w1", 5, 2) }), 200));  // (2,1) -> (5,3): not a move
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w1", 3, 2), mv(2, "w1", 4, 2) })); };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(io->replans[0].from_step, 1);
  // the old executor's move of step 1 was finished: the replan starts from where w1 is
  ASSERT_NE(inRequest(io->replans[0], "w1"), nullptr);
  EXPECT_EQ(inRequest(io->replans[0], "w1")->cell, makeCell(3, 1));
  EXPECT_TRUE(contains(io->last().detail, "later plan that does not fit the tracked state")) << io->last().detail;
}

TEST_F(RestartTest, ALatchedPlanOlderThanTheOneRunIsNotTaken)
{
  io->addRobot("w1", 1, 1);
  const PlanData older = stamped(plan(3, { mv(0, "w1", 1, 2), mv(1, "w1", 1, 3), mv(2, "w1", 2, 3) }), 50);
  io->offerPlan(stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100));
  killOnTask(*io, "w1", 2);
  killed(older);
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_EQ(actions(io->robot("w1")).back(), "2:move to (4,1)");
  EXPECT_TRUE(io->logged(LogLevel::WARN, "the latched plan is older than the one it ran"));
}

TEST_F(RestartTest, RobotsNotWhereTheStoreHasThemMeanAReplanFromThere)
{
  io->addRobot("w1", 1, 1);
  const PlanData p = stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100);
  io->offerPlan(p);
  killOnTask(*io, "w1", 2);
  killed(p);
  io->placeOn("w1", makeCell(2, 3));  // pushed while nobody watched
  io->on_replan = [](const ReplanRequest&) { return answer(plan(3, { mv(1, "w1", 3, 3), mv(2, "w1", 4, 2) })); };
  EXPECT_EQ(run().state, "done") << io->last().detail;
  ASSERT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(io->replans[0].from_step, 1);
  EXPECT_EQ(inRequest(io->replans[0], "w1")->cell, makeCell(2, 3));
  EXPECT_TRUE(
      contains(io->last().detail, "w1 is on (2,3), the tracked state has (2,1) (its move of step 1 goes to (3,1))"))
      << io->last().detail;
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::RESTART_MISMATCH, { "w1" }));
}

TEST_F(RestartTest, ATruncatedOrDamagedStoreFailsClearlyAndRunsNothing)
{
  for (const std::string damage : { "truncated", "flipped" })
  {
    SetUp();
    io->addRobot("w1", 1, 1);
    const PlanData p = stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100);
    io->offerPlan(p);
    killOnTask(*io, "w1", 2);
    killed(p);
    if (damage == "truncated")
      io->stored = io->stored.substr(0, io->stored.size() / 2);
    else
      io->stored[io->stored.find("step: 1")] = 'x';
    const size_t sent = io->robot("w1").sent.size();
    const std::string damaged = io->stored;
    const RunOutcome out = run();
    EXPECT_EQ(io->stored, damaged) << "the damaged store was overwritten (the operator's evidence)";
    EXPECT_EQ(out.state, "failed") << damage;
    EXPECT_EQ(io->robot("w1").sent.size(), sent) << damage << ": a task was sent";
    EXPECT_TRUE(contains(io->last().detail, "restarted, but the run store /tmp/run_state/r1/team1_executor.yaml: "))
        << io->last().detail;
    EXPECT_TRUE(contains(io->last().detail, damage == "truncated" ? "no checksum line" : "does not match its content"))
        << io->last().detail;
    EXPECT_TRUE(contains(io->last().detail, "a restart from step 0 would run steps and lends again"));
    EXPECT_EQ(io->last().detail.find('\n'), std::string::npos);
  }
}

TEST_F(RestartTest, AnUnreadableStoreFailsClearly)
{
  io->addRobot("w1", 1, 1);
  io->store_error = "/r/team1_executor.yaml: unreadable state (Permission denied); remove it";
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "failed");
  EXPECT_TRUE(io->robot("w1").sent.empty());
  EXPECT_TRUE(contains(io->last().detail, "its run store cannot be read: /r/team1_executor.yaml: unreadable state"))
      << io->last().detail;
  EXPECT_EQ(io->last().cause.kind, cause::RUN_STORE);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{}));
  EXPECT_EQ(out.cause.kind, cause::RUN_STORE);
}

TEST_F(RestartTest, TheProgressOfAnotherRunIsNeverResumed)
{
  io->addRobot("w1", 1, 1);
  const PlanData p = stamped(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }), 100);
  io->offerPlan(p);
  killOnTask(*io, "w1", 2);
  killed(p);
  s.run_id = "run-2";
  io->placeOn("w1", makeCell(1, 1));
  EXPECT_EQ(run().state, "done") << io->last().detail;
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "1:move to (3,1)", "0:move to (2,1)", "1:move to (3,1)",
                                       "2:move to (4,1)" }));
  EXPECT_TRUE(io->logged(LogLevel::WARN, "holds the progress of run 'run-1', team 'team1', not of this one"));
}

TEST_F(RestartTest, ARestartAfterTheEndReportsTheEndAgainAndRunsNothing)
{
  io->addRobot("w1", 1, 1);
  const PlanData p = stamped(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }), 100);
  io->offerPlan(p);
  ASSERT_EQ(run().state, "done");
  const std::string detail = io->last().detail;
  io->offerPlan(p);
  const RunOutcome again = run();
  EXPECT_EQ(again.state, "done");
  EXPECT_EQ(io->last().state, state::DONE);
  EXPECT_EQ(io->last().detail, detail);
  EXPECT_EQ(io->robot("w1").sent.size(), 2u);
}

// A failed run restarted says the same failure again: its cause and robots too (run store).
TEST_F(RestartTest, ARestartAfterAFailureReportsItsCauseAgain)
{
  s.max_replans = 0;
  io->addRobot("w1", 1, 1);
  io->robot("w1").script = { fails("w1: blocked") };
  const PlanData p = stamped(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }), 100);
  io->offerPlan(p);
  ASSERT_EQ(run().state, "failed");
  io->statuses.clear();
  io->offerPlan(p);
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "failed");
  EXPECT_EQ(io->last().state, state::FAILED);
  EXPECT_EQ(io->last().cause.kind, cause::TASK_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "w1" }));
  EXPECT_EQ(out.cause.kind, cause::TASK_FAILED);
  EXPECT_EQ(io->robot("w1").sent.size(), 1u);
}

TEST_F(RestartTest, AStoreThatCannotBeWrittenIsLoggedOnceAndTheRunGoesOn)
{
  io->addRobot("w1", 1, 1);
  io->store_writable = false;
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  EXPECT_EQ(run().state, "done");
  int errors = 0;
  for (const auto& l : io->logs)
    errors += l.first == LogLevel::ERROR && contains(l.second, "cannot write the node's state");
  EXPECT_EQ(errors, 1);
}

TEST_F(RestartTest, ABorrowedRobotThatArrivedWhileTheExecutorWasDownIsBoundFromItsPose)
{
  s.arrival_timeout_s = 20.0;
  io->addRobot("w1", 1, 1);
  const PlanData p =
      stamped(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 4, 1) },
                   { commit("borrow", "wet_worker", 1, 2) }),
              100);
  io->offerPlan(p);
  io->at(0.5, [&] {
    Arrival d;  // the relayed transfer_out: iw3 of team2 comes as borrowed:wet_worker:1
    d.robot = "iw3";
    d.robot_type = "wet_worker";
    d.from_team = "team2";
    d.borrowed_as = "borrowed:wet_worker:1";
    d.step = 1;
    io->depart(d);
  });
  killOnTask(*io, "w1", 2);  // during step 1
  killed(p);
  io->addRobot("iw3", 1, 1);  // it arrived at the pit stop while the executor was down: no event
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->replans.empty()) << "it waited for an arrival that had happened";
  EXPECT_EQ(actions(io->robot("iw3")), (std::vector<std::string>{ "2:move to (1,2)" }));
  EXPECT_TRUE(io->logged(LogLevel::WARN, "iw3 of team2 (released for borrowed:wet_worker:1) stands on (1,1)"));
}

TEST_F(ExecutorTest, ABorrowedRobotThatNeverArrivesIsNamedByTheLendersRelayedTransferOut)
{
  s.arrival_timeout_s = 20.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 3, 1) },
                     { commit("borrow", "wet_worker", 1, 2) }));
  io->at(1.0, [&] {
    Arrival d;  // the mediator relays team2's transfer_out of iw3 to this team
    d.robot = "iw3";
    d.robot_type = "wet_worker";
    d.from_team = "team2";
    d.borrowed_as = "borrowed:wet_worker:1";
    d.step = 1;
    io->depart(d);
  });
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "no plan keeps the commitments";
    return r;
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 2);
  EXPECT_TRUE(contains(io->last().detail, "borrowed:wet_worker:1 (iw3 of team2, released at step 1) did not arrive "
                                          "within 20 s"))
      << io->last().detail;
  EXPECT_TRUE(io->logged(LogLevel::INFO, "iw3 of team2 is on its way as borrowed:wet_worker:1"));
  // the real robot the lender released, not the borrowed name
  EXPECT_TRUE(io->sawCause(state::REPLANNING, cause::ARRIVAL_TIMEOUT, { "iw3" }));
  EXPECT_EQ(io->last().cause.kind, cause::REPLAN_FAILED);
  EXPECT_EQ(io->last().cause.robots, (std::vector<std::string>{ "iw3" }));
  EXPECT_EQ(out.cause.kind, cause::REPLAN_FAILED);
}

// ---------------------------------------------------------------- shutdown

TEST_F(ExecutorTest, ShutdownStopsWithoutAFailure)
{
  io->addRobot("w1", 1, 1);
  io->robot("w1").usual = hangs();
  io->limit_s = 5.0;
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  Executor e(s, *io);
  const RunOutcome out = e.run();
  EXPECT_EQ(out.state, "stopped");
  EXPECT_FALSE(io->sawState(state::FAILED));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// ---------------------------------------------------------------- re-coordination (issue 9, 3)

// A borrowed robot that never arrives and a replan with no plan without it: the team reports to
// the mediator what it cannot keep, holds its robots (`waiting`), and takes the re-coordinated
// plan when the mediator says `recoordinated from step s`; the run completes.
// w1 of team1 waits for a borrowed wet worker at step 2 that never comes (~arrival_timeout 5 s),
// and the planner has no plan without it: the team reports to the mediator and holds.
void aBorrowerThatMustReport(ExecutorSettings& s, FakeExecutorIo& io)
{
  s.arrival_timeout_s = 5.0;
  io.addRobot("w1", 1, 1);
  io.offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 3, 1) },
                    { commit("borrow", "wet_worker", 1, 2) }));
  io.on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    r.planner_answered = true;
    return r;
  };
}

TEST_F(ExecutorTest, ANoPlanReplanIsReportedAndTheTeamHoldsUntilTheRecoordinatedPlan)
{
  s.arrival_timeout_s = 20.0;
  io->addRobot("w1", 1, 1);
  io->addRobot("sw1", 1, 1);  // the robot another team lends after the re-coordination
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 3, 1) },
                     { commit("borrow", "wet_worker", 1, 2) }));
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    r.planner_answered = true;
    return r;
  };
  double reported_at = -1.0;
  io->on_report = [&](const BrokenReport&) {
    reported_at = io->clock();
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->at(reported_at + 30.0, [&] {
      // the planner latches the new plan first, then the mediator says it is done
      io->offerPlan(
          underAssignment(plan(9, { mv(5, "w1", 3, 1), mv(7, "borrowed:wet_worker:1", 1, 2), mv(8, "w1", 4, 1) },
                               { commit("borrow", "wet_worker", 1, 7) }),
                          2));
      io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 2));
    });
    io->at(reported_at + 35.0, [&] {
      Arrival a;
      a.robot = "sw1";
      a.robot_type = "wet_worker";
      a.borrowed_as = "borrowed:wet_worker:1";
      io->arrive(a);
    });
    ReportReply r;
    r.accepted = true;
    return r;
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->reports.size(), 1u);
  const BrokenReport& report = io->reports[0];
  EXPECT_EQ(report.step, 2);
  ASSERT_EQ(report.commitments.size(), 1u);  // the borrow whose robot never came
  EXPECT_EQ(report.commitments[0].kind, "borrow");
  EXPECT_EQ(report.commitments[0].step, 2);
  // nothing private in the reason (the planner's text stays in the team's status)
  EXPECT_EQ(report.reason,
            "borrowed:wet_worker:1 did not arrive (~arrival_timeout) and its replan has no plan without it");
  // held, not failed, for the re-coordination
  EXPECT_FALSE(io->sawState("failed"));
  EXPECT_GE(io->firstDetail("step 2: holding the robots for the mediator's re-coordination (reported: "), 0.0);
  EXPECT_TRUE(io->sawCause(state::WAITING, cause::HOLD, {}));
  EXPECT_GE(io->firstDetail("(~recoordination_timeout)"), 0.0);
  // the new plan (new commitments, the borrowed name of the robot given up reused) ran to its end
  EXPECT_EQ(out.step, 9);
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
  EXPECT_EQ(io->robot("sw1").sent.size(), 1u);
  EXPECT_EQ(io->robot("w1").sent.back().to, makeCell(4, 1));
}

// RECOORDINATED reaches the reporting team before its new plan: it holds on for the plan that
// carries the status's assignment stamp, however late (no timed guess), and takes no other one.
TEST_F(ExecutorTest, AReporterWaitsForThePlanOfTheRecoordinatedAssignment)
{
  aBorrowerThatMustReport(s, *io);
  double reported_at = -1.0;
  io->on_report = [&](const BrokenReport&) {
    reported_at = io->clock();
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->at(reported_at + 10.0, [&] { io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 2)); });
    // a plan of another assignment (not this status's) is not the re-coordinated one
    io->at(reported_at + 15.0, [&] {
      io->offerPlan(underAssignment(plan(7, { mv(5, "w1", 2, 2), mv(6, "w1", 2, 3) }), 1));
    });
    io->at(reported_at + 30.0, [&] {
      io->offerPlan(underAssignment(plan(7, { mv(5, "w1", 3, 1), mv(6, "w1", 4, 1) }), 2));
    });
    ReportReply r;
    r.accepted = true;
    return r;
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(out.step, 7);
  EXPECT_GE(io->clock() - reported_at, 30.0);
  EXPECT_EQ(io->robot("w1").sent.back().to, makeCell(4, 1));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
}

TEST_F(ExecutorTest, AReporterSeesItsRecoordinatedEvenWhenTheNextRecoordinatingFollowsAtOnce)
{
  // Two teams reported at once (rostest recoordination_two): the mediator's RECOORDINATED for
  // this team is followed within milliseconds by RECOORDINATING for the queued team, which
  // replaced it as the latest status; the team must still take its plan, not fail with "the
  // mediator assigned this team no new plan" when the second one ends without it.
  aBorrowerThatMustReport(s, *io);
  io->on_report = [&](const BrokenReport&) {
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->at(io->clock() + 10.0, [&] {
      io->offerPlan(underAssignment(plan(7, { mv(5, "w1", 3, 1), mv(6, "w1", 4, 1) }), 2));
      io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1", "team3" }, 2));
      io->say(status(mediator::RECOORDINATING, 6, { "team2" }, {}, 2));  // in the same instant
    });
    io->at(io->clock() + 20.0, [&] { io->say(status(mediator::RECOORDINATED, 6, { "team2" }, { "team2" }, 3)); });
    ReportReply r;
    r.accepted = true;
    return r;
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(io->robot("w1").sent.back().to, makeCell(4, 1));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
}

// A team the re-coordination does not assign keeps its plan as soon as RECOORDINATED comes.
TEST_F(ExecutorTest, ATeamTheRecoordinationDoesNotAssignKeepsItsPlanAtOnce)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(3, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1) }));
  io->at(0.2, [&] { io->say(status(mediator::RECOORDINATING, 1, { "team2" }, {}, 1)); });
  double released = -1.0;
  io->at(30.0, [&] {
    released = io->clock();
    io->say(status(mediator::RECOORDINATED, 1, { "team2" }, { "team2" }, 2));
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  ASSERT_EQ(io->robot("w1").sent.size(), 3u);
  EXPECT_EQ(io->robot("w1").sent[2].to, makeCell(4, 1));
  EXPECT_TRUE(io->logged(LogLevel::INFO, "re-coordinated from step 1; the team keeps its plan"));
  EXPECT_LT(io->clock() - released, 2.0 + 2 * s.step_duration_s);
}

// No re-coordination in time: failed after ~recoordination_timeout, naming the wait.
TEST_F(ExecutorTest, AHoldForTheMediatorIsBounded)
{
  s.arrival_timeout_s = 5.0;
  s.recoord_timeout_s = 40.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(
      plan(3, { mv(0, "w1", 2, 1), mv(1, "borrowed:wet_worker:1", 1, 2) }, { commit("borrow", "wet_worker", 1, 1) }));
  io->on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    r.planner_answered = true;
    return r;
  };
  double reported_at = -1.0;
  io->on_report = [&](const BrokenReport&) {
    reported_at = io->clock();
    ReportReply r;
    r.accepted = true;
    return r;
  };
  const RunOutcome out = run();
  expectOneLineFailure(out, 1);
  EXPECT_TRUE(contains(out.detail, "no re-coordination within 40 s (~recoordination_timeout")) << out.detail;
  EXPECT_EQ(out.cause.kind, cause::RECOORDINATION_FAILED);
  EXPECT_GE(io->clock() - reported_at, 40.0);
  EXPECT_LT(io->clock() - reported_at, 45.0);
}

// A report the mediator refuses (or no mediator), and a re-coordination that fails: failed with
// the reason; a lost replan call (no planner answer) is not reported at all.
TEST_F(ExecutorTest, ARefusedReportOrAFailedRecoordinationFailsTheTeam)
{
  for (int variant = 0; variant < 3; ++variant)
  {
    SetUp();
    s.arrival_timeout_s = 5.0;
    io->addRobot("w1", 1, 1);
    io->offerPlan(
        plan(3, { mv(0, "w1", 2, 1), mv(1, "borrowed:wet_worker:1", 1, 2) }, { commit("borrow", "wet_worker", 1, 1) }));
    io->on_replan = [variant](const ReplanRequest&) {
      ReplanReply r;
      r.error = variant == 2 ? "no answer from /team1/replan within 180 s (~replan_timeout)" : "team1: no plan";
      r.planner_answered = variant != 2;
      return r;
    };
    io->on_report = [&, variant](const BrokenReport&) {
      ReportReply r;
      if (variant == 0)
      {
        r.error = "a re-coordination is under way; report again when it is done";
        return r;
      }
      io->at(io->clock() + 3.0, [&] {
        io->say(status(mediator::ERROR, 4, { "team1" }, {}, 0,
                       "error: re-coordination from step 4 after team team1 cannot keep … failed: no global plan"));
      });
      r.accepted = true;
      return r;
    };
    const RunOutcome out = run();
    expectOneLineFailure(out, 1);
    // the robot given up is the one the refused report concerns; a lost replan call is the replan's failure
    EXPECT_EQ(out.cause.kind, variant == 2 ? cause::REPLAN_FAILED : cause::RECOORDINATION_FAILED) << variant;
    EXPECT_EQ(io->last().cause.kind, out.cause.kind);
    if (variant == 0)
      EXPECT_TRUE(contains(out.detail, "; not re-coordinated: a re-coordination is under way")) << out.detail;
    else if (variant == 1)
      EXPECT_TRUE(contains(out.detail, "held for the mediator's re-coordination, which failed: error: "
                                       "re-coordination from step 4"))
          << out.detail;
    else
    {
      EXPECT_TRUE(io->reports.empty());
      EXPECT_TRUE(contains(out.detail, "replan failed: no answer from /team1/replan")) << out.detail;
    }
  }
}

// Another team's report: the mediator says `recoordinating from step 2`; this team holds at the
// boundary of step 2 (runs no task of step 2) until `recoordinated from step 2`, then takes its
// new plan (new commitments on purpose) there.
TEST_F(ExecutorTest, EveryTeamHoldsAtTheBoundaryOfSAndTakesItsNewPlan)
{
  io->addRobot("w1", 1, 1);
  io->addRobot("w2", 3, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 2, 2), mv(2, "w1", 3, 2), mv(3, "w2", 4, 1) }));
  io->at(0.2, [&] {
    io->say(status(mediator::RECOORDINATING, 2, { "team2" }, {}, 1,
                   "recoordinating from step 2: team team2 cannot keep borrow 1 wet_worker …"));
  });
  io->at(40.0, [&] {
    io->offerPlan(underAssignment(
        plan(5, { mv(2, "w1", 1, 2), mv(2, "w2", 2, 1), mv(3, "w2", 1, 1), lendAct(4, "w2"), mv(4, "w1", 2, 2) },
             { commit("lend", "wet_worker", 1, 4) }, { { "w1", "wet_worker" }, { "w2", "wet_worker" } }),
        2));
    io->say(status(mediator::RECOORDINATED, 2, { "team2" }, { "team2", "team1" }, 2));
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(out.step, 5);
  // the old plan's step 2 (w1 to (3,2)) was never sent: steps 0, 1 of the old plan, 2, 4 of the new
  ASSERT_EQ(io->robot("w1").sent.size(), 4u);
  EXPECT_EQ(io->robot("w1").sent[2].to, makeCell(1, 2));
  EXPECT_EQ(io->robot("w1").sent[3].to, makeCell(2, 2));
  EXPECT_EQ(io->robot("w2").sent.size(), 2u);  // not its old step-3 move
  EXPECT_GE(io->firstDetail(
                "step 2: holding the robots for the mediator's re-coordination (recoordinating from step 2"),
            0.0);
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 2 at step 2")) << out.detail;
  ASSERT_EQ(io->transfers.size(), 1u);
  EXPECT_EQ(io->transfers[0], std::make_pair(std::string("w2"), 4));
}

// A team already past s (one the mediator left out) cannot hold there: it keeps its plan, warns,
// and refuses a re-coordinated plan that reaches back.
TEST_F(ExecutorTest, ATeamPastTheRecoordinationStepKeepsItsPlan)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(4, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1) }));
  io->at(1.5, [&] { io->say(status(mediator::RECOORDINATING, 1, { "team2" }, {}, 1)); });
  io->at(2.5, [&] {
    io->offerPlan(underAssignment(plan(3, { mv(1, "w1", 1, 2) }), 2));
    io->say(status(mediator::RECOORDINATED, 1, { "team2" }, { "team2", "team1" }, 2));
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(out.step, 4);
  EXPECT_TRUE(io->logged(LogLevel::WARN, "the mediator re-coordinates from step 1, which this team has passed"));
  EXPECT_TRUE(io->logged(LogLevel::WARN, "it is ignored")) << [&] {
    std::string all;
    for (const auto& l : io->logs)
      all += l.second + "\n";
    return all;
  }();
  EXPECT_EQ(io->robot("w1").sent.back().to, makeCell(5, 1));
}

// The re-coordination is done before this team reaches s: its new plan starts from the state the
// old plan reaches at s, so the old plan runs up to s and the new one is taken there.
TEST_F(ExecutorTest, ARecoordinatedPlanThatComesBeforeSIsTakenAtS)
{
  io->addRobot("w1", 1, 1);
  io->offerPlan(
      plan(5, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1), mv(2, "w1", 4, 1), mv(3, "w1", 5, 1), mv(4, "w1", 5, 2) }));
  io->at(0.5, [&] {
    // from (4,1), where the old plan is at 3
    io->offerPlan(underAssignment(plan(5, { mv(3, "w1", 4, 2), mv(4, "w1", 3, 2) }), 2));
    io->say(status(mediator::RECOORDINATED, 3, { "team2" }, { "team2", "team1" }, 2));
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  const auto& sent = io->robot("w1").sent;
  ASSERT_EQ(sent.size(), 5u);
  EXPECT_EQ(sent[1].to, makeCell(3, 1));  // the old plan's steps 1 and 2 still ran
  EXPECT_EQ(sent[2].to, makeCell(4, 1));
  EXPECT_EQ(sent[3].to, makeCell(4, 2));  // the new plan from step 3
  EXPECT_EQ(sent[4].to, makeCell(3, 2));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 3 at step 3")) << out.detail;
}

// A start (a restarted executor) after a re-coordination: the mediator's latched status says
// `recoordinated from step s`, which is a start signal like `done`; `recoordinating` is not.
TEST_F(ExecutorTest, TheStatusAfterARecoordinationIsAStartSignal)
{
  s.start_mode = "mediator";
  s.start_timeout_s = 30.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(plan(2, { mv(0, "w1", 2, 1), mv(1, "w1", 3, 1) }));
  io->say(status(mediator::RECOORDINATING, 4, { "team2" }, {}, 1));
  io->at(10.0, [&] { io->say(status(mediator::RECOORDINATED, 4, { "team2" }, { "team2" }, 2)); });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_GE(io->robot("w1").sent.size(), 1u);
  EXPECT_GE(io->clock(), 10.0);  // not started on `recoordinating`
}

// ---------------------------------------------------------------- a queued report; a restart while holding

namespace
{
// team1's plan: its borrowed wet_worker (arriving at step 2) never comes and its replan has no
// plan without it, so it reports at step 2.
PlanData lostBorrowPlan()
{
  return stamped(plan(4, { mv(0, "w1", 2, 1), mv(2, "borrowed:wet_worker:1", 1, 2), mv(3, "w1", 3, 1) },
                      { commit("borrow", "wet_worker", 1, 2) }),
                 100);
}
// The plan the mediator's re-coordination from step 5 gives team1.
PlanData recoordinatedPlan()
{
  return underAssignment(stamped(plan(7, { mv(5, "w1", 3, 1), mv(6, "w1", 4, 1) }), 200), 3);
}
void noPlanReplans(FakeExecutorIo& io)
{
  io.on_replan = [](const ReplanRequest&) {
    ReplanReply r;
    r.error = "team1: no plan within 12 steps under the commitments";
    r.planner_answered = true;
    return r;
  };
}
}  // namespace

// A report while another team's re-coordination is under way is queued by the mediator: the team
// holds through that one (its `recoordinated` is not this team's) until the mediator's
// `recoordinating from step s: team team1 …` and its `recoordinated from step s`.
TEST_F(ExecutorTest, AQueuedReportHoldsThroughTheOtherRecoordinationUntilItsOwn)
{
  s.arrival_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(lostBorrowPlan());
  noPlanReplans(*io);
  io->say(status(mediator::RECOORDINATING, 3, { "team2" }, {}, 1));
  size_t sent_at_other_end = 0;
  io->on_report = [&](const BrokenReport&) {
    const double now = io->clock();
    io->at(now + 10.0, [&] {
      io->say(status(mediator::RECOORDINATED, 3, { "team2" }, { "team2" }, 2));
      sent_at_other_end = io->robot("w1").sent.size();
    });
    io->at(now + 12.0, [&] { io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 2)); });
    io->at(now + 30.0, [&] {
      io->offerPlan(recoordinatedPlan());
      io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 3));
    });
    ReportReply r;
    r.accepted = true;
    r.queued = true;
    return r;
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(io->reports.size(), 1u);
  EXPECT_TRUE(io->logged(LogLevel::WARN, "queued behind the re-coordination under way"));
  // still held when team2's re-coordination ended: only the move of step 0 was sent
  EXPECT_EQ(sent_at_other_end, 1u);
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
  EXPECT_EQ(io->robot("w1").sent.back().to, makeCell(4, 1));
}

// The executor dies while holding for the re-coordination it reported; the mediator finishes
// while it is down. The restarted one holds again (no second replan, no second report), takes
// the re-coordinated plan latched for it because the mediator's status says `recoordinated`, and
// ends done.
TEST_F(RestartTest, ARestartWhileHoldingHoldsAgainAndTakesTheRecoordinatedPlan)
{
  s.arrival_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(lostBorrowPlan());
  noPlanReplans(*io);
  io->on_report = [&](const BrokenReport&) {
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->limit_s = io->clock() + 4.0;  // killed 4 s into the hold
    ReportReply r;
    r.accepted = true;
    return r;
  };
  killed(recoordinatedPlan());
  const ExecutorProgress held = kept();
  EXPECT_TRUE(held.hold.holding);
  EXPECT_EQ(held.step, 2);
  ASSERT_EQ(held.hold.reported.size(), 1u);
  EXPECT_EQ(held.hold.reported[0].kind, "borrow");
  EXPECT_EQ(held.hold.reported[0].step, 2);
  EXPECT_TRUE(contains(held.hold.why, "did not arrive")) << held.hold.why;
  // done while the executor was down
  io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 3));
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(out.step, 7);
  EXPECT_EQ(io->replans.size(), 1u);  // not replanned again
  EXPECT_EQ(io->reports.size(), 1u);  // not reported again
  EXPECT_TRUE(io->logged(LogLevel::WARN, "restarted: holding again at step 2 for the mediator's re-coordination it "
                                         "had reported to (1 commitment(s) reported)"));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "5:move to (3,1)", "6:move to (4,1)" }));
  EXPECT_FALSE(kept().hold.holding);
}

// Restarted while the re-coordination is still under way: it holds (runs nothing, even with a
// newer latched plan) until the mediator's status says `recoordinated`, then takes the plan.
TEST_F(RestartTest, ARestartDuringTheRecoordinationHoldsUntilTheMediatorIsDone)
{
  s.arrival_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(lostBorrowPlan());
  noPlanReplans(*io);
  io->on_report = [&](const BrokenReport&) {
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->limit_s = io->clock() + 4.0;
    ReportReply r;
    r.accepted = true;
    return r;
  };
  killed(recoordinatedPlan());  // the team's planner latched it before the mediator's status
  size_t sent_before_done = 99;
  const double restart_at = io->clock();
  io->at(restart_at + 20.0, [&] {
    sent_before_done = io->robot("w1").sent.size();
    io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 3));
  });
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(sent_before_done, 1u);  // held: nothing sent after the restart until `recoordinated`
  EXPECT_TRUE(io->logged(LogLevel::WARN, "restarted: holding again at step 2"));
  // the newer latched plan is taken as the re-coordinated one, at the hold's step, not as a
  // later plan on resume
  EXPECT_FALSE(io->logged(LogLevel::WARN, "took the later latched plan"));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
  EXPECT_TRUE(io->sawState("waiting"));
  EXPECT_EQ(io->reports.size(), 1u);
  EXPECT_EQ(out.step, 7);
}

// Restarted after the hold ended (the re-coordinated plan taken): a normal resume at the step in
// flight of the new plan, no hold.
TEST_F(RestartTest, ARestartAfterTheHoldEndedResumesNormally)
{
  s.arrival_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(lostBorrowPlan());
  noPlanReplans(*io);
  io->on_report = [&](const BrokenReport&) {
    io->say(status(mediator::RECOORDINATING, 5, { "team1" }, {}, 1));
    io->at(io->clock() + 10.0, [&] {
      io->offerPlan(recoordinatedPlan());
      io->say(status(mediator::RECOORDINATED, 5, { "team1" }, { "team1" }, 3));
    });
    ReportReply r;
    r.accepted = true;
    return r;
  };
  killOnTask(*io, "w1", 3);  // during step 6 of the re-coordinated plan
  killed(recoordinatedPlan());
  EXPECT_FALSE(kept().hold.holding);
  EXPECT_EQ(kept().step, 6);
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_TRUE(io->logged(LogLevel::WARN, "restarted: resuming at step 6 of 7"));
  EXPECT_FALSE(io->logged(LogLevel::WARN, "holding again"));
  EXPECT_EQ(io->reports.size(), 1u);
  EXPECT_EQ(io->replans.size(), 1u);
  EXPECT_EQ(actions(io->robot("w1")),
            (std::vector<std::string>{ "0:move to (2,1)", "5:move to (3,1)", "6:move to (4,1)", "6:move to (4,1)" }));
}

// A queued report, but the re-coordination under way assigns this team a plan (from the state it
// is held at): it takes that plan and runs it instead of holding on; its queued report stays
// with the mediator.
TEST_F(ExecutorTest, AQueuedTeamGivenAPlanByTheRecoordinationUnderWayRunsIt)
{
  s.arrival_timeout_s = 5.0;
  io->addRobot("w1", 1, 1);
  io->offerPlan(lostBorrowPlan());
  noPlanReplans(*io);
  io->say(status(mediator::RECOORDINATING, 5, { "team2" }, {}, 1));
  io->on_report = [&](const BrokenReport&) {
    io->at(io->clock() + 10.0, [&] {
      io->offerPlan(recoordinatedPlan());
      io->say(status(mediator::RECOORDINATED, 5, { "team2" }, { "team2", "team1" }, 3));
    });
    ReportReply r;
    r.accepted = true;
    r.queued = true;
    return r;
  };
  const RunOutcome out = run();
  EXPECT_EQ(out.state, "done") << io->last().detail;
  EXPECT_EQ(out.step, 7);
  EXPECT_TRUE(io->logged(LogLevel::INFO, "gave this team a plan; it takes it while its queued report waits"));
  EXPECT_TRUE(contains(out.detail, "re-coordinated from step 5 at step 2")) << out.detail;
}
