#include "factory_execution/execution_core.h"

#include <algorithm>
#include <cstdlib>
#include <tuple>

namespace factory_execution
{
namespace
{
const char kBorrowedPrefix[] = "borrowed:";
const size_t kBorrowedPrefixLen = sizeof(kBorrowedPrefix) - 1;

std::string stepWhere(int t, const std::string& robot)
{
  return "step " + std::to_string(t) + " " + robot + ": ";
}
}  // namespace

Cell makeCell(int x, int y)
{
  Cell c;
  c.x = x;
  c.y = y;
  return c;
}

bool adjacentOrSame(const Cell& a, const Cell& b)
{
  return std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
}

bool operator==(const Commitment& a, const Commitment& b)
{
  return a.kind == b.kind && a.robot_type == b.robot_type && a.count == b.count && a.step == b.step;
}

bool operator<(const Commitment& a, const Commitment& b)
{
  return std::tie(a.step, a.kind, a.robot_type, a.count) < std::tie(b.step, b.kind, b.robot_type, b.count);
}

std::string describe(const Commitment& c)
{
  return c.kind + " " + std::to_string(c.count) + " " + c.robot_type + " at step " + std::to_string(c.step);
}

namespace
{
bool sameAction(const PlanAction& a, const PlanAction& b)
{
  return a.t == b.t && a.robot == b.robot && a.action == b.action && a.to == b.to && a.tool == b.tool &&
         a.toy == b.toy && a.stage == b.stage && a.target == b.target && a.team == b.team;
}
}  // namespace

bool samePlan(const PlanData& a, const PlanData& b)
{
  if (a.makespan != b.makespan || a.actions.size() != b.actions.size() ||
      !compareCommitments(a.commitments, b.commitments).empty())
    return false;
  for (size_t i = 0; i < a.actions.size(); ++i)
    if (!sameAction(a.actions[i], b.actions[i]))
      return false;
  return true;
}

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

// ---------------------------------------------------------------- StepSchedule

StepSchedule::StepSchedule(const std::vector<PlanAction>& actions, int makespan) : makespan_(makespan)
{
  int last = makespan - 1;
  for (const auto& a : actions)
    last = std::max(last, a.t);
  steps_.resize(static_cast<size_t>(std::max(0, last + 1)));
  for (const auto& a : actions)
  {
    if (a.t >= 0)
      steps_[static_cast<size_t>(a.t)].push_back(a);
    else
      negative_.push_back(a);
  }
  for (auto& s : steps_)
    std::stable_sort(s.begin(), s.end(), [](const PlanAction& a, const PlanAction& b) { return a.robot < b.robot; });
}

std::string StepSchedule::validate() const
{
  if (makespan_ < 0)
    return "makespan " + std::to_string(makespan_) + " is negative";
  if (!negative_.empty())
    return stepWhere(negative_.front().t, negative_.front().robot) + "negative step";
  std::set<std::string> lent;
  for (size_t t = 0; t < steps_.size(); ++t)
  {
    std::set<std::string> seen;
    for (const auto& a : steps_[t])
    {
      const std::string where = stepWhere(static_cast<int>(t), a.robot);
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

std::vector<std::string> StepSchedule::taskRobots() const
{
  std::set<std::string> names;
  for (const auto& s : steps_)
    for (const auto& a : s)
      if (a.action != "lend")
        names.insert(a.robot);
  return std::vector<std::string>(names.begin(), names.end());
}

std::string validateReplan(const StepSchedule& s, int from_step)
{
  const std::string invalid = s.validate();
  if (!invalid.empty())
    return invalid;
  for (int t = 0; t < from_step && t < s.makespan(); ++t)
    if (!s.actionsAt(t).empty())
      return stepWhere(t, s.actionsAt(t).front().robot) + "action before the replan step " + std::to_string(from_step);
  if (s.makespan() < from_step)
    return "makespan " + std::to_string(s.makespan()) + " is before the replan step " + std::to_string(from_step);
  return "";
}

// ---------------------------------------------------------------- commitments

std::string checkCommitments(const StepSchedule& s, const std::vector<Commitment>& commitments,
                             const std::map<std::string, std::string>& robot_types,
                             const std::set<std::string>& arrived, int from_step)
{
  // Lends: the committed count per (step, type) against the lend actions done at that step.
  std::map<std::pair<int, std::string>, int> committed, done;
  std::map<int, int> committed_at;
  for (const auto& c : commitments)
    if (c.kind == "lend" && c.step >= from_step)
    {
      committed[{ c.step, c.robot_type }] += c.count;
      committed_at[c.step] += c.count;
    }
  const bool typed = !robot_types.empty();
  std::map<int, int> done_at;
  for (int t = from_step; t < s.makespan(); ++t)
    for (const auto& a : s.actionsAt(t))
    {
      if (a.action != "lend")
        continue;
      if (isBorrowedName(a.robot))
        return stepWhere(t, a.robot) + "lends a borrowed robot; only own robots are lent";
      if (!committed_at.count(t))
        return stepWhere(t, a.robot) + "lend without a commitment at that step";
      ++done_at[t];
      if (typed)
      {
        auto it = robot_types.find(a.robot);
        const std::string type = it == robot_types.end() ? "?" : it->second;
        if (!committed.count({ t, type }))
          return stepWhere(t, a.robot) + "lends a robot of type " + type + ", not a committed type";
        ++done[{ t, type }];
      }
    }
  for (const auto& c : commitments)
  {
    if (c.kind != "lend" || c.step < from_step)
      continue;
    const int want = typed ? committed[{ c.step, c.robot_type }] : committed_at[c.step];
    const int got = typed ? done[{ c.step, c.robot_type }] : done_at[c.step];
    if (got != want)
      return describe(c) + ": the plan lends " + std::to_string(got) + (typed ? " " + c.robot_type : std::string()) +
             " robot(s) at step " + std::to_string(c.step) + ", committed " + std::to_string(want);
  }
  // Borrows: borrowed:<type>:<k> that have not arrived come in the order of the commitments.
  std::map<std::string, std::vector<int>> arrivals;  // type -> arrival step of each robot, k order
  for (const auto& c : commitments)
    if (c.kind == "borrow")
      for (int i = 0; i < c.count; ++i)
        arrivals[c.robot_type].push_back(c.step);
  for (auto& kv : arrivals)
    std::sort(kv.second.begin(), kv.second.end());
  for (const auto& name : s.borrowedRobots())
  {
    if (arrived.count(name))
      continue;
    const std::string type = borrowedType(name);
    const int k = borrowedIndex(name);
    const auto it = arrivals.find(type);
    if (it == arrivals.end() || k > static_cast<int>(it->second.size()))
      return stepWhere(s.firstStep(name), name) + "no borrow commitment brings this robot (" +
             std::to_string(it == arrivals.end() ? 0 : it->second.size()) + " " + type + " committed)";
    const int arrive = it->second[static_cast<size_t>(k - 1)];
    if (s.firstStep(name) < arrive)
      return stepWhere(s.firstStep(name), name) + "acts before its arrival at step " + std::to_string(arrive) +
             " (borrow " + type + " at step " + std::to_string(arrive) + ")";
  }
  return "";
}

std::string compareCommitments(const std::vector<Commitment>& expected, const std::vector<Commitment>& got)
{
  std::vector<Commitment> a = expected, b = got;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::vector<Commitment> missing, extra;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(missing));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(extra));
  std::string out;
  for (const auto& c : missing)
    out += (out.empty() ? "" : "; ") + describe(c) + " is missing";
  for (const auto& c : extra)
    out += (out.empty() ? "" : "; ") + describe(c) + " is new";
  return out;
}

// ---------------------------------------------------------------- plan against cells and state

std::string PlanHit::describe() const
{
  if (!found)
    return "";
  if (passes)
    return robot + "'s diagonal move " + formatCell(from) + "->" + formatCell(to) + " at step " + std::to_string(step) +
           " passes " + formatCell(cell);
  return robot + " enters " + formatCell(cell) + " at step " + std::to_string(step);
}

PlanHit findOnPlan(const StepSchedule& s, int from_step, const std::map<std::string, Cell>& start,
                   const std::set<Cell>& cells, bool corners)
{
  PlanHit hit;
  if (cells.empty())
    return hit;
  std::map<std::string, Cell> at = start;
  for (int t = from_step; t < s.makespan(); ++t)
    for (const auto& a : s.actionsAt(t))
    {
      if (a.action != "move")
        continue;
      const auto own = start.find(a.robot);
      auto under = [&](const Cell& c) { return own != start.end() && own->second == c; };
      const auto prev = at.find(a.robot);
      if (cells.count(a.to) && !under(a.to))
      {
        hit.found = true;
        hit.robot = a.robot;
        hit.step = t;
        hit.cell = a.to;
        hit.to = a.to;
        if (prev != at.end())
          hit.from = prev->second;
        return hit;
      }
      if (corners && prev != at.end() && std::abs(prev->second.x - a.to.x) == 1 &&
          std::abs(prev->second.y - a.to.y) == 1)
      {
        for (const Cell& corner : { makeCell(prev->second.x, a.to.y), makeCell(a.to.x, prev->second.y) })
          if (cells.count(corner) && !under(corner))
          {
            hit.found = true;
            hit.passes = true;
            hit.robot = a.robot;
            hit.step = t;
            hit.cell = corner;
            hit.from = prev->second;
            hit.to = a.to;
            return hit;
          }
      }
      at[a.robot] = a.to;
    }
  return hit;
}

std::string checkAgainstState(const StepSchedule& s, int from_step, const std::map<std::string, Cell>& start)
{
  std::set<std::string> checked;
  for (int t = from_step; t < s.makespan(); ++t)
    for (const auto& a : s.actionsAt(t))
    {
      if (a.action != "move" || !checked.insert(a.robot).second)
        continue;
      const auto it = start.find(a.robot);
      if (it != start.end() && !adjacentOrSame(it->second, a.to))
        return stepWhere(t, a.robot) + "first move goes to " + formatCell(a.to) + ", not a neighbour of " +
               formatCell(it->second) + " where the robot is";
    }
  return "";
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

std::string BindingTable::planName(const std::string& robot) const
{
  for (const auto& kv : real_)
    if (kv.second == robot)
      return kv.first;
  return robot;
}

void BindingTable::restore(const std::map<std::string, std::string>& bindings)
{
  real_ = bindings;
  robots_.clear();
  for (const auto& kv : real_)
    robots_.insert(kv.second);
}

// ---------------------------------------------------------------- StepBarrier

void StepBarrier::start(int step, const std::vector<std::string>& robots)
{
  step_ = step;
  busy_ = std::set<std::string>(robots.begin(), robots.end());
  failure_.clear();
  failed_robot_.clear();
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
    failed_robot_ = robot;
  }
  return true;
}

// ---------------------------------------------------------------- state for replanning

void StateTracker::addRobot(const std::string& robot)
{
  entry(robot).added = true;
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
  e.added = true;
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

void StateTracker::remove(const std::string& robot)
{
  entry(robot).removed = true;
}

bool StateTracker::present(const std::string& robot) const
{
  auto it = robots_.find(robot);
  return it != robots_.end() && it->second.added && !it->second.lent && !it->second.removed;
}

bool StateTracker::cell(const std::string& robot, Cell& out) const
{
  auto it = robots_.find(robot);
  if (it == robots_.end() || !it->second.cell_known)
    return false;
  out = it->second.cell;
  return true;
}

std::vector<RobotSnapshot> StateTracker::robots() const
{
  std::vector<RobotSnapshot> out;
  for (const auto& kv : robots_)
  {
    if (!present(kv.first))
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

void StateTracker::restore(const std::map<std::string, Entry>& entries, const std::vector<std::string>& done)
{
  robots_ = entries;
  done_ = done;
}

std::map<std::string, Cell> StateTracker::cells() const
{
  std::map<std::string, Cell> out;
  for (const auto& kv : robots_)
    if (present(kv.first) && kv.second.cell_known)
      out[kv.first] = kv.second.cell;
  return out;
}

StepFailure classifyFailedStep(int step, const std::vector<PlanAction>& actions, const std::set<std::string>& ok,
                               const std::set<std::string>& blocked_robots)
{
  StepFailure f;
  f.step = step;
  for (const auto& a : actions)
  {
    if (a.action == "lend" || ok.count(a.robot))
      f.succeeded.push_back(a);
    else if (a.action == "move" && blocked_robots.count(a.robot))
      f.blocked.push_back(a.to);
  }
  return f;
}

}  // namespace factory_execution
