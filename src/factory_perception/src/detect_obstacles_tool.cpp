#include <factory_perception/detect_obstacles_tool.h>

#include <factory_perception/obstacle_detector.h>
#include <factory_perception/pcd_cloud.h>
#include <factory_perception/team_workspace.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace factory_perception
{
const char* const kDetectObstaclesUsage =
    "usage: detect_obstacles CLOUD.pcd --workspace SCENARIO TEAM --camera-pose X Y Z ROLL PITCH YAW\n"
    "                        [--min-height M] [--max-height M] [--no-floor-fit] [--quiet]\n"
    "  Prints one line `x y` per occupied cell of TEAM's workspace (DESIGN section 3 cells).\n"
    "  The pose is the cloud frame's pose in <TEAM>/workspace: metres and radians,\n"
    "  R = Rz(yaw) Ry(pitch) Rx(roll), p_workspace = R p_cloud + (X, Y, Z). The floor is z = 0,\n"
    "  refined by a plane fit near z = 0 unless --no-floor-fit. Exit 0 done, 2 bad input.";

namespace
{
bool parseNumber(const std::string& text, double* value)
{
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0' && std::isfinite(*value);
}

struct Args
{
  std::string cloud, scenario, team;
  bool have_pose = false, fit_floor = true, quiet = false;
  double pose[6] = { 0, 0, 0, 0, 0, 0 };
  double min_height = ObstacleDetectorSettings().min_height;
  double max_height = ObstacleDetectorSettings().max_height;
};

// "" or the one-line problem.
std::string parse(const std::vector<std::string>& a, Args* args)
{
  static const char* names[6] = { "X", "Y", "Z", "ROLL", "PITCH", "YAW" };
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const std::string& s = a[i];
    auto need = [&](std::size_t count) { return i + count < a.size(); };
    if (s == "--workspace")
    {
      if (!need(2))
        return "--workspace needs SCENARIO TEAM";
      args->scenario = a[++i];
      args->team = a[++i];
    }
    else if (s == "--camera-pose")
    {
      if (!need(6))
        return "--camera-pose needs 6 numbers: X Y Z ROLL PITCH YAW (metres, radians)";
      for (int j = 0; j < 6; ++j)
        if (!parseNumber(a[++i], &args->pose[j]))
          return std::string("--camera-pose ") + names[j] + ": '" + a[i] + "' is not a number (metres, radians)";
      args->have_pose = true;
    }
    else if (s == "--min-height" || s == "--max-height")
    {
      double v = 0.0;
      if (!need(1) || !parseNumber(a[i + 1], &v))
        return s + " needs a height in metres" + (need(1) ? ", found '" + a[i + 1] + "'" : std::string());
      ++i;
      (s == "--min-height" ? args->min_height : args->max_height) = v;
    }
    else if (s == "--no-floor-fit")
      args->fit_floor = false;
    else if (s == "--quiet")
      args->quiet = true;
    else if (!s.empty() && s[0] == '-' && s.size() > 1 && !std::isdigit(static_cast<unsigned char>(s[1])))
      return "unknown option '" + s + "'";
    else if (args->cloud.empty())
      args->cloud = s;
    else
      return "more than one cloud given ('" + args->cloud + "', '" + s + "'); give one PCD file";
  }
  if (args->cloud.empty())
    return "no cloud given";
  if (args->scenario.empty())
    return "--workspace SCENARIO TEAM is required";
  if (!args->have_pose)
    return "--camera-pose X Y Z ROLL PITCH YAW is required";
  return "";
}
}  // namespace

int runDetectObstacles(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err)
{
  for (const std::string& a : argv)
    if (a == "-h" || a == "--help")
    {
      out << kDetectObstaclesUsage << "\n";
      return 0;
    }
  Args args;
  const std::string bad = parse(argv, &args);
  if (!bad.empty())
  {
    err << "detect_obstacles: " << bad << " (--help for usage)\n";
    return 2;
  }
  TeamWorkspace ws;
  try
  {
    ws = loadTeamWorkspace(args.scenario, args.team);
  }
  catch (const WorkspaceError& e)
  {
    err << "detect_obstacles: " << e.what() << "\n";
    return 2;
  }
  ObstacleDetectorSettings settings;
  settings.cloud_width = 0;  // recordings come in any size, organised or not
  settings.cloud_height = 0;
  settings.frames_to_occupy = 1;  // one frame: no hysteresis
  settings.fit_floor = args.fit_floor;
  settings.min_height = args.min_height;
  settings.max_height = args.max_height;
  const std::string bad_settings = checkSettings(settings);
  if (!bad_settings.empty())
  {
    err << "detect_obstacles: --" << bad_settings << "\n";
    return 2;
  }
  OwnedCloud cloud;
  std::string error;
  if (!readPcd(args.cloud, &cloud, &error))
  {
    err << "detect_obstacles: " << error << "\n";
    return 2;
  }
  const CameraPose pose{ args.pose[0], args.pose[1], args.pose[2], args.pose[3], args.pose[4], args.pose[5] };
  ObstacleDetector detector(ws, settings);
  const FrameResult frame = detector.process(cloud.view(), pose, {});
  if (!frame.ok)
  {
    err << "detect_obstacles: " << args.cloud << ": " << frame.error << "\n";
    return 2;
  }
  if (frame.cropped_points == 0)
  {
    err << "detect_obstacles: " << args.cloud << ": none of its " << frame.finite_points << " points lies in team "
        << ws.team << "'s workspace (0.." << ws.widthM() << " x 0.." << ws.heightM()
        << " m, z up to max height): check --camera-pose\n";
    return 2;
  }
  int unknown = 0;
  std::ostringstream unknown_cells;
  std::vector<Cell> occupied;
  for (const CellEvidence& e : frame.cells)
  {
    if (e.hit)
      occupied.push_back(e.cell);
    if (!e.visible)
    {
      unknown_cells << (unknown ? " " : "") << factory_geometry::formatCell(e.cell);
      ++unknown;
    }
  }
  std::sort(occupied.begin(), occupied.end());  // by x, then y
  for (const Cell& c : occupied)
    out << c.x << " " << c.y << "\n";
  if (!args.quiet)
  {
    const FloorFit& f = detector.floor();
    err << "detect_obstacles: " << frame.finite_points << " finite points, " << frame.cropped_points
        << " in the workspace; ";
    if (!args.fit_floor)
      err << "floor fit off";
    else if (f.valid)
    {
      char line[200];
      std::snprintf(line, sizeof line,
                    "floor fit: tilt %.2f deg, offset %+.1f cm at the centre, residual %.1f cm, %d inliers",
                    f.tilt * 180.0 / M_PI, f.offset * 100.0, f.residual * 100.0, f.inliers);
      err << line;
    }
    else
      err << "floor fit failed (" << f.error << "): the pose was used as given";
    err << "; " << occupied.size() << " occupied, " << unknown << " unknown"
        << (unknown ? " (" + unknown_cells.str() + ")" : std::string()) << "\n";
  }
  return 0;
}

}  // namespace factory_perception
