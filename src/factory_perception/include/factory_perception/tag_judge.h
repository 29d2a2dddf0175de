// What ar_localization makes of one image's tag detections (ROS-free; docs/perception.md,
// "AprilTag localisation"): each detection is a robot localised, or refused for one named
// reason. The node only turns the verdicts into messages, poses and warnings.
#ifndef FACTORY_PERCEPTION_TAG_JUDGE_H
#define FACTORY_PERCEPTION_TAG_JUDGE_H

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "factory_perception/tag_config.h"
#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_localizer.h"

namespace factory_perception
{
enum class TagVerdict
{
  LOCALISED,          // a robot's pose
  NOT_OURS,           // on no robot this camera localises (a floor tag, another team's robot)
  DUPLICATE,          // the same id more than once in the image: which one is the robot?
  NO_MOUNT,           // a robot's tag without an entry in the tag list (size, offset)
  UNUSABLE,           // the pose is not believable (height, reprojection; the localiser's reason)
  OUTSIDE_WORKSPACE,  // localised, but outside this team's workspace (another camera's robot)
};

struct JudgedTag
{
  const TagDetection* detection = nullptr;
  TagVerdict verdict = TagVerdict::NOT_OURS;
  std::string robot;           // empty for NOT_OURS
  std::string reason;          // why it was refused, one line; empty when localised
  RobotPoseEstimate estimate;  // LOCALISED (and OUTSIDE_WORKSPACE): the pose
};

// The operator is warned of DUPLICATE, NO_MOUNT and UNUSABLE (a robot of the team without a
// pose); NOT_OURS has its own warning; OUTSIDE_WORKSPACE is normal where workspaces meet.
bool warnsOfMissingPose(TagVerdict verdict);

// tag_to_robot: the tags this camera localises (the team's robots and the exchangeable ones);
// inside: whether a map pose lies in the workspace of `team`.
std::vector<JudgedTag> judgeTags(const std::vector<TagDetection>& found, const std::map<int, std::string>& tag_to_robot,
                                 const TagList& tags, const TagLocalizer& localizer, const std::string& team,
                                 const std::function<bool(const factory_geometry::Pose2D&)>& inside);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TAG_JUDGE_H
