// Unit tests of the execution core: no roscore.
#include <gtest/gtest.h>

#include "factory_execution/execution_core.h"
#include "factory_execution/executor_progress.h"

using namespace factory_execution;

namespace
{
PlanAction act(int t, const std::string& robot, const std::string& action, int x = 0, int y = 0)
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = action;
  a.to.x = x;
  a.to.y = y;
  return a;
}
}  // namespace

TEST(BorrowedNames, ParseTypeAndIndex)
{
  EXPECT_TRUE(isBorrowedName("borrowed:wet_worker:1"));
  EXPECT_EQ(borrowedType("borrowed:wet_worker:2"), "wet_worker");
  EXPECT_EQ(borrowedIndex("borrowed:wet_worker:12"), 12);
  EXPECT_FALSE(isBorrowedName("w1"));
  EXPECT_FALSE(isBorrowedName("borrowed:wet_worker:"));
  EXPECT_FALSE(isBorrowedName("borrowed::1"));
  EXPECT_FALSE(isBorrowedName("borrowed:wet_worker:x"));
  EXPECT_EQ(borrowedIndex("w1"), 0);
}

TEST(StepSchedule, GroupsActionsByStepSortedByRobot)
{
  StepSchedule s({ act(1, "w2", "move", 2, 1), act(0, "w1", "move", 1, 2), act(1, "w1", "change_tool") }, 3);
  EXPECT_EQ(s.validate(), "");
  EXPECT_EQ(s.makespan(), 3);
  ASSERT_EQ(s.actionsAt(1).size(), 2u);
  EXPECT_EQ(s.actionsAt(1)[0].robot, "w1");
  EXPECT_EQ(s.actionsAt(1)[1].robot, "w2");
  EXPECT_TRUE(s.actionsAt(2).empty());
  EXPECT_TRUE(s.actionsAt(7).empty());
  EXPECT_EQ(s.robots(), (std::vector<std::string>{ "w1", "w2" }));
  EXPECT_EQ(s.firstStep("w2"), 1);
  EXPECT_EQ(s.firstStep("nobody"), -1);
}

TEST(StepSchedule, RejectsBadPlans)
{
  EXPECT_EQ(StepSchedule({ act(0, "w1", "move"), act(0, "w1", "charge") }, 2).validate(),
            "step 0 w1: two actions in one step; a robot does at most one action per step");
  EXPECT_EQ(StepSchedule({ act(2, "w1", "move") }, 2).validate(), "step 2 w1: move at or after the makespan 2");
  EXPECT_EQ(StepSchedule({ act(0, "w1", "lend"), act(1, "w1", "move") }, 3).validate(),
            "step 1 w1: move after the robot was lent");
  EXPECT_EQ(StepSchedule({ act(-1, "w1", "move") }, 3).validate(), "step -1 w1: negative step");
}

TEST(StepSchedule, BorrowedRobotsInOrderOfFirstUse)
{
  StepSchedule s({ act(3, "borrowed:wet_worker:2", "move"), act(2, "borrowed:wet_worker:1", "move"),
                   act(1, "w1", "move") },
                 5);
  EXPECT_EQ(s.borrowedRobots(), (std::vector<std::string>{ "borrowed:wet_worker:1", "borrowed:wet_worker:2" }));
}

TEST(BindingTable, BindsByBorrowedAsOrArrivalOrder)
{
  const std::vector<std::string> expected = { "borrowed:wet_worker:1", "borrowed:wet_worker:2", "borrowed:dry:1" };
  BindingTable b;
  std::string err;
  EXPECT_EQ(b.bind(expected, "borrowed:wet_worker:2", "wet_worker", "iw1", err), "borrowed:wet_worker:2");
  EXPECT_EQ(err, "");
  // No borrowed_as: the lowest unbound k of the type.
  EXPECT_EQ(b.bind(expected, "", "wet_worker", "iw2", err), "borrowed:wet_worker:1");
  EXPECT_EQ(b.bind(expected, "", "dry", "d7", err), "borrowed:dry:1");
  EXPECT_EQ(b.resolve("borrowed:wet_worker:1"), "iw2");
  EXPECT_EQ(b.resolve("w1"), "w1");
  // The same arrival twice is harmless.
  EXPECT_EQ(b.bind(expected, "borrowed:wet_worker:2", "wet_worker", "iw1", err), "borrowed:wet_worker:2");
}

