// The operator's augmented view of one team (ROS-free): the camera image with the workspace
// grid projected onto the floor, obstacle cells, the pit stop, each robot's tag outline, name,
// tool and battery, the toys on the line with their stage progress, the next planned moves as
// arrows and the pending transfers. planProgress() reads what the plan says at a step.
#ifndef FACTORY_PERCEPTION_AR_VIEW_H
#define FACTORY_PERCEPTION_AR_VIEW_H

#include <array>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "factory_geometry/workspace_geometry.h"
#include "factory_perception/tag_config.h"
#include "factory_perception/tag_localizer.h"
#include "factory_perception/team_workspace.h"

namespace factory_perception
{
// One action of the team's plan (factory_msgs/TimedAction without ROS).
struct PlanAction
{
  int t = 0;
  std::string robot;
  std::string action;  // move | change_tool | process | charge | lend
  factory_geometry::Cell to;
  std::string tool, toy, stage, target;
};

struct PlanCommitment
{
  std::string kind;  // lend | borrow
  std::string robot_type;
  int count = 0;
  int step = 0;
};

struct ArToy
{
  std::string id;
  int slot = 0;
  int done = 0;  // stages done before the current step
  int total = 0;
  std::string next;  // next stage, empty when finished
};

struct ArMove
{
  std::string robot;
  factory_geometry::Cell from, to;
};

// What the plan says at a step: tools, cells, toy progress, the moves of that step, and the
// transfers still to come. Borrowed robots (`borrowed:<type>:<k>`) appear under their real
// names once `bound` maps them.
struct PlanProgress
{
  std::map<std::string, std::string> tools;
  std::map<std::string, factory_geometry::Cell> cells;
  std::vector<ArToy> toys;
  std::vector<ArMove> moves;
  std::vector<std::string> transfers;  // e.g. "lend 1 wet_worker at step 4"
};
PlanProgress planProgress(const TeamWorkspace& team, const std::vector<PlanAction>& actions,
                          const std::vector<PlanCommitment>& commitments, int step,
                          const std::map<std::string, std::string>& bound);

struct ArRobot
{
  std::string name;
  bool seen = false;              // in this frame
  double age = -1.0;              // [s] since last seen; < 0 never
  factory_geometry::Pose2D pose;  // last pose in map (if age >= 0)
  bool has_corners = false;
  std::array<cv::Point2d, 4> corners;  // libapriltag's corners in this frame
  std::string tool;                    // empty: unknown
  double battery = -1.0;               // 0..1; < 0 unknown
};

struct ArScene
{
  std::string team;
  TeamWorkspace share;                            // grid, pit stop, static obstacles
  std::vector<factory_geometry::Cell> perceived;  // obstacles found at run time
  std::vector<ArRobot> robots;
  std::vector<std::array<cv::Point2d, 4>> other_tags;  // tags that are no robot of this team now
  PlanProgress plan;
  bool has_plan = false;
  std::string status;  // e.g. "step 3/12 running"
};

// Draws the scene on an RGB8 image taken by `camera` (its model and extrinsics project the
// floor). The image is drawn on in place.
void drawArView(cv::Mat& rgb, const TagLocalizer& camera, const ArScene& scene);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_AR_VIEW_H
