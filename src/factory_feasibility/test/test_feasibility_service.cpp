// rostest client of feasibility_node (see feasibility_service.test): service answers, bad
// requests, and the effect of a perceived obstacle published on the latched obstacles topic.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <factory_feasibility/CheckMove.h>
#include <factory_msgs/ObstacleGrid.h>

namespace
{

factory_msgs::Cell cell(int x, int y)
{
  factory_msgs::Cell c;
  c.x = x;
  c.y = y;
  return c;
}

factory_feasibility::CheckMove request(const std::string& what, int x1, int y1, int x2, int y2, double radius = 0.3)
{
  factory_feasibility::CheckMove srv;
  srv.request.what = what;
  srv.request.radius = radius;
  srv.request.max_speed = 0.5;
  srv.request.max_accel = 0.5;
  srv.request.from_cell = cell(x1, y1);
  srv.request.to_cell = cell(x2, y2);
  return srv;
}

class FeasibilityService : public testing::Test
{
protected:
  void SetUp() override
  {
    client_ = nh_.serviceClient<factory_feasibility::CheckMove>("feasibility/check_move");
    ASSERT_TRUE(client_.waitForExistence(ros::Duration(30.0))) << "no service " << client_.getService();
  }

  factory_feasibility::CheckMove call(factory_feasibility::CheckMove srv)
  {
    EXPECT_TRUE(client_.call(srv));
    return srv;
  }

  /// Polls path_exists (1,1)->(5,1) until it equals `expected` or the timeout passes.
  bool waitForRow(bool expected, double timeout_s)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::WallTime::now() < end)
    {
      if (call(request("path_exists", 1, 1, 5, 1)).response.feasible == expected)
      {
        return true;
      }
      ros::WallDuration(0.1).sleep();
    }
    return false;
  }

  ros::NodeHandle nh_;
  ros::ServiceClient client_;
};

TEST_F(FeasibilityService, AnswersFromTheStaticWorkspace)
{
  // Diagonal (2,1)->(3,2) cuts the corner of the static obstacle (3,1).
  auto srv = call(request("straight", 2, 1, 3, 2));
  EXPECT_FALSE(srv.response.feasible);
  EXPECT_TRUE(srv.response.error.empty()) << srv.response.error;
  EXPECT_FALSE(call(request("move", 2, 1, 3, 2)).response.feasible);
  srv = call(request("straight", 1, 1, 2, 2));
  EXPECT_TRUE(srv.response.feasible);
  EXPECT_NEAR(srv.response.length, std::sqrt(2.0), 1e-9);

  // Around the obstacle through row 2.
  srv = call(request("path_exists", 1, 1, 5, 1));
  EXPECT_TRUE(srv.response.feasible);
  EXPECT_GT(srv.response.length, 4.0);

  // 1 m at 0.5 m/s, 0.5 m/s^2: 1 / 0.5 + 0.5 / 0.5 = 3 s.
  srv = call(request("time", 1, 1, 2, 1));
  EXPECT_TRUE(srv.response.feasible);
  EXPECT_NEAR(srv.response.seconds, 3.0, 1e-9);
}

TEST_F(FeasibilityService, RejectsBadRequestsWithAReason)
{
  auto srv = call(request("path_exists", 6, 1, 1, 1));
  EXPECT_FALSE(srv.response.feasible);
  EXPECT_NE(srv.response.error.find("(6,1)"), std::string::npos) << srv.response.error;
  srv = call(request("teleport", 1, 1, 2, 1));
  EXPECT_NE(srv.response.error.find("teleport"), std::string::npos) << srv.response.error;
  srv = call(request("path_exists", 1, 1, 2, 1, 0.0));
  EXPECT_NE(srv.response.error.find("radius"), std::string::npos) << srv.response.error;
  srv = call(request("time", 1, 1, 2, 1));
  EXPECT_TRUE(srv.response.error.empty());
}

TEST_F(FeasibilityService, PerceivedObstaclesChangeTheAnswer)
{
  ros::Publisher pub = nh_.advertise<factory_msgs::ObstacleGrid>("obstacles", 1, true);
  ASSERT_TRUE(waitForRow(true, 5.0));

  factory_msgs::ObstacleGrid grid;
  grid.header.frame_id = "team1/workspace";
  grid.team = "team1";
  grid.width = 5;
  grid.height = 3;
  grid.cell_size = 1.0;
  grid.static_cells = { cell(3, 1) };
  grid.perceived_cells = { cell(3, 2), cell(3, 3) };  // column 3 now blocked
  pub.publish(grid);
  EXPECT_TRUE(waitForRow(false, 10.0)) << "path still reported after column 3 was blocked";
  EXPECT_FALSE(call(request("time", 1, 1, 5, 1)).response.feasible);

  // A grid of the wrong size is ignored.
  factory_msgs::ObstacleGrid wrong = grid;
  wrong.width = 7;
  wrong.perceived_cells.clear();
  pub.publish(wrong);
  ros::WallDuration(0.5).sleep();
  EXPECT_FALSE(call(request("path_exists", 1, 1, 5, 1)).response.feasible);

  // The detector clears the cells again: the row is reachable again.
  grid.perceived_cells = { cell(3, 3) };
  pub.publish(grid);
  EXPECT_TRUE(waitForRow(true, 10.0)) << "perceived obstacles were not replaced";
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_feasibility_service");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