TEST(BindingTable, ReportsUnexpectedArrivals)
{
  const std::vector<std::string> expected = { "borrowed:wet_worker:1" };
  BindingTable b;
  std::string err;
  EXPECT_EQ(b.bind(expected, "borrowed:wet_worker:3", "wet_worker", "x", err), "");
  EXPECT_EQ(err, "x arrived as borrowed:wet_worker:3, which the plan does not use");
  EXPECT_EQ(b.bind(expected, "", "dry", "y", err), "");
  EXPECT_EQ(err, "y (dry) arrived, but no borrowed robot of that type is waiting to be bound");
  EXPECT_EQ(b.bind(expected, "", "wet_worker", "z", err), "borrowed:wet_worker:1");
  EXPECT_EQ(b.bind(expected, "borrowed:wet_worker:1", "wet_worker", "q", err), "");
  EXPECT_EQ(err, "q arrived as borrowed:wet_worker:1, already bound to z");
}

TEST(StepBarrier, CompletesWhenAllFinishAndKeepsFirstFailure)
{
  StepBarrier b;
  b.start(4, { "w1", "w2", "c1" });
  EXPECT_FALSE(b.complete());
  EXPECT_TRUE(b.finish("w1", true, "arrived"));
  EXPECT_FALSE(b.finish("w1", true, "again"));
  EXPECT_FALSE(b.finish("ghost", true, ""));
  EXPECT_TRUE(b.finish("w2", false, "STALLED: no progress"));
  EXPECT_TRUE(b.finish("c1", false, "TIMEOUT"));
  EXPECT_TRUE(b.complete());
  EXPECT_TRUE(b.failed());
  EXPECT_EQ(b.failure(), "w2: STALLED: no progress");
  EXPECT_EQ(b.step(), 4);
  b.start(5, { "w3" });
  EXPECT_TRUE(b.finish("w3", false, "w3: cell (9,9) is outside the workspace"));
  EXPECT_EQ(b.failure(), "w3: cell (9,9) is outside the workspace");
  b.start(5, {});
  EXPECT_TRUE(b.complete());
  EXPECT_FALSE(b.failed());
}

namespace
{
PlanAction with(PlanAction a, const std::string& tool, const std::string& toy = "", const std::string& stage = "",
                const std::string& target = "")
{
  a.tool = tool;
  a.toy = toy;
  a.stage = stage;
  a.target = target;
  return a;
}

const RobotSnapshot* find(const std::vector<RobotSnapshot>& v, const std::string& robot)
{
  for (const auto& s : v)
    if (s.robot == robot)
      return &s;
  return nullptr;
}
}  // namespace

TEST(StateTracker, CellsToolsAndStagesFromExecutedActions)
{
  StateTracker st;
  st.addRobot("w1");
  st.addRobot("w2");
  st.setCell("w2", makeCell(1, 1));
  std::vector<RobotSnapshot> r = st.robots();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_FALSE(find(r, "w1")->cell_known);
  EXPECT_TRUE(find(r, "w2")->cell_known);
  EXPECT_EQ(find(r, "w1")->tool, "none");
  EXPECT_EQ(find(r, "w1")->battery, -1);

  st.apply({ act(0, "w1", "move", 2, 1), with(act(0, "w2", "change_tool"), "cut") });
  st.apply({ act(1, "w1", "move", 3, 1), act(1, "w2", "move", 2, 3) });
  st.apply(with(act(2, "w2", "process"), "", "t1", "cut"));
  st.apply(with(act(3, "w2", "process"), "", "t1", "cut"));  // counted once
  r = st.robots();
  EXPECT_TRUE(find(r, "w1")->cell_known);
  EXPECT_EQ(find(r, "w1")->cell.x, 3);
  EXPECT_EQ(find(r, "w1")->cell.y, 1);
  EXPECT_EQ(find(r, "w2")->cell.x, 2);
  EXPECT_EQ(find(r, "w2")->cell.y, 3);
  EXPECT_EQ(find(r, "w2")->tool, "cut");
  ASSERT_EQ(st.done().size(), 1u);
  EXPECT_EQ(st.done()[0], "t1:cut");
  // putting the tool away
  st.apply(with(act(4, "w2", "change_tool"), ""));
  EXPECT_EQ(find(st.robots(), "w2")->tool, "none");
}

