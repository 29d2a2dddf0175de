#include <factory_perception/team_workspace.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace factory_perception
{
namespace
{
constexpr double kDefaultRadius = 0.15;  // [m] as the scenario model's default

std::string shown(const YAML::Node& node)
{
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.good() ? std::string(out.c_str()) : std::string("?");
}

class Reader
{
public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const
  {
    throw WorkspaceError(source_ + ": " + path + ": " + what);
  }

  double number(const YAML::Node& node, const std::string& path) const
  {
    try
    {
      const double v = node.as<double>();
      if (std::isfinite(v))
        return v;
    }
    catch (const YAML::Exception&)
    {
    }
    fail(path, shown(node) + " is not a number");
  }

  int whole(const YAML::Node& node, const std::string& path, int minimum) const
  {
    int v = 0;
    try
    {
      v = node.as<int>();
    }
    catch (const YAML::Exception&)
    {
      fail(path, shown(node) + " is not a whole number");
    }
    if (v < minimum)
      fail(path, shown(node) + " must be >= " + std::to_string(minimum));
    return v;
  }

  factory_geometry::Cell cell(const YAML::Node& node, const std::string& path, int width, int height) const
  {
    if (!node.IsSequence() || node.size() != 2)
      fail(path, shown(node) + " is not a cell [x, y]");
    factory_geometry::Cell c{ whole(node[0], path + "[0]", 1), whole(node[1], path + "[1]", 1) };
    if (c.x > width || c.y > height)
      fail(path, shown(node) + " lies outside the " + std::to_string(width) + "x" + std::to_string(height) +
                     " grid; cells are 1..W, 1..H");
    return c;
  }

private:
  std::string source_;
};

}  // namespace

double TeamWorkspace::widthM() const
{
  return geometry.width * geometry.cell_size;
}

double TeamWorkspace::heightM() const
{
  return geometry.height * geometry.cell_size;
}

TeamWorkspace parseTeamWorkspace(const std::string& yaml_text, const std::string& source, const std::string& team)
{
  const Reader r(source);
  YAML::Node root;
  try
  {
    root = YAML::Load(yaml_text);
  }
  catch (const YAML::Exception& e)
  {
    throw WorkspaceError(source + ": not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap() || !root["teams"] || !root["teams"].IsSequence() || root["teams"].size() == 0)
    throw WorkspaceError(source + ": teams: missing or empty; expected a scenario file (DESIGN section 3) or a "
                                  "team's share from `cogfactory view SCENARIO --team TEAM`");
  const YAML::Node teams = root["teams"];
  std::string names;
  int index = -1;
  for (std::size_t i = 0; i < teams.size(); ++i)
  {
    const std::string name = teams[i]["name"] ? teams[i]["name"].as<std::string>("") : "";
    names += (names.empty() ? "" : ", ") + name;
    if (name == team || (team.empty() && teams.size() == 1))
      index = static_cast<int>(i);
  }
  if (index < 0)
    throw WorkspaceError(source + ": teams: " +
                         (team.empty() ? std::string("several teams and none chosen") : "no team '" + team + "'") +
                         "; the teams are: " + names);
  const YAML::Node t = teams[index];
  const std::string path = "teams[" + std::to_string(index) + "]";
  TeamWorkspace ws;
  ws.team = t["name"].as<std::string>();
  const YAML::Node w = t["workspace"];
  if (!w || !w.IsMap())
    r.fail(path + ".workspace", "missing; a team needs a workspace with size, pit_stop, obstacles");
  const YAML::Node size = w["size"];
  if (!size || !size.IsSequence() || size.size() != 2)
    r.fail(path + ".workspace.size", (size ? shown(size) : std::string("missing")) + "; expected [W, H]");
  ws.geometry.width = r.whole(size[0], path + ".workspace.size[0]", 1);
  ws.geometry.height = r.whole(size[1], path + ".workspace.size[1]", 1);
  if (w["cell_size"])
    ws.geometry.cell_size = r.number(w["cell_size"], path + ".workspace.cell_size");
  if (!(ws.geometry.cell_size > 0.0))
    r.fail(path + ".workspace.cell_size", shown(w["cell_size"]) + " must be a positive number of metres");
  if (const YAML::Node o = w["origin"])
  {
    if (!o.IsSequence() || o.size() != 3)
      r.fail(path + ".workspace.origin", shown(o) + " is not [x, y, yaw]");
    ws.geometry.origin_x = r.number(o[0], path + ".workspace.origin[0]");
    ws.geometry.origin_y = r.number(o[1], path + ".workspace.origin[1]");
    ws.geometry.origin_yaw = r.number(o[2], path + ".workspace.origin[2]");
  }
  if (const YAML::Node obstacles = w["obstacles"])
  {
    if (!obstacles.IsSequence())
      r.fail(path + ".workspace.obstacles", shown(obstacles) + " is not a list of cells");
    for (std::size_t i = 0; i < obstacles.size(); ++i)
      ws.obstacles.push_back(r.cell(obstacles[i], path + ".workspace.obstacles[" + std::to_string(i) + "]",
                                    ws.geometry.width, ws.geometry.height));
  }
  if (const YAML::Node pit = w["pit_stop"])
    ws.pit_stop = r.cell(pit, path + ".workspace.pit_stop", ws.geometry.width, ws.geometry.height);
  if (const YAML::Node stages = t["stages"])
  {
    if (!stages.IsSequence())
      r.fail(path + ".stages", shown(stages) + " is not a list of stage names");
    for (const auto& stage : stages)
      ws.stages.push_back(stage.as<std::string>());
  }
  if (const YAML::Node toys = t["toys"])
  {
    if (!toys.IsSequence())
      r.fail(path + ".toys", shown(toys) + " is not a list of {id, slot}");
    for (std::size_t i = 0; i < toys.size(); ++i)
    {
      const std::string tpath = path + ".toys[" + std::to_string(i) + "]";
      if (!toys[i].IsMap() || !toys[i]["id"] || !toys[i]["slot"])
        r.fail(tpath, "a toy needs id and slot");
      TeamToy toy;
      toy.id = toys[i]["id"].as<std::string>();
      toy.slot = r.whole(toys[i]["slot"], tpath + ".slot", 1);
      ws.toys.push_back(toy);
    }
  }
  std::sort(ws.obstacles.begin(), ws.obstacles.end());
  ws.obstacles.erase(std::unique(ws.obstacles.begin(), ws.obstacles.end()), ws.obstacles.end());

  std::map<std::string, double> radius;
  if (const YAML::Node types = root["robot_types"])
  {
    if (!types.IsMap())
      r.fail("robot_types", shown(types) + " is not a mapping of type names");
    for (const auto& entry : types)
    {
      const std::string name = entry.first.as<std::string>();
      double rad = kDefaultRadius;
      if (entry.second.IsMap() && entry.second["radius"])
        rad = r.number(entry.second["radius"], "robot_types." + name + ".radius");
      if (!(rad > 0.0))
        r.fail("robot_types." + name + ".radius", std::to_string(rad) + " must be a positive number of metres");
      radius[name] = rad;
      ws.max_robot_radius = std::max(ws.max_robot_radius, rad);
    }
  }
  if (const YAML::Node robots = t["robots"])
  {
    if (!robots.IsSequence())
      r.fail(path + ".robots", shown(robots) + " is not a list");
    for (std::size_t i = 0; i < robots.size(); ++i)
    {
      const std::string rpath = path + ".robots[" + std::to_string(i) + "]";
      const YAML::Node robot = robots[i];
      if (!robot.IsMap() || !robot["name"] || !robot["type"])
        r.fail(rpath, "a robot needs name and type");
      TeamRobot tr;
      tr.name = robot["name"].as<std::string>();
      tr.type = robot["type"].as<std::string>();
      const auto it = radius.find(tr.type);
      if (it == radius.end())
        r.fail(rpath + ".type", "'" + tr.type + "' is not one of robot_types");
      tr.radius = it->second;
      if (robot["start"])
        tr.start = r.cell(robot["start"], rpath + ".start", ws.geometry.width, ws.geometry.height);
      if (robot["hardware"])
        tr.hardware = robot["hardware"].as<std::string>();
      if (robot["tool"])
        tr.tool = robot["tool"].as<std::string>();
      if (robot["battery"])
        tr.battery = r.whole(robot["battery"], rpath + ".battery", 0);
      if (robot["tag"])
        tr.tag = r.whole(robot["tag"], rpath + ".tag", 0);
      ws.robots.push_back(tr);
    }
  }
  return ws;
}

TeamWorkspace loadTeamWorkspace(const std::string& path, const std::string& team)
{
  std::ifstream in(path);
  if (!in)
    throw WorkspaceError(path + ": cannot read the scenario file (missing or no permission)");
  std::stringstream text;
  text << in.rdbuf();
  return parseTeamWorkspace(text.str(), path, team);
}

KeptShare keepShare(const std::string* given, const factory_geometry::RunStore* store, const std::string& param)
{
  KeptShare out;
  if (given)
  {
    out.text = *given;
    if (store)
    {
      try
      {
        store->save(*given);
      }
      catch (const factory_geometry::RunStoreError& e)
      {
        out.warning = std::string(e.what()) + "; a restart of this node would find no share";
      }
    }
    return out;
  }
  std::string stored;
  try
  {
    if (store && store->load(stored))
    {
      out.text = stored;
      out.from_store = true;
      return out;
    }
  }
  catch (const factory_geometry::RunStoreError& e)
  {
    throw WorkspaceError(param + " is not set and the share kept for a restart cannot be read: " + e.what());
  }
  throw WorkspaceError(param + " is not set" +
                       (store ? " and no share is kept in " + store->path() + " for this run" : std::string()) +
                       "; give the team's share: `cogfactory view SCENARIO --team TEAM`");
}

}  // namespace factory_perception
