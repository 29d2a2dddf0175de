// feasibility_node: thin ROS adapter of the feasibility core for one team workspace.
//   params  ~workspace/{size, cell_size, obstacles} (or workspace/... in the team namespace),
//           ~seed, ~max_planning_time, ~max_iterations
//   sub     obstacles (factory_msgs/ObstacleGrid, latched) -> perceived obstacles
//   srv     ~check_move (factory_feasibility/CheckMove)
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <XmlRpcValue.h>

#include <factory_feasibility/CheckMove.h>
#include <factory_msgs/ObstacleGrid.h>

#include "factory_feasibility/workspace.h"

namespace factory_feasibility
{
using factory_geometry::Cell;

namespace
{

bool readNumber(const XmlRpc::XmlRpcValue& v, double& out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
  {
    out = static_cast<double>(v);
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
  {
    out = static_cast<int>(v);
    return true;
  }
  return false;
}

bool readPair(const XmlRpc::XmlRpcValue& v, int& a, int& b)
{
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 2 ||
      v[0].getType() != XmlRpc::XmlRpcValue::TypeInt || v[1].getType() != XmlRpc::XmlRpcValue::TypeInt)
  {
    return false;
  }
  a = static_cast<int>(v[0]);
  b = static_cast<int>(v[1]);
  return true;
}

std::string cellList(const std::vector<Cell>& cells)
{
  std::string out;
  for (const Cell& c : cells)
  {
    out += (out.empty() ? "" : " ") + factory_geometry::formatCell(c);
  }
  return cells.empty() ? std::string("none") : out;
}

/// Fills the settings from the parameter server; returns an error message or "".
std::string loadWorkspaceSettings(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, WorkspaceSettings& ws,
                                  std::string& source)
{
  XmlRpc::XmlRpcValue root;
  if (pnh.getParam("workspace", root))
  {
    source = pnh.resolveName("workspace");
  }
  else if (nh.getParam("workspace", root))
  {
    source = nh.resolveName("workspace");
  }
  else
  {
    return "no workspace parameters: set " + pnh.resolveName("workspace") + " (or " + nh.resolveName("workspace") +
           ") to {size: [W, H], cell_size: 0.5, obstacles: [[x, y], ...]}";
  }
  if (root.getType() != XmlRpc::XmlRpcValue::TypeStruct || !root.hasMember("size") ||
      !readPair(root["size"], ws.width, ws.height))
  {
    return source + "/size: expected [W, H] with two integers, e.g. [5, 3]";
  }
  ws.cell_size_m = 0.5;
  if (root.hasMember("cell_size") && !readNumber(root["cell_size"], ws.cell_size_m))
  {
    return source + "/cell_size: expected a number of metres, e.g. 0.5";
  }
  ws.obstacles.clear();
  if (root.hasMember("obstacles"))
  {
    XmlRpc::XmlRpcValue& obstacles = root["obstacles"];
    if (obstacles.getType() != XmlRpc::XmlRpcValue::TypeArray)
    {
      return source + "/obstacles: expected a list of [x, y] cells, e.g. [[3, 2]]";
    }
    for (int i = 0; i < obstacles.size(); ++i)
    {
      Cell c;
      if (!readPair(obstacles[i], c.x, c.y))
      {
        return source + "/obstacles[" + std::to_string(i) + "]: expected [x, y] with two integers";
      }
      ws.obstacles.push_back(c);
    }
  }
  return "";
}

PlannerSettings loadPlannerSettings(const ros::NodeHandle& pnh, const std::string& prefix)
{
  PlannerSettings planner;
  int seed = static_cast<int>(planner.seed);
  if (!pnh.getParam("seed", seed))
  {
    ROS_INFO("%s~seed not set, using default %d", prefix.c_str(), seed);
  }
  planner.seed = static_cast<std::uint32_t>(seed);
  if (!pnh.getParam("max_planning_time", planner.max_planning_time_s))
  {
    ROS_INFO("%s~max_planning_time not set, using default %.2f s", prefix.c_str(), planner.max_planning_time_s);
  }
  int iterations = static_cast<int>(planner.max_iterations);
  if (!pnh.getParam("max_iterations", iterations))
  {
    ROS_INFO("%s~max_iterations not set, using default %d", prefix.c_str(), iterations);
  }
  planner.max_iterations = iterations > 0 ? static_cast<unsigned int>(iterations) : 0U;
  return planner;
}

class FeasibilityNode
{
public:
  FeasibilityNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, std::unique_ptr<Workspace> workspace,
                  const std::string& prefix)
    : workspace_(std::move(workspace)), prefix_(prefix)
  {
    obstacles_sub_ = nh.subscribe("obstacles", 1, &FeasibilityNode::onObstacles, this);
    service_ = pnh.advertiseService("check_move", &FeasibilityNode::onCheckMove, this);
  }

private:
  void onObstacles(const factory_msgs::ObstacleGrid::ConstPtr& msg)
  {
    const WorkspaceSettings& s = workspace_->settings();
    if (msg->width != s.width || msg->height != s.height ||
        (msg->cell_size > 0.0 && std::abs(msg->cell_size - s.cell_size_m) > 1e-6))
    {
      ROS_ERROR_THROTTLE(5.0,
                         "%sobstacles: grid %dx%d with %.3f m cells does not match the workspace %dx%d with "
                         "%.3f m cells; message ignored",
                         prefix_.c_str(), msg->width, msg->height, msg->cell_size, s.width, s.height, s.cell_size_m);
      return;
    }
    std::vector<Cell> cells;
    for (const std::vector<factory_msgs::Cell>* list : { &msg->static_cells, &msg->perceived_cells })
    {
      for (const factory_msgs::Cell& c : *list)
      {
        const Cell cell{ c.x, c.y };
        if (!workspace_->insideGrid(cell))
        {
          ROS_WARN_THROTTLE(5.0, "%sobstacles: cell (%d,%d) is outside the %dx%d grid; ignored", prefix_.c_str(), c.x,
                            c.y, s.width, s.height);
          continue;
        }
        cells.push_back(cell);
      }
    }
    if (workspace_->setPerceivedObstacles(cells))
    {
      ROS_INFO("%sobstacles now %s (static + perceived), feasibility cache flushed", prefix_.c_str(),
               cellList(workspace_->obstacleCells()).c_str());
    }
  }