TEST(StateTracker, BatteryCountsDownAndChargeFills)
{
  StateTracker st;
  st.setCapacity("w1", 5);
  st.addRobot("c1");
  st.apply(act(0, "w1", "move", 2, 1));
  st.apply(with(act(1, "w1", "change_tool"), "cut"));
  st.apply(with(act(2, "w1", "process"), "", "t1", "cut"));
  EXPECT_EQ(find(st.robots(), "w1")->battery, 2);
  st.apply(act(3, "w1", "move", 3, 1));
  st.apply(act(4, "w1", "move", 2, 1));
  st.apply(act(5, "w1", "move", 3, 1));  // cannot go below 0
  EXPECT_EQ(find(st.robots(), "w1")->battery, 0);
  st.apply(with(act(6, "c1", "charge"), "", "", "", "w1"));
  EXPECT_EQ(find(st.robots(), "w1")->battery, 5);
  EXPECT_EQ(find(st.robots(), "c1")->battery, -1);  // no capacity known
}

TEST(StateTracker, LentRobotsLeaveBorrowedJoin)
{
  StateTracker st;
  st.addRobot("w1");
  st.addRobot("w2");
  st.apply(act(2, "w2", "lend"));
  EXPECT_FALSE(st.present("w2"));
  st.addRobot("borrowed:wet_worker:1");
  const std::vector<RobotSnapshot> r = st.robots();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].robot, "borrowed:wet_worker:1");
  EXPECT_EQ(r[0].tool, "none");
  EXPECT_EQ(r[1].robot, "w1");
}

TEST(StepFailure, FailedMovesBecomeBlockedCells)
{
  const std::vector<PlanAction> step = { act(3, "w1", "move", 4, 2), act(3, "w2", "move", 1, 1),
                                         with(act(3, "w3", "change_tool"), "cut"), act(3, "w4", "lend") };
  const StepFailure f = classifyFailedStep(3, step, { "w2" }, { "w1", "w3" });
  EXPECT_EQ(f.step, 3);
  ASSERT_EQ(f.succeeded.size(), 2u);
  EXPECT_EQ(f.succeeded[0].robot, "w2");
  EXPECT_EQ(f.succeeded[1].robot, "w4");
  ASSERT_EQ(f.blocked.size(), 1u);
  EXPECT_EQ(f.blocked[0].x, 4);
  EXPECT_EQ(f.blocked[0].y, 2);
}

TEST(StateTracker, RemovedRobotsAreNoLongerReported)
{
  StateTracker st;
  st.addRobot("w1");
  st.setCell("w1", makeCell(2, 2));
  st.addRobot("w2");
  st.remove("w1");
  EXPECT_FALSE(st.present("w1"));
  ASSERT_EQ(st.robots().size(), 1u);
  EXPECT_EQ(st.robots()[0].robot, "w2");
  EXPECT_TRUE(st.cells().empty());  // w2's cell is unknown, w1 is gone
}

TEST(StepFailure, CancelledMovesBlockNothing)
{
  const StepFailure f = classifyFailedStep(1, { act(1, "w1", "move", 4, 2), act(1, "w2", "move", 1, 2) }, {}, { "w1" });
  ASSERT_EQ(f.blocked.size(), 1u);
  EXPECT_EQ(f.blocked[0], makeCell(4, 2));
}

TEST(Replan, NewPlanMustStartAtTheReplanStep)
{
  EXPECT_EQ(validateReplan(StepSchedule({ act(2, "w1", "move", 2, 1), act(3, "w1", "move", 3, 1) }, 4), 2), "");
  const std::string early = validateReplan(StepSchedule({ act(1, "w1", "move", 2, 1) }, 4), 2);
  EXPECT_NE(early.find("before the replan step 2"), std::string::npos) << early;
  EXPECT_NE(validateReplan(StepSchedule({ act(5, "w1", "move", 2, 1) }, 4), 2), "");
  EXPECT_NE(validateReplan(StepSchedule({}, 1), 2), "");
}

namespace
{
Commitment commit(const std::string& kind, const std::string& type, int count, int step)
{
  Commitment c;
  c.kind = kind;
  c.robot_type = type;
  c.count = count;
  c.step = step;
  return c;
}
}  // namespace

