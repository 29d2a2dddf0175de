// A team's workspace as perception needs it (the obstacle detector, AprilTag localisation and
// the AR view), read from a scenario file or from the team's share (`cogfactory view SCENARIO
// --team TEAM`, the `~scenario_yaml` of team nodes).
// ROS-free. The full scenario rules are checked by `cogfactory check-scenario`; this reader
// checks the keys it uses and names the file, the YAML path and what was found.
#ifndef FACTORY_PERCEPTION_TEAM_WORKSPACE_H
#define FACTORY_PERCEPTION_TEAM_WORKSPACE_H

#include <factory_geometry/run_store.h>
#include <factory_geometry/workspace_geometry.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace factory_perception
{
class WorkspaceError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct TeamRobot
{
  std::string name;
  std::string type;
  double radius = 0.15;  // [m] footprint radius of its type (scenario default 0.15)
  factory_geometry::Cell start;
  std::string hardware;       // youbot | nxt | mock; empty if not given
  std::string tool = "none";  // tool at the start
  int battery = -1;           // -1: no battery model
  int tag = -1;               // AprilTag id; -1: none
};

struct TeamToy
{
  std::string id;
  int slot = 0;  // line position north of cell (slot, H)
};

struct TeamWorkspace
{
  std::string team;
  factory_geometry::WorkspaceGeometry geometry;   // width, height, cell size, origin in map
  std::vector<factory_geometry::Cell> obstacles;  // static, from the scenario
  std::vector<TeamRobot> robots;
  factory_geometry::Cell pit_stop;
  std::vector<std::string> stages;  // in the order every toy passes them
  std::vector<TeamToy> toys;
  double max_robot_radius = 0.15;  // [m] over the scenario's robot types, for robots of other teams

  // [m] extent of the grid in the workspace frame.
  double widthM() const;
  double heightM() const;
};

// `source` names the text in errors (a file name or "~scenario_yaml"). An empty `team` takes
// the only team of a share. Throws WorkspaceError.
TeamWorkspace parseTeamWorkspace(const std::string& yaml_text, const std::string& source, const std::string& team);

// The team's share for a node that deletes its `~scenario_yaml` once read (docs/security.md) and
// is restarted by launch `respawn`, which does not set the parameter again. `given`: the
// parameter's text, null when it is not set. With it, the text is kept in the node's run store
// (0600, keyed by the run: docs/reliability.md) and returned; without it, the text a previous
// process of this node kept in this run is returned and `from_store` set. `warning`: the store
// could not be written (a restart would then find no share). Throws WorkspaceError naming the
// parameter and the store when there is neither.
struct KeptShare
{
  std::string text;
  bool from_store = false;
  std::string warning;
};
KeptShare keepShare(const std::string* given, const factory_geometry::RunStore* store, const std::string& param);
TeamWorkspace loadTeamWorkspace(const std::string& path, const std::string& team);

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TEAM_WORKSPACE_H
