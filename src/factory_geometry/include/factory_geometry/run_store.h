// RunStore: what a C++ node keeps so that a restart of it (launch `respawn`) resumes the run it
// was part of: one file per node and run, on the node's own computer. The C++ twin of
// factory_planning.run_store (same folder, modes and run key; see docs/reliability.md), here
// because factory_geometry is the one library every C++ node of the project links. ROS-free:
// the node gives the root ($ROS_HOME/cogfactory/run_state), the run id (the master's /run_id)
// and its name.
//
// Why a file and not the parameter server or a latched topic: what a team node keeps (its share
// of the scenario, its progress) is the team's own (docs/security.md); every process of the
// graph can read a parameter or a topic, and a latched topic dies with its publisher. The file is
// 0600 in a 0700 folder named by the run, so a node of a later run never reads it.
#ifndef FACTORY_GEOMETRY_RUN_STORE_H
#define FACTORY_GEOMETRY_RUN_STORE_H

#include <cstddef>
#include <stdexcept>
#include <string>

namespace factory_geometry
{
// A state file that cannot be written or read (one line naming the file).
class RunStoreError : public std::runtime_error
{
public:
  explicit RunStoreError(const std::string& what) : std::runtime_error(what) {}
};

class RunStore
{
public:
  static constexpr std::size_t kMaxBytes = 16 * 1024 * 1024;  // a larger state file is not read
  static constexpr double kStaleS = 7 * 24 * 3600.0;          // [s] run folders older than this are removed

  // Creates <root>/<run_id>/ (0700) and removes run folders older than kStaleS. `node` is the
  // node's full name (/team1/executor -> team1_executor.<suffix>). Throws RunStoreError (no run
  // id, a folder that cannot be made).
  RunStore(const std::string& root, const std::string& run_id, const std::string& node,
           const std::string& suffix = "yaml");

  // Atomically (a temp file in the folder, then rename): a reader sees the old state or the new
  // one, never half of it. Throws RunStoreError.
  void save(const std::string& text) const;
  // The state a previous process of this node saved in this run: false if there is none. Throws
  // RunStoreError if the file cannot be read or is larger than kMaxBytes.
  bool load(std::string& text) const;
  // Removes the file (no error if there is none).
  void clear() const;

  const std::string& path() const { return path_; }
  const std::string& folder() const { return folder_; }

private:
  std::string folder_, path_;
};

// $ROS_HOME/cogfactory/run_state, or ~/.ros/cogfactory/run_state (ROS_HOME's default).
std::string defaultRunStoreRoot();

}  // namespace factory_geometry

#endif  // FACTORY_GEOMETRY_RUN_STORE_H