TEST(Commitments, LendsMustHappenExactlyAtTheirStep)
{
  const std::vector<Commitment> lend = { commit("lend", "wet_worker", 1, 3) };
  const std::map<std::string, std::string> types = { { "w1", "wet_worker" }, { "c1", "charger" } };
  EXPECT_EQ(checkCommitments(StepSchedule({ act(3, "w1", "lend") }, 5), lend, types, {}, 0), "");
  EXPECT_EQ(checkCommitments(StepSchedule({ act(4, "w1", "lend") }, 5), lend, types, {}, 0),
            "step 4 w1: lend without a commitment at that step");
  EXPECT_EQ(checkCommitments(StepSchedule({ act(1, "w1", "move", 2, 2) }, 5), lend, types, {}, 0),
            "lend 1 wet_worker at step 3: the plan lends 0 wet_worker robot(s) at step 3, committed 1");
  EXPECT_EQ(checkCommitments(StepSchedule({ act(3, "c1", "lend") }, 5), lend, types, {}, 0),
            "step 3 c1: lends a robot of type charger, not a committed type");
  // without types only the count is checked
  EXPECT_EQ(checkCommitments(StepSchedule({ act(3, "c1", "lend") }, 5), lend, {}, {}, 0), "");
  // a lend before the replan step is history
  EXPECT_EQ(checkCommitments(StepSchedule({ act(4, "w1", "move", 1, 1) }, 5), lend, types, {}, 4), "");
}

TEST(Commitments, BorrowedRobotsActOnlyAfterTheirArrival)
{
  const std::vector<Commitment> borrow = { commit("borrow", "wet_worker", 1, 2), commit("borrow", "wet_worker", 1, 5) };
  EXPECT_EQ(checkCommitments(StepSchedule({ act(2, "borrowed:wet_worker:1", "move", 1, 2),
                                            act(5, "borrowed:wet_worker:2", "move", 1, 2) },
                                          6),
                             borrow, {}, {}, 0),
            "");
  EXPECT_EQ(checkCommitments(StepSchedule({ act(4, "borrowed:wet_worker:2", "move", 1, 2) }, 6), borrow, {}, {}, 0),
            "step 4 borrowed:wet_worker:2: acts before its arrival at step 5 (borrow wet_worker at step 5)");
  EXPECT_EQ(checkCommitments(StepSchedule({ act(5, "borrowed:wet_worker:3", "move", 1, 2) }, 6), borrow, {}, {}, 0),
            "step 5 borrowed:wet_worker:3: no borrow commitment brings this robot (2 wet_worker committed)");
  // an arrived robot is not checked again
  EXPECT_EQ(checkCommitments(StepSchedule({ act(1, "borrowed:wet_worker:1", "move", 1, 2) }, 6), borrow, {},
                             { "borrowed:wet_worker:1" }, 1),
            "");
}

TEST(Commitments, CompareNamesWhatIsMissingAndNew)
{
  EXPECT_EQ(compareCommitments({ commit("lend", "x", 1, 3), commit("borrow", "y", 1, 5) },
                               { commit("borrow", "y", 1, 5), commit("lend", "x", 1, 3) }),
            "");
  EXPECT_EQ(compareCommitments({ commit("lend", "x", 1, 3) }, { commit("lend", "x", 1, 4) }),
            "lend 1 x at step 3 is missing; lend 1 x at step 4 is new");
}

TEST(PlanCells, EnteredAndPassedCellsOfTheRemainingPlan)
{
  const StepSchedule s({ act(0, "w1", "move", 2, 1), act(1, "w1", "move", 3, 2), act(2, "w1", "move", 4, 2),
                         act(1, "w2", "move", 1, 3) },
                       3);
  const std::map<std::string, Cell> at = { { "w1", makeCell(1, 1) }, { "w2", makeCell(1, 2) } };
  PlanHit h = findOnPlan(s, 0, at, { makeCell(4, 2) });
  ASSERT_TRUE(h.found);
  EXPECT_EQ(h.describe(), "w1 enters (4,2) at step 2");
  h = findOnPlan(s, 0, at, { makeCell(3, 1) });  // corner of (2,1)->(3,2)
  ASSERT_TRUE(h.found);
  EXPECT_EQ(h.describe(), "w1's diagonal move (2,1)->(3,2) at step 1 passes (3,1)");
  EXPECT_FALSE(findOnPlan(s, 0, at, { makeCell(3, 1) }, false).found);                     // entered cells only
  EXPECT_FALSE(findOnPlan(s, 2, { { "w1", makeCell(3, 2) } }, { makeCell(2, 1) }).found);  // already past
  EXPECT_FALSE(findOnPlan(s, 0, at, { makeCell(5, 3) }).found);                            // away
  // w1 stands on (2,1) at step 1: not an obstacle for w1
  EXPECT_FALSE(findOnPlan(s, 1, { { "w1", makeCell(2, 1) } }, { makeCell(2, 1) }).found);
}

