#include "factory_drivers/task.h"

#include <sstream>

namespace factory_drivers
{
const char* resultCodeName(ResultCode code)
{
  switch (code)
  {
    case ResultCode::OK: return "OK";
    case ResultCode::TIMEOUT: return "TIMEOUT";
    case ResultCode::STALLED: return "STALLED";
    case ResultCode::LINK_LOST: return "LINK_LOST";
    case ResultCode::LOW_BATTERY: return "LOW_BATTERY";
    case ResultCode::PREEMPTED: return "PREEMPTED";
    case ResultCode::INVALID_GOAL: return "INVALID_GOAL";
    case ResultCode::HARDWARE_ERROR: return "HARDWARE_ERROR";
  }
  return "?";
}

const char* taskKindName(Task::Kind kind)
{
  switch (kind)
  {
    case Task::Kind::MOVE: return "move";
    case Task::Kind::CHANGE_TOOL: return "change_tool";
    case Task::Kind::PROCESS: return "process";
    case Task::Kind::CHARGE: return "charge";
    case Task::Kind::STOP: return "stop";
  }
  return "?";
}

bool parseTaskKind(const std::string& name, Task::Kind& kind)
{
  for (Task::Kind k :
       { Task::Kind::MOVE, Task::Kind::CHANGE_TOOL, Task::Kind::PROCESS, Task::Kind::CHARGE, Task::Kind::STOP })
    if (name == taskKindName(k))
    {
      kind = k;
      return true;
    }
  return false;
}

std::string describeTask(const Task& t)
{
  std::ostringstream os;
  switch (t.kind)
  {
    case Task::Kind::MOVE:
      os << "move to " << factory_geometry::formatCell(t.cell);
      if (!t.team.empty())
        os << " of " << t.team;
      break;
    case Task::Kind::CHANGE_TOOL: os << "change_tool " << t.tool; break;
    case Task::Kind::PROCESS: os << "process " << t.toy << "/" << t.stage; break;
    case Task::Kind::CHARGE: os << "charge " << t.target; break;
    case Task::Kind::STOP: os << "stop"; break;
  }
  return os.str();
}

}  // namespace factory_drivers
