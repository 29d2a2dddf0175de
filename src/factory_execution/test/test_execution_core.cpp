// Unit tests of the execution core: no roscore.
#include <gtest/gtest.h>

#include "factory_execution/execution_core.h"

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

TEST(Deviation, CellCentresAndTolerance)
{
  WorkspaceFrame f;
  f.cell_size = 0.5;
  f.origin_x = 2.0;
  double x, y;
  Cell c;
  c.x = 3;
  c.y = 2;
  f.centre(c, x, y);
  EXPECT_NEAR(x, 3.25, 1e-9);
  EXPECT_NEAR(y, 0.75, 1e-9);

  DeviationDetector d(f, 0.1);
  Deviation out;
  EXPECT_FALSE(d.check("w1", 0.0, 0.0, out));  // nothing expected yet
  d.apply({ act(0, "w1", "move", 3, 2), act(0, "w2", "change_tool") });
  EXPECT_FALSE(d.check("w1", 3.3, 0.75, out));
  ASSERT_TRUE(d.check("w1", 3.25, 1.0, out));
  EXPECT_EQ(out.robot, "w1");
  EXPECT_EQ(formatCell(out.expected), "(3,2)");
  EXPECT_NEAR(out.distance_m, 0.25, 1e-9);
  d.apply({ act(1, "w1", "lend") });
  EXPECT_FALSE(d.check("w1", 9.0, 9.0, out));
}

TEST(Deviation, RotatedWorkspace)
{
  WorkspaceFrame f;
  f.cell_size = 1.0;
  f.origin_yaw = 1.5707963267948966;
  Cell c;
  c.x = 1;
  c.y = 1;
  double x, y;
  f.centre(c, x, y);
  EXPECT_NEAR(x, -0.5, 1e-9);
  EXPECT_NEAR(y, 0.5, 1e-9);
}

TEST(Deviation, CellAtInvertsCentre)
{
  WorkspaceFrame f;
  f.cell_size = 0.5;
  f.origin_x = 3.0;
  f.origin_y = 1.0;
  f.origin_yaw = 1.5707963267948966;
  for (int x = 1; x <= 4; ++x)
    for (int y = 1; y <= 3; ++y)
    {
      Cell c;
      c.x = x;
      c.y = y;
      double mx, my;
      f.centre(c, mx, my);
      const Cell back = f.cellAt(mx + 0.1, my - 0.1);
      EXPECT_EQ(back.x, x);
      EXPECT_EQ(back.y, y);
    }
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
  Cell start;
  start.x = 1;
  start.y = 1;
  st.setCell("w2", start);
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
  const StepFailure f = classifyFailedStep(3, step, { "w2" });
  EXPECT_EQ(f.step, 3);
  ASSERT_EQ(f.succeeded.size(), 2u);
  EXPECT_EQ(f.succeeded[0].robot, "w2");
  EXPECT_EQ(f.succeeded[1].robot, "w4");
  ASSERT_EQ(f.blocked.size(), 1u);
  EXPECT_EQ(f.blocked[0].x, 4);
  EXPECT_EQ(f.blocked[0].y, 2);
}

TEST(Replan, NewPlanMustStartAtTheReplanStep)
{
  EXPECT_EQ(validateReplan(StepSchedule({ act(2, "w1", "move", 2, 1), act(3, "w1", "move", 3, 1) }, 4), 2), "");
  const std::string early = validateReplan(StepSchedule({ act(1, "w1", "move", 2, 1) }, 4), 2);
  EXPECT_NE(early.find("before the replan step 2"), std::string::npos) << early;
  EXPECT_NE(validateReplan(StepSchedule({ act(5, "w1", "move", 2, 1) }, 4), 2), "");
  EXPECT_NE(validateReplan(StepSchedule({}, 1), 2), "");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