TEST(PlanCells, FirstMovesMustStartFromTheTrackedCells)
{
  const StepSchedule s({ act(2, "w1", "move", 3, 2), act(3, "w1", "move", 5, 3) }, 4);
  EXPECT_EQ(checkAgainstState(s, 2, { { "w1", makeCell(2, 1) } }), "");
  EXPECT_EQ(checkAgainstState(s, 2, { { "w1", makeCell(5, 1) } }),
            "step 2 w1: first move goes to (3,2), not a neighbour of (5,1) where the robot is");
}

TEST(Plans, SameContentIsTheSamePlan)
{
  PlanData a;
  a.makespan = 3;
  a.actions = { act(0, "w1", "move", 2, 1) };
  a.commitments = { commit("lend", "x", 1, 2) };
  PlanData b = a;
  EXPECT_TRUE(samePlan(a, b));
  b.actions[0].to = makeCell(2, 2);
  EXPECT_FALSE(samePlan(a, b));
  b = a;
  b.commitments.clear();
  EXPECT_FALSE(samePlan(a, b));
}

// ---------------------------------------------------------------- the executor's progress (run store)

namespace
{
ExecutorProgress sampleProgress()
{
  ExecutorProgress p;
  p.run_id = "e3b0c442-run";
  p.team = "team1";
  p.plan.stamp_ns = 1765790000123456789LL;
  p.plan.assignment_ns = 1765789990000000000LL;
  p.plan.makespan = 6;
  PlanAction lend = act(2, "w2", "lend");
  lend.team = "team2";
  PlanAction proc = act(3, "borrowed:wet_worker:1", "process");
  proc.toy = "t1";
  proc.stage = "cut: \"quoted\"";
  p.plan.actions = { act(0, "w1", "move", 2, 1), lend, proc };
  p.plan.commitments = { { "lend", "wet_worker", 1, 2 } };
  p.plan.robot_types = { { "w1", "dry_worker" }, { "w2", "wet_worker" } };
  p.step = 3;
  p.steps_done = 3;
  p.replans = 1;
  p.commitments = p.plan.commitments;
  p.robot_types = p.plan.robot_types;
  StateTracker::Entry e;
  e.cell = makeCell(2, 1);
  e.cell_known = true;
  e.tool = "cut";
  e.used = 4;
  e.capacity = 20;
  e.added = true;
  p.robots["w1"] = e;
  e.lent = true;
  p.robots["w2"] = e;
  p.done = { "t1:cut" };
  p.bindings = { { "borrowed:wet_worker:1", "iw3" } };
  p.lends = { { "w2", 2 } };
  p.on_the_way["borrowed:wet_worker:1"] = OnTheWay{ "iw3", "team2", 2 };
  p.given_up = { "borrowed:dry_worker:1" };
  p.dropped = { { "w5", "robot lost: w5 not seen for 3.2 s" } };
  p.blocked = { makeCell(4, 2) };
  p.dropped_cells = { makeCell(5, 1) };
  p.history = "; replanned at step 1 (w1: blocked)";
  return p;
}
}  // namespace

TEST(ExecutorProgress, RoundTripsEveryField)
{
  const ExecutorProgress p = sampleProgress();
  const std::string text = formatProgress(p);
  ExecutorProgress back;
  ASSERT_EQ(parseProgress(text, "store", back), "");
  EXPECT_EQ(formatProgress(back), text);
  EXPECT_EQ(back.plan.stamp_ns, p.plan.stamp_ns);
  EXPECT_EQ(back.plan.assignment_ns, p.plan.assignment_ns);
  EXPECT_TRUE(samePlan(back.plan, p.plan));
  EXPECT_EQ(back.plan.actions[2].stage, "cut: \"quoted\"");
  EXPECT_EQ(back.robots.at("w2").lent, true);
  EXPECT_EQ(back.robots.at("w1").used, 4);
  EXPECT_EQ(back.bindings, p.bindings);
  EXPECT_EQ(back.lends, p.lends);
  EXPECT_EQ(back.on_the_way.at("borrowed:wet_worker:1").robot, "iw3");
  EXPECT_EQ(back.dropped, p.dropped);
  EXPECT_EQ(back.blocked, p.blocked);
  EXPECT_EQ(back.history, p.history);
  EXPECT_FALSE(back.hold.holding);  // no `hold:` written while not holding
  EXPECT_EQ(text.find("hold:"), std::string::npos);
}