  bool onCheckMove(CheckMove::Request& req, CheckMove::Response& res)
  {
    res.feasible = false;
    res.seconds = 0.0;
    res.length = 0.0;
    const Cell from{ req.from_cell.x, req.from_cell.y };
    const Cell to{ req.to_cell.x, req.to_cell.y };
    RobotFootprint robot;
    robot.radius_m = req.radius;
    try
    {
      if (req.what == "path_exists")
      {
        const PathResult path = workspace_->plan(robot, from, to);
        res.feasible = path.feasible;
        res.length = path.feasible ? path.length_m : 0.0;
      }
      else if (req.what == "straight")
      {
        res.feasible = workspace_->straightSegmentFree(robot, from, to);
        res.length = res.feasible ? distance(workspace_->cellCentre(from), workspace_->cellCentre(to)) : 0.0;
      }
      else if (req.what == "move")
      {
        res.feasible = workspace_->moveFeasible(robot, from, to);
        res.length = res.feasible ? distance(workspace_->cellCentre(from), workspace_->cellCentre(to)) : 0.0;
      }
      else if (req.what == "time")
      {
        robot.max_speed = req.max_speed;
        robot.max_accel = req.max_accel;
        const double seconds = workspace_->timeEstimate(robot, from, to);
        res.feasible = std::isfinite(seconds);
        res.seconds = res.feasible ? seconds : 0.0;
        res.length = res.feasible ? workspace_->plan(robot, from, to).length_m : 0.0;
      }
      else
      {
        res.error = "what: '" + req.what + "' is not one of path_exists, straight, move, time";
      }
    }
    catch (const std::exception& e)
    {
      res.feasible = false;
      res.error = e.what();
    }
    if (!res.error.empty())
    {
      ROS_WARN_THROTTLE(5.0, "%scheck_move rejected: %s", prefix_.c_str(), res.error.c_str());
    }
    ROS_DEBUG("%scheck_move %s r=%.3f (%d,%d)->(%d,%d): feasible=%d seconds=%.3f", prefix_.c_str(), req.what.c_str(),
              req.radius, from.x, from.y, to.x, to.y, res.feasible ? 1 : 0, res.seconds);
    return true;
  }

  std::unique_ptr<Workspace> workspace_;
  std::string prefix_;
  ros::Subscriber obstacles_sub_;
  ros::ServiceServer service_;
};

}  // namespace
}  // namespace factory_feasibility

int main(int argc, char** argv)
{
  using factory_feasibility::Workspace;
  ros::init(argc, argv, "feasibility");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string team = ros::this_node::getNamespace();
  while (!team.empty() && team.front() == '/')
  {
    team.erase(team.begin());
  }
  const std::string prefix = team.empty() ? std::string("feasibility: ") : team + ": ";

  factory_feasibility::WorkspaceSettings ws;
  std::string source;
  const std::string error = factory_feasibility::loadWorkspaceSettings(nh, pnh, ws, source);
  if (!error.empty())
  {
    ROS_FATAL("%s%s", prefix.c_str(), error.c_str());
    return 1;
  }
  const factory_feasibility::PlannerSettings planner = factory_feasibility::loadPlannerSettings(pnh, prefix);
  std::unique_ptr<Workspace> workspace;
  try
  {
    workspace = std::make_unique<Workspace>(ws, planner);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s%s: %s", prefix.c_str(), source.c_str(), e.what());
    return 1;
  }
  factory_feasibility::FeasibilityNode node(nh, pnh, std::move(workspace), prefix);
  ROS_INFO("%sfeasibility ready: %dx%d grid, %.3f m cells, static obstacles %s, service %s", prefix.c_str(), ws.width,
           ws.height, ws.cell_size_m, factory_feasibility::cellList(ws.obstacles).c_str(),
           pnh.resolveName("check_move").c_str());
  ros::spin();
  return 0;
}
