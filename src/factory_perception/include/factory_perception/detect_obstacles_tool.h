// The offline tool `detect_obstacles` (DESIGN section 6), as a function so the tests run it
// without a process: one PCD, a team's workspace and the cloud frame's pose in it -> one line
// `x y` per occupied cell on `out`. Single frame, no hysteresis, no roscore.
#ifndef FACTORY_PERCEPTION_DETECT_OBSTACLES_TOOL_H
#define FACTORY_PERCEPTION_DETECT_OBSTACLES_TOOL_H

#include <ostream>
#include <string>
#include <vector>

namespace factory_perception
{
// Exit code: 0 done, 2 bad input (one line on `err` that names it). A summary (points, floor
// fit, unknown cells) goes to `err` unless --quiet.
int runDetectObstacles(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

extern const char* const kDetectObstaclesUsage;

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_DETECT_OBSTACLES_TOOL_H