// A team holding for the re-coordination it reported: the hold round-trips, and a hold of the
// wrong shape is refused by its field.
TEST(ExecutorProgress, TheHoldRoundTrips)
{
  ExecutorProgress p = sampleProgress();
  p.hold.holding = true;
  p.hold.why = "borrowed:wet_worker:1 did not arrive; replan failed: \"no plan\"";
  p.hold.reported = { Commitment{ "borrow", "wet_worker", 1, 2 } };
  p.hold.queued = true;
  p.hold.mediator_status_ns = 1700000000123456789LL;
  const std::string text = formatProgress(p);
  ExecutorProgress back;
  ASSERT_EQ(parseProgress(text, "store", back), "");
  EXPECT_EQ(formatProgress(back), text);
  EXPECT_TRUE(back.hold.holding);
  EXPECT_EQ(back.hold.why, p.hold.why);
  ASSERT_EQ(back.hold.reported.size(), 1u);
  EXPECT_EQ(back.hold.reported[0].step, 2);
  EXPECT_TRUE(back.hold.queued);
  EXPECT_EQ(back.hold.mediator_status_ns, p.hold.mediator_status_ns);
}

// A store of an earlier release (version 1: the hold kept the status sentence; 2: no end cause)
// is refused with one line naming the versions.
TEST(ExecutorProgress, AStoreOfTheFormerVersionIsRefused)
{
  for (int version : { 1, 2 })
  {
    ExecutorProgress p = sampleProgress();
    p.version = version;
    ExecutorProgress back;
    const std::string error = parseProgress(formatProgress(p), "store", back);
    EXPECT_EQ(error, "store: version " + std::to_string(version) + " is not 3 (written by another release)");
  }
}

TEST(ExecutorProgress, EveryTruncationIsRefusedWithOneLine)
{
  const std::string text = formatProgress(sampleProgress());
  for (size_t n = 0; n + 1 < text.size(); ++n)
  {
    ExecutorProgress out;
    const std::string error = parseProgress(text.substr(0, n), "f.yaml", out);
    ASSERT_FALSE(error.empty()) << "cut at " << n << " of " << text.size() << " was accepted";
    ASSERT_EQ(error.rfind("f.yaml: ", 0), 0u) << error;
    ASSERT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(ExecutorProgress, ADamagedOrForeignFileIsRefusedByName)
{
  std::string text = formatProgress(sampleProgress());
  ExecutorProgress out;
  std::string damaged = text;
  damaged[damaged.find("step: 3")] = 'x';
  EXPECT_NE(parseProgress(damaged, "f.yaml", out).find("does not match its content"), std::string::npos);
  EXPECT_NE(parseProgress("{}", "f.yaml", out).find("no checksum line"), std::string::npos);
  // A whole file with a valid checksum but a wrong field is refused naming the field.
  ExecutorProgress bad = sampleProgress();
  bad.ended = "exploded";
  EXPECT_NE(parseProgress(formatProgress(bad), "f.yaml", out).find("ended 'exploded' is not one of done, failed"),
            std::string::npos);
}

TEST(TransferNotes, RoundTripAndRefuseACutFile)
{
  TransferNote out_note;
  out_note.robot = "iw3";
  out_note.robot_type = "wet_worker";
  out_note.from_team = "team2";
  out_note.borrowed_as = "borrowed:wet_worker:1";
  out_note.step = 4;
  TransferNote arrived = out_note;
  arrived.arrived = true;
  arrived.step = 6;
  const std::string text = formatTransferNotes({ out_note, arrived });
  std::vector<TransferNote> back;
  ASSERT_EQ(parseTransferNotes(text, "events.yaml", back), "");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FALSE(back[0].arrived);
  EXPECT_TRUE(back[1].arrived);
  EXPECT_EQ(back[1].robot, "iw3");
  EXPECT_EQ(back[1].borrowed_as, "borrowed:wet_worker:1");
  EXPECT_EQ(back[1].step, 6);
  EXPECT_NE(parseTransferNotes(text.substr(0, text.size() - 20), "events.yaml", back).find("events.yaml: "),
            std::string::npos);
  ASSERT_EQ(parseTransferNotes(formatTransferNotes({}), "events.yaml", back), "");
  EXPECT_TRUE(back.empty());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
