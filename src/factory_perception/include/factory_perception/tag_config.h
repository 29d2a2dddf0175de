// The files the AprilTag side reads (ROS-free): the tag list (apriltag_ros style) and the tags
// laid out on the floor for extrinsic calibration. A team's share of the scenario is
// team_workspace.h's, as for the obstacle detector. Errors are TagError naming the file, the YAML
// path, the rule and what was found.
#ifndef FACTORY_PERCEPTION_TAG_CONFIG_H
#define FACTORY_PERCEPTION_TAG_CONFIG_H

#include <map>
#include <string>
#include <vector>

#include "factory_geometry/workspace_geometry.h"
#include "factory_perception/tag_localizer.h"

namespace factory_perception
{
// standalone_tags: [{id, size, name, offset: [x, y, z, yaw]}, ...]
struct TagList
{
  std::vector<TagMount> tags;
  const TagMount* find(int id) const;
};
TagList parseTagList(const std::string& yaml_text, const std::string& where);
TagList loadTagList(const std::string& path);

// Calibration tags: [{id, size, cell: [x, y] | position: [x, y], z, yaw}, ...] in the team's
// workspace frame (cell = its centre), face up; returned in map.
std::vector<KnownTag> loadCalibrationTags(const std::string& path, const factory_geometry::WorkspaceGeometry& ws);

std::string readFile(const std::string& path);  // TagError if unreadable

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TAG_CONFIG_H
