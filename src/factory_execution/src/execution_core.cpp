#include "factory_execution/execution_core.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace factory_execution
{
namespace
{
const char kBorrowedPrefix[] = "borrowed:";
const size_t kBorrowedPrefixLen = sizeof(kBorrowedPrefix) - 1;
}  // namespace

bool isBorrowedName(const std::string& name)
{
  return borrowedIndex(name) > 0;
}

std::string borrowedType(const std::string& name)
{
  if (name.compare(0, kBorrowedPrefixLen, kBorrowedPrefix) != 0)
    return "";
  const size_t colon = name.rfind(':');
  if (colon == std::string::npos || colon < kBorrowedPrefixLen + 1)
    return "";
  return name.substr(kBorrowedPrefixLen, colon - kBorrowedPrefixLen);
}

int borrowedIndex(const std::string& name)
{
  if (borrowedType(name).empty())
    return 0;
  const std::string k = name.substr(name.rfind(':') + 1);
  if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos)
    return 0;
  return std::atoi(k.c_str());
}

std::string formatCell(const Cell& c)
{
  return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + ")";
}

// ---------------------------------------------------------------- StepSchedule

StepSchedule::StepSchedule(const std::vector<PlanAction>& actions, int makespan) : makespan_(makespan)
{
  int last = makespan - 1;
  for (const auto& a : actions)
    last = std::max(last, a.t);
  steps_.resize(static_cast<size_t>(std::max(0, last + 1)));
  for (const auto& a : actions)
    if (a.t >= 0)
      steps_[static_cast<size_t>(a.t)].push_back(a);
  for (auto& s : steps_)
    std::stable_sort(s.begin(), s.end(), [](const PlanAction& a, const PlanAction& b) { return a.robot < b.robot; });
  // Negative steps are kept aside only for validate().
  for (const auto& a : actions)
    if (a.t < 0)
      empty_.push_back(a);
}

std::string StepSchedule::validate() const
{
  if (makespan_ < 0)
    return "makespan " + std::to_string(makespan_) + " is negative";
  if (!empty_.empty())
    return "step " + std::to_string(empty_.front().t) + " " + empty_.front().robot + ": negative step";
  std::set<std::string> lent;
  for (size_t t = 0; t < steps_.size(); ++t)
  {
    std::set<std::string> seen;
    for (const auto& a : steps_[t])
    {
      const std::string where = "step " + std::to_string(t) + " " + a.robot + ": ";
      if (static_cast<int>(t) >= makespan_)
        return where + a.action + " at or after the makespan " + std::to_string(makespan_);
      if (!seen.insert(a.robot).second)
        return where + "two actions in one step; a robot does at most one action per step";
      if (lent.count(a.robot))
        return where + a.action + " after the robot was lent";
      if (a.robot.empty())
        return where + "action without a robot";
    }
    for (const auto& a : steps_[t])
      if (a.action == "lend")
        lent.insert(a.robot);
  }
  return "";
}

const std::vector<PlanAction>& StepSchedule::actionsAt(int t) const
{
  static const std::vector<PlanAction> none;
  if (t < 0 || static_cast<size_t>(t) >= steps_.size())
    return none;
  return steps_[static_cast<size_t>(t)];
}

std::vector<std::string> StepSchedule::robots() const
{
  std::set<std::string> names;
  for (const auto& s : steps_)
    for (const auto& a : s)
      names.insert(a.robot);
  return std::vector<std::string>(names.begin(), names.end());
}

std::vector<std::string> StepSchedule::borrowedRobots() const
{
  std::vector<std::string> out;
  for (const auto& s : steps_)
    for (const auto& a : s)
      if (isBorrowedName(a.robot) && std::find(out.begin(), out.end(), a.robot) == out.end())
        out.push_back(a.robot);
  return out;
}

int StepSchedule::firstStep(const std::string& robot) const
{
  for (size_t t = 0; t < steps_.size(); ++t)
    for (const auto& a : steps_[t])
      if (a.robot == robot)
        return static_cast<int>(t);
  return -1;
}

// ---------------------------------------------------------------- BindingTable

std::string BindingTable::bind(const std::vector<std::string>& expected, const std::string& borrowed_as,
                               const std::string& robot_type, const std::string& robot, std::string& error)
{
  error.clear();
  if (robots_.count(robot))
  {
    for (const auto& kv : real_)
      if (kv.second == robot)
        return kv.first;  // the same arrival seen twice
  }
  std::string name = borrowed_as;
  if (!name.empty())
  {
    if (std::find(expected.begin(), expected.end(), name) == expected.end())
    {
      error = robot + " arrived as " + name + ", which the plan does not use";
      return "";
    }
    if (isBound(name))
    {
      error = robot + " arrived as " + name + ", already bound to " + real_.at(name);
      return "";
    }
  }
  else
  {
    // Arrival order: the lowest k of the type that is still unbound.
    int best = 0;
    for (const auto& e : expected)
    {
      if (isBound(e) || (!robot_type.empty() && borrowedType(e) != robot_type))
        continue;
      const int k = borrowedIndex(e);
      if (k > 0 && (best == 0 || k < best))
      {
        best = k;
        name = e;
      }
    }
    if (name.empty())
    {
      error = robot + " (" + (robot_type.empty() ? std::string("unknown type") : robot_type) +
              ") arrived, but no borrowed robot of that type is waiting to be bound";
      return "";
    }
  }
  real_[name] = robot;
  robots_.insert(robot);
  return name;
}

std::string BindingTable::resolve(const std::string& name) const
{
  auto it = real_.find(name);
  return it == real_.end() ? name : it->second;
}

