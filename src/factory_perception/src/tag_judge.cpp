#include "factory_perception/tag_judge.h"

namespace factory_perception
{
bool warnsOfMissingPose(TagVerdict verdict)
{
  return verdict == TagVerdict::DUPLICATE || verdict == TagVerdict::NO_MOUNT || verdict == TagVerdict::UNUSABLE;
}

std::vector<JudgedTag> judgeTags(const std::vector<TagDetection>& found, const std::map<int, std::string>& tag_to_robot,
                                 const TagList& tags, const TagLocalizer& localizer, const std::string& team,
                                 const std::function<bool(const factory_geometry::Pose2D&)>& inside)
{
  std::map<int, int> count;
  for (const auto& d : found)
    ++count[d.id];
  std::vector<JudgedTag> out;
  out.reserve(found.size());
  for (const auto& d : found)
  {
    JudgedTag j;
    j.detection = &d;
    const auto who = tag_to_robot.find(d.id);
    if (who == tag_to_robot.end())
    {
      j.verdict = TagVerdict::NOT_OURS;
      out.push_back(j);
      continue;
    }
    j.robot = who->second;
    const TagMount* mount = tags.find(d.id);
    if (count[d.id] > 1)
    {
      j.verdict = TagVerdict::DUPLICATE;
      j.reason = "tag " + std::to_string(d.id) + " seen " + std::to_string(count[d.id]) +
                 " times in one image; which is " + j.robot + "?";
    }
    else if (!mount)
    {
      j.verdict = TagVerdict::NO_MOUNT;
      j.reason = "tag " + std::to_string(d.id) + " of " + j.robot + " has no entry in the tag list";
    }
    else
    {
      j.estimate = localizer.robotPose(d, *mount);
      if (!j.estimate.ok)
      {
        j.verdict = TagVerdict::UNUSABLE;
        j.reason = j.estimate.rejected;
      }
      else if (!inside(j.estimate.pose))
      {
        j.verdict = TagVerdict::OUTSIDE_WORKSPACE;
        j.reason = j.robot + " is outside " + team + "'s workspace (localised by that camera)";
      }
      else
        j.verdict = TagVerdict::LOCALISED;
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace factory_perception
