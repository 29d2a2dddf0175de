#include "factory_execution/executor_progress.h"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>

namespace factory_execution
{
namespace
{
const char* const kChecksumKey = "checksum: ";

// FNV-1a, 64 bit: enough to tell a truncated or damaged file from a whole one.
std::string checksum(const std::string& text)
{
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text)
  {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void emitCell(YAML::Emitter& y, const Cell& c)
{
  y << YAML::Flow << YAML::BeginSeq << c.x << c.y << YAML::EndSeq;
}

void emitCells(YAML::Emitter& y, const std::vector<Cell>& cells)
{
  y << YAML::Flow << YAML::BeginSeq;
  for (const auto& c : cells)
    emitCell(y, c);
  y << YAML::EndSeq;
}

void emitCommitments(YAML::Emitter& y, const std::vector<Commitment>& cs)
{
  y << YAML::BeginSeq;
  for (const auto& c : cs)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << c.kind << YAML::Key << "robot_type"
      << YAML::Value << c.robot_type << YAML::Key << "count" << YAML::Value << c.count << YAML::Key << "step"
      << YAML::Value << c.step << YAML::EndMap;
  y << YAML::EndSeq;
}

void emitStringMap(YAML::Emitter& y, const std::map<std::string, std::string>& m)
{
  y << YAML::BeginMap;
  for (const auto& kv : m)
    y << YAML::Key << kv.first << YAML::Value << YAML::DoubleQuoted << kv.second;
  y << YAML::EndMap;
}

// Field access with the field's path in the message.
class Reader
{
public:
  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& path) const
  {
    if (!n.IsMap() || !n[key])
      throw std::runtime_error(path + key + " is missing");
    return n[key];
  }
  template <typename T>
  T get(const YAML::Node& n, const std::string& key, const std::string& path) const
  {
    const YAML::Node v = need(n, key, path);
    try
    {
      return v.as<T>();
    }
    catch (const YAML::Exception&)
    {
      throw std::runtime_error(path + key + " has the wrong type");
    }
  }
  Cell cell(const YAML::Node& n, const std::string& path) const
  {
    if (!n.IsSequence() || n.size() != 2)
      throw std::runtime_error(path + " must be [x, y]");
    try
    {
      return makeCell(n[0].as<int>(), n[1].as<int>());
    }
    catch (const YAML::Exception&)
    {
      throw std::runtime_error(path + " must be [x, y] of integers");
    }
  }
  std::vector<Cell> cells(const YAML::Node& n, const std::string& key, const std::string& path) const
  {
    const YAML::Node v = need(n, key, path);
    if (!v.IsSequence())
      throw std::runtime_error(path + key + " must be a list of cells");
    std::vector<Cell> out;
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(cell(v[i], path + key + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<Commitment> commitments(const YAML::Node& n, const std::string& key, const std::string& path) const
  {
    const YAML::Node v = need(n, key, path);
    if (!v.IsSequence())
      throw std::runtime_error(path + key + " must be a list");
    std::vector<Commitment> out;
    for (size_t i = 0; i < v.size(); ++i)
    {
      const std::string p = path + key + "[" + std::to_string(i) + "].";
      Commitment c;
      c.kind = get<std::string>(v[i], "kind", p);
      c.robot_type = get<std::string>(v[i], "robot_type", p);
      c.count = get<int>(v[i], "count", p);
      c.step = get<int>(v[i], "step", p);
      out.push_back(c);
    }
    return out;
  }
  std::map<std::string, std::string> stringMap(const YAML::Node& n, const std::string& key,
                                               const std::string& path) const
  {
    const YAML::Node v = need(n, key, path);
    if (!v.IsMap())
      throw std::runtime_error(path + key + " must be a map");
    std::map<std::string, std::string> out;
    for (const auto& kv : v)
    {
      try
      {
        out[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
      catch (const YAML::Exception&)
      {
        throw std::runtime_error(path + key + " must map names to strings");
      }
    }
    return out;
  }
};
}  // namespace

namespace
{
std::string withChecksum(const std::string& yaml)
{
  const std::string body = yaml + "\n";
  return body + kChecksumKey + checksum(body) + "\n";
}

// The YAML before the checksum line, or an error.
std::string checkedBody(const std::string& text, const std::string& where, std::string& body)
{
  const std::string key = std::string("\n") + kChecksumKey;
  const size_t at = text.rfind(key);
  if (at == std::string::npos)
    return where + ": no checksum line at the end (truncated?); not resumed from it";
  body = text.substr(0, at + 1);
  std::string sum = text.substr(at + key.size());
  while (!sum.empty() && (sum.back() == '\n' || sum.back() == '\r' || sum.back() == ' '))
    sum.pop_back();
  if (sum != checksum(body))
    return where + ": checksum " + sum.substr(0, 16) + " does not match its content (" + checksum(body) +
           "): damaged or cut short; not resumed from it";
  return "";
}
}  // namespace

std::string formatTransferNotes(const std::vector<TransferNote>& notes)
{
  YAML::Emitter y;
  y << YAML::BeginSeq;
  for (const auto& n : notes)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "event" << YAML::Value
      << (n.arrived ? "robot_arrived" : "transfer_out") << YAML::Key << "robot" << YAML::Value << n.robot << YAML::Key
      << "robot_type" << YAML::Value << YAML::DoubleQuoted << n.robot_type << YAML::Key << "from_team" << YAML::Value
      << YAML::DoubleQuoted << n.from_team << YAML::Key << "borrowed_as" << YAML::Value << YAML::DoubleQuoted
      << n.borrowed_as << YAML::Key << "step" << YAML::Value << n.step << YAML::EndMap;
  y << YAML::EndSeq;
  return withChecksum(y.c_str());
}

std::string parseTransferNotes(const std::string& text, const std::string& where, std::vector<TransferNote>& out)
{
  std::string body;
  std::string error = checkedBody(text, where, body);
  if (!error.empty())
    return error;
  const Reader r{};
  std::vector<TransferNote> notes;
  try
  {
    const YAML::Node root = YAML::Load(body);
    if (!root.IsSequence())
      return where + ": not a list of transfer events";
    for (size_t i = 0; i < root.size(); ++i)
    {
      const std::string path = "[" + std::to_string(i) + "].";
      TransferNote n;
      const std::string event = r.get<std::string>(root[i], "event", path);
      if (event != "robot_arrived" && event != "transfer_out")
        return where + ": " + path + "event '" + event + "' is not one of robot_arrived, transfer_out";
      n.arrived = event == "robot_arrived";
      n.robot = r.get<std::string>(root[i], "robot", path);
      n.robot_type = r.get<std::string>(root[i], "robot_type", path);
      n.from_team = r.get<std::string>(root[i], "from_team", path);
      n.borrowed_as = r.get<std::string>(root[i], "borrowed_as", path);
      n.step = r.get<int>(root[i], "step", path);
      notes.push_back(n);
    }
  }
  catch (const YAML::Exception& e)
  {
    return where + ": " + e.msg;
  }
  catch (const std::runtime_error& e)
  {
    return where + ": " + e.what();
  }
  out = notes;
  return "";
}

std::string formatProgress(const ExecutorProgress& p)
{
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "version" << YAML::Value << p.version;
  y << YAML::Key << "run_id" << YAML::Value << YAML::DoubleQuoted << p.run_id;
  y << YAML::Key << "team" << YAML::Value << YAML::DoubleQuoted << p.team;
  y << YAML::Key << "step" << YAML::Value << p.step;
  y << YAML::Key << "steps_done" << YAML::Value << p.steps_done;
  y << YAML::Key << "replans" << YAML::Value << p.replans;
  y << YAML::Key << "ended" << YAML::Value << YAML::DoubleQuoted << p.ended;
  y << YAML::Key << "end_detail" << YAML::Value << YAML::DoubleQuoted << p.end_detail;
  y << YAML::Key << "end_cause" << YAML::Value << YAML::DoubleQuoted << p.end_cause;
  y << YAML::Key << "end_robots" << YAML::Value << YAML::Flow << p.end_robots;
  y << YAML::Key << "plan" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "stamp_ns" << YAML::Value << p.plan.stamp_ns;
  y << YAML::Key << "assignment_ns" << YAML::Value << p.plan.assignment_ns;
  y << YAML::Key << "makespan" << YAML::Value << p.plan.makespan;
  y << YAML::Key << "commitments" << YAML::Value;
  emitCommitments(y, p.plan.commitments);
  y << YAML::Key << "robot_types" << YAML::Value;
  emitStringMap(y, p.plan.robot_types);
  y << YAML::Key << "actions" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : p.plan.actions)
  {
    y << YAML::Flow << YAML::BeginMap;
    y << YAML::Key << "t" << YAML::Value << a.t;
    y << YAML::Key << "robot" << YAML::Value << a.robot;
    y << YAML::Key << "action" << YAML::Value << a.action;
    y << YAML::Key << "to" << YAML::Value;
    emitCell(y, a.to);
    y << YAML::Key << "tool" << YAML::Value << YAML::DoubleQuoted << a.tool;
    y << YAML::Key << "toy" << YAML::Value << YAML::DoubleQuoted << a.toy;
    y << YAML::Key << "stage" << YAML::Value << YAML::DoubleQuoted << a.stage;
    y << YAML::Key << "target" << YAML::Value << YAML::DoubleQuoted << a.target;
    y << YAML::Key << "team" << YAML::Value << YAML::DoubleQuoted << a.team;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  y << YAML::Key << "commitments" << YAML::Value;
  emitCommitments(y, p.commitments);
  y << YAML::Key << "robot_types" << YAML::Value;
  emitStringMap(y, p.robot_types);
  y << YAML::Key << "robots" << YAML::Value << YAML::BeginMap;
  for (const auto& kv : p.robots)
  {
    const StateTracker::Entry& e = kv.second;
    y << YAML::Key << kv.first << YAML::Value << YAML::Flow << YAML::BeginMap;
    y << YAML::Key << "cell" << YAML::Value;
    emitCell(y, e.cell);
    y << YAML::Key << "cell_known" << YAML::Value << e.cell_known;
    y << YAML::Key << "tool" << YAML::Value << YAML::DoubleQuoted << e.tool;
    y << YAML::Key << "used" << YAML::Value << e.used;
    y << YAML::Key << "capacity" << YAML::Value << e.capacity;
    y << YAML::Key << "added" << YAML::Value << e.added;
    y << YAML::Key << "lent" << YAML::Value << e.lent;
    y << YAML::Key << "removed" << YAML::Value << e.removed;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  y << YAML::Key << "done" << YAML::Value << YAML::Flow << p.done;
  y << YAML::Key << "bindings" << YAML::Value;
  emitStringMap(y, p.bindings);
  y << YAML::Key << "lends" << YAML::Value << YAML::BeginSeq;
  for (const auto& l : p.lends)
    y << YAML::Flow << YAML::BeginSeq << l.first << l.second << YAML::EndSeq;
  y << YAML::EndSeq;
  y << YAML::Key << "on_the_way" << YAML::Value << YAML::BeginMap;
  for (const auto& kv : p.on_the_way)
    y << YAML::Key << kv.first << YAML::Value << YAML::Flow << YAML::BeginSeq << kv.second.robot << kv.second.from_team
      << kv.second.step << YAML::EndSeq;
  y << YAML::EndMap;
  y << YAML::Key << "given_up" << YAML::Value << YAML::Flow
    << std::vector<std::string>(p.given_up.begin(), p.given_up.end());
  y << YAML::Key << "dropped" << YAML::Value;
  emitStringMap(y, p.dropped);
  y << YAML::Key << "blocked" << YAML::Value;
  emitCells(y, p.blocked);
  y << YAML::Key << "dropped_cells" << YAML::Value;
  emitCells(y, p.dropped_cells);
  y << YAML::Key << "history" << YAML::Value << YAML::DoubleQuoted << p.history;
  if (p.hold.holding)
  {
    y << YAML::Key << "hold" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "why" << YAML::Value << YAML::DoubleQuoted << p.hold.why;
    y << YAML::Key << "reported" << YAML::Value;
    emitCommitments(y, p.hold.reported);
    y << YAML::Key << "queued" << YAML::Value << p.hold.queued;
    y << YAML::Key << "mediator_status_ns" << YAML::Value << p.hold.mediator_status_ns;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  return withChecksum(y.c_str());
}

std::string parseProgress(const std::string& text, const std::string& where, ExecutorProgress& out)
{
  // The checksum line is the last thing written: without it the file was cut short.
  std::string body;
  const std::string bad = checkedBody(text, where, body);
  if (!bad.empty())
    return bad;
  YAML::Node root;
  try
  {
    root = YAML::Load(body);
  }
  catch (const YAML::Exception& e)
  {
    return where + ": not YAML (" + e.msg + ")";
  }
  if (!root.IsMap())
    return where + ": not a map of the executor's progress";
  const Reader r{};
  ExecutorProgress p;
  try
  {
    p.version = r.get<int>(root, "version", "");
    if (p.version != ExecutorProgress().version)
      return where + ": version " + std::to_string(p.version) + " is not " +
             std::to_string(ExecutorProgress().version) + " (written by another release)";
    p.run_id = r.get<std::string>(root, "run_id", "");
    p.team = r.get<std::string>(root, "team", "");
    p.step = r.get<int>(root, "step", "");
    p.steps_done = r.get<int>(root, "steps_done", "");
    p.replans = r.get<int>(root, "replans", "");
    p.ended = r.get<std::string>(root, "ended", "");
    p.end_detail = r.get<std::string>(root, "end_detail", "");
    p.end_cause = r.get<std::string>(root, "end_cause", "");
    p.end_robots = r.get<std::vector<std::string>>(root, "end_robots", "");
    const YAML::Node plan = r.need(root, "plan", "");
    p.plan.stamp_ns = r.get<long long>(plan, "stamp_ns", "plan.");
    p.plan.assignment_ns = r.get<long long>(plan, "assignment_ns", "plan.");
    p.plan.makespan = r.get<int>(plan, "makespan", "plan.");
    p.plan.commitments = r.commitments(plan, "commitments", "plan.");
    p.plan.robot_types = r.stringMap(plan, "robot_types", "plan.");
    const YAML::Node actions = r.need(plan, "actions", "plan.");
    if (!actions.IsSequence())
      return where + ": plan.actions must be a list";
    for (size_t i = 0; i < actions.size(); ++i)
    {
      const std::string path = "plan.actions[" + std::to_string(i) + "].";
      PlanAction a;
      a.t = r.get<int>(actions[i], "t", path);
      a.robot = r.get<std::string>(actions[i], "robot", path);
      a.action = r.get<std::string>(actions[i], "action", path);
      a.to = r.cell(r.need(actions[i], "to", path), path + "to");
      a.tool = r.get<std::string>(actions[i], "tool", path);
      a.toy = r.get<std::string>(actions[i], "toy", path);
      a.stage = r.get<std::string>(actions[i], "stage", path);
      a.target = r.get<std::string>(actions[i], "target", path);
      a.team = r.get<std::string>(actions[i], "team", path);
      p.plan.actions.push_back(a);
    }
    p.commitments = r.commitments(root, "commitments", "");
    p.robot_types = r.stringMap(root, "robot_types", "");
    const YAML::Node robots = r.need(root, "robots", "");
    if (!robots.IsMap())
      return where + ": robots must be a map";
    for (const auto& kv : robots)
    {
      const std::string name = kv.first.as<std::string>();
      const std::string path = "robots." + name + ".";
      StateTracker::Entry e;
      e.cell = r.cell(r.need(kv.second, "cell", path), path + "cell");
      e.cell_known = r.get<bool>(kv.second, "cell_known", path);
      e.tool = r.get<std::string>(kv.second, "tool", path);
      e.used = r.get<int>(kv.second, "used", path);
      e.capacity = r.get<int>(kv.second, "capacity", path);
      e.added = r.get<bool>(kv.second, "added", path);
      e.lent = r.get<bool>(kv.second, "lent", path);
      e.removed = r.get<bool>(kv.second, "removed", path);
      p.robots[name] = e;
    }
    p.done = r.get<std::vector<std::string>>(root, "done", "");
    p.bindings = r.stringMap(root, "bindings", "");
    const YAML::Node lends = r.need(root, "lends", "");
    if (!lends.IsSequence())
      return where + ": lends must be a list of [robot, step]";
    for (size_t i = 0; i < lends.size(); ++i)
    {
      if (!lends[i].IsSequence() || lends[i].size() != 2)
        return where + ": lends[" + std::to_string(i) + "] must be [robot, step]";
      p.lends.insert({ lends[i][0].as<std::string>(), lends[i][1].as<int>() });
    }
    const YAML::Node way = r.need(root, "on_the_way", "");
    if (!way.IsMap())
      return where + ": on_the_way must be a map";
    for (const auto& kv : way)
    {
      if (!kv.second.IsSequence() || kv.second.size() != 3)
        return where + ": on_the_way." + kv.first.as<std::string>() + " must be [robot, from_team, step]";
      OnTheWay w;
      w.robot = kv.second[0].as<std::string>();
      w.from_team = kv.second[1].as<std::string>();
      w.step = kv.second[2].as<int>();
      p.on_the_way[kv.first.as<std::string>()] = w;
    }
    for (const auto& g : r.get<std::vector<std::string>>(root, "given_up", ""))
      p.given_up.insert(g);
    p.dropped = r.stringMap(root, "dropped", "");
    p.blocked = r.cells(root, "blocked", "");
    p.dropped_cells = r.cells(root, "dropped_cells", "");
    p.history = r.get<std::string>(root, "history", "");
    if (root["hold"])
    {
      const YAML::Node hold = root["hold"];
      p.hold.holding = true;
      p.hold.why = r.get<std::string>(hold, "why", "hold.");
      p.hold.reported = r.commitments(hold, "reported", "hold.");
      p.hold.queued = r.get<bool>(hold, "queued", "hold.");
      p.hold.mediator_status_ns = r.get<long long>(hold, "mediator_status_ns", "hold.");
    }
  }
  catch (const YAML::Exception& e)
  {
    return where + ": " + e.msg;
  }
  catch (const std::runtime_error& e)
  {
    return where + ": " + e.what();
  }
  if (p.step < 0 || p.steps_done < 0 || p.replans < 0)
    return where + ": step, steps_done and replans must be >= 0";
  if (!p.ended.empty() && p.ended != "done" && p.ended != "failed")
    return where + ": ended '" + p.ended + "' is not one of done, failed";
  out = p;
  return "";
}

}  // namespace factory_execution
