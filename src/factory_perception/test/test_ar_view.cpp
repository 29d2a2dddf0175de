// What the plan says at a step (tools, toys, moves, transfers, borrowed robots) and where the
// AR view draws the floor overlay.
#include <gtest/gtest.h>

#include "factory_perception/ar_view.h"
#include "tag_test_scene.h"

using namespace factory_perception;
using namespace factory_perception::testing;
namespace fg = factory_geometry;

namespace
{
TeamWorkspace team1()
{
  return parseTeamWorkspace(R"(factory: {name: toy_factory}
robot_types:
  wet_worker: {exchangeable: true, can: [cut, carve, assemble]}
  dry_worker: {exchangeable: true, can: [carve, assemble]}
teams:
- name: team1
  stages: [cut, carve, assemble]
  workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[3, 2]], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
  toys: [{id: t1, slot: 2}, {id: t2, slot: 4}]
  robots:
  - {name: w1, type: wet_worker, start: [1, 2], tool: none, battery: 12, hardware: youbot, tag: 0}
  - {name: d1, type: dry_worker, start: [2, 1], tool: none, battery: 12, hardware: youbot, tag: 1}
)",
                            "share", "");
}

PlanAction act(int t, const std::string& robot, const std::string& action, int x = 0, int y = 0,
               const std::string& what = "")
{
  PlanAction a;
  a.t = t;
  a.robot = robot;
  a.action = action;
  a.to.x = x;
  a.to.y = y;
  if (action == "change_tool")
    a.tool = what;
  if (action == "process")
  {
    a.toy = "t1";
    a.stage = what;
  }
  return a;
}

fg::Cell cell(int x, int y)
{
  fg::Cell c;
  c.x = x;
  c.y = y;
  return c;
}
}  // namespace

TEST(PlanProgress, FollowsThePlanUpToTheStep)
{
  const std::vector<PlanAction> plan = { act(0, "w1", "move", 1, 1),
                                         act(1, "w1", "change_tool", 0, 0, "cut"),
                                         act(2, "w1", "move", 2, 2),
                                         act(3, "w1", "move", 2, 3),
                                         act(4, "w1", "process", 0, 0, "cut"),
                                         act(4, "d1", "lend"),
                                         act(5, "borrowed:wet_worker:1", "move", 2, 1) };
  std::vector<PlanCommitment> commitments = { { "borrow", "wet_worker", 1, 5 } };
  const TeamWorkspace share = team1();
  PlanProgress p = planProgress(share, plan, commitments, 3, {});
  EXPECT_EQ(p.tools["w1"], "cut");
  EXPECT_EQ(p.cells["w1"], cell(2, 2));
  ASSERT_EQ(p.moves.size(), 1u);
  EXPECT_EQ(p.moves[0].robot, "w1");
  EXPECT_EQ(p.moves[0].from, cell(2, 2));
  EXPECT_EQ(p.moves[0].to, cell(2, 3));
  ASSERT_EQ(p.toys.size(), 2u);
  EXPECT_EQ(p.toys[0].done, 0);
  EXPECT_EQ(p.toys[0].next, "cut");
  ASSERT_EQ(p.transfers.size(), 2u);
  EXPECT_EQ(p.transfers[0], "lend d1 at step 4");
  EXPECT_EQ(p.transfers[1], "borrow 1 wet_worker arriving at step 5");

  // After step 4: t1 is cut, d1 is gone; the borrowed robot, bound to w2, starts at the pit stop.
  p = planProgress(share, plan, commitments, 5, { { "borrowed:wet_worker:1", "w2" } });
  EXPECT_EQ(p.toys[0].done, 1);
  EXPECT_EQ(p.toys[0].next, "carve");
  EXPECT_EQ(p.cells.count("d1"), 0u);
  EXPECT_EQ(p.tools["w2"], "none");
  ASSERT_EQ(p.moves.size(), 1u);
  EXPECT_EQ(p.moves[0].robot, "w2");
  EXPECT_EQ(p.moves[0].from, cell(1, 1));
  EXPECT_EQ(p.transfers.size(), 1u);
}

TEST(ArView, DrawsTheGridObstaclesAndMovesWhereTheCameraSeesThem)
{
  const TagLocalizer cam(mockCamera(), mockOptical());
  ArScene scene;
  scene.team = "team1";
  scene.share = team1();
  scene.perceived = { cell(5, 3) };
  scene.has_plan = true;
  scene.plan = planProgress(scene.share, { act(0, "w1", "move", 1, 1) }, {}, 0, {});
  ArRobot w1;
  w1.name = "w1";
  w1.seen = false;
  w1.age = 3.0;
  w1.pose.x = 0.25;
  w1.pose.y = 0.75;
  scene.robots.push_back(w1);
  const cv::Mat floor(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat img = floor.clone();
  drawArView(img, cam, scene);
  auto at = [&](double x, double y) {
    const cv::Point2d p = cam.project({ { x, y, 0.0 } })[0];
    return img.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x));
  };
  // A grid line (x = 1.0 m) is drawn in the grid colour; the middle of a free cell is not.
  const cv::Vec3b line = at(1.0, 1.1);
  EXPECT_GT(line[2], 200);
  EXPECT_EQ(at(1.75, 0.25), cv::Vec3b(128, 128, 128));
  // The static obstacle (3, 2) is tinted red, the perceived one (5, 3) orange.
  const cv::Vec3b obstacle = at(1.25, 0.75);
  EXPECT_GT(obstacle[0], 150);
  EXPECT_LT(obstacle[2], 110);
  const cv::Vec3b perceived = at(2.25, 1.25);
  EXPECT_GT(perceived[0], 160);
  EXPECT_GT(perceived[1], 130);
  // The move of w1 from (1, 2) down to (1, 1) is an arrow through the cell border.
  const cv::Vec3b arrow = at(0.25, 0.5);
  EXPECT_GT(arrow[0], 200);
  EXPECT_GT(arrow[1], 200);
  EXPECT_GT(arrow[2], 200);
  // Nothing is drawn far outside the workspace.
  EXPECT_EQ(img.at<cv::Vec3b>(470, 630), cv::Vec3b(128, 128, 128));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