// ---------------------------------------------------------------- StepBarrier

void StepBarrier::start(int step, const std::vector<std::string>& robots)
{
  step_ = step;
  busy_ = std::set<std::string>(robots.begin(), robots.end());
  failure_.clear();
}

bool StepBarrier::finish(const std::string& robot, bool success, const std::string& reason)
{
  if (!busy_.erase(robot))
    return false;
  if (!success && failure_.empty())
  {
    // Drivers often name the robot themselves: do not say it twice.
    const std::string prefix = robot + ": ";
    failure_ = reason.compare(0, prefix.size(), prefix) == 0 ? reason : prefix + reason;
  }
  return true;
}

// ---------------------------------------------------------------- deviations

void WorkspaceFrame::centre(const Cell& c, double& x, double& y) const
{
  const double lx = (c.x - 0.5) * cell_size, ly = (c.y - 0.5) * cell_size;
  x = origin_x + std::cos(origin_yaw) * lx - std::sin(origin_yaw) * ly;
  y = origin_y + std::sin(origin_yaw) * lx + std::cos(origin_yaw) * ly;
}

Cell WorkspaceFrame::cellAt(double x, double y) const
{
  const double dx = x - origin_x, dy = y - origin_y;
  const double lx = std::cos(origin_yaw) * dx + std::sin(origin_yaw) * dy;
  const double ly = -std::sin(origin_yaw) * dx + std::cos(origin_yaw) * dy;
  Cell c;
  c.x = static_cast<int>(std::floor(lx / cell_size)) + 1;
  c.y = static_cast<int>(std::floor(ly / cell_size)) + 1;
  return c;
}

bool DeviationDetector::expected(const std::string& robot, Cell& c) const
{
  auto it = expected_.find(robot);
  if (it == expected_.end())
    return false;
  c = it->second;
  return true;
}

void DeviationDetector::apply(const std::vector<PlanAction>& actions)
{
  for (const auto& a : actions)
  {
    if (a.action == "move")
      setExpected(a.robot, a.to);
    else if (a.action == "lend")
      forget(a.robot);
  }
}

bool DeviationDetector::check(const std::string& robot, double x, double y, Deviation& out) const
{
  Cell c;
  if (!expected(robot, c))
    return false;
  double cx, cy;
  frame_.centre(c, cx, cy);
  const double d = std::hypot(x - cx, y - cy);
  if (d <= tolerance_m_)
    return false;
  out.robot = robot;
  out.expected = c;
  out.distance_m = d;
  return true;
}

// ---------------------------------------------------------------- state for replanning

void StateTracker::addRobot(const std::string& robot)
{
  entry(robot);
}

void StateTracker::setCell(const std::string& robot, const Cell& c)
{
  Entry& e = entry(robot);
  e.cell = c;
  e.cell_known = true;
}

void StateTracker::setCapacity(const std::string& robot, int capacity)
{
  entry(robot).capacity = capacity;
}

void StateTracker::apply(const PlanAction& a)
{
  Entry& e = entry(a.robot);
  if (a.action == "move")
  {
    e.cell = a.to;
    e.cell_known = true;
    ++e.used;
  }
  else if (a.action == "change_tool")
  {
    e.tool = a.tool.empty() ? "none" : a.tool;
    ++e.used;
  }
  else if (a.action == "process")
  {
    const std::string d = a.toy + ":" + a.stage;
    if (std::find(done_.begin(), done_.end(), d) == done_.end())
      done_.push_back(d);
    ++e.used;
  }
  else if (a.action == "charge")
  {
    if (!a.target.empty())
      entry(a.target).used = 0;
  }
  else if (a.action == "lend")
    e.lent = true;
}

void StateTracker::apply(const std::vector<PlanAction>& actions)
{
  for (const auto& a : actions)
    apply(a);
}

bool StateTracker::present(const std::string& robot) const
{
  auto it = robots_.find(robot);
  return it != robots_.end() && !it->second.lent;
}

std::vector<RobotSnapshot> StateTracker::robots() const
{
  std::vector<RobotSnapshot> out;
  for (const auto& kv : robots_)
  {
    if (kv.second.lent)
      continue;
    RobotSnapshot s;
    s.robot = kv.first;
    s.cell = kv.second.cell;
    s.cell_known = kv.second.cell_known;
    s.tool = kv.second.tool;
    s.battery = kv.second.capacity < 0 ? -1 : std::max(0, kv.second.capacity - kv.second.used);
    out.push_back(s);
  }
  return out;
}

StepFailure classifyFailedStep(int step, const std::vector<PlanAction>& actions, const std::set<std::string>& ok)
{
  StepFailure f;
  f.step = step;
  for (const auto& a : actions)
  {
    if (a.action == "lend" || ok.count(a.robot))
      f.succeeded.push_back(a);
    else if (a.action == "move")
      f.blocked.push_back(a.to);
  }
  return f;
}

std::string validateReplan(const StepSchedule& s, int from_step)
{
  const std::string invalid = s.validate();
  if (!invalid.empty())
    return invalid;
  for (int t = 0; t < from_step && t < s.makespan(); ++t)
    if (!s.actionsAt(t).empty())
      return "step " + std::to_string(t) + ": " + s.actionsAt(t).front().robot + ": action before the replan step " +
             std::to_string(from_step);
  if (s.makespan() < from_step)
    return "makespan " + std::to_string(s.makespan()) + " is before the replan step " + std::to_string(from_step);
  return "";
}

}  // namespace factory_execution
