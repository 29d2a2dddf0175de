#include "factory_perception/tag_config.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace factory_perception
{
namespace
{
[[noreturn]] void fail(const std::string& where, const std::string& path, const std::string& what)
{
  throw TagError(where + ": " + path + ": " + what);
}

YAML::Node parse(const std::string& text, const std::string& where)
{
  try
  {
    return YAML::Load(text);
  }
  catch (const YAML::Exception& e)
  {
    throw TagError(where + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
}

std::string shown(const YAML::Node& n)
{
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

double number(const YAML::Node& n, const std::string& where, const std::string& path)
{
  try
  {
    if (n && n.IsScalar())
    {
      const double v = n.as<double>();
      if (std::isfinite(v))
        return v;
    }
  }
  catch (const YAML::Exception&)
  {
  }
  fail(where, path, "expected a number, found " + (n ? shown(n) : std::string("nothing")));
}

int integer(const YAML::Node& n, const std::string& where, const std::string& path)
{
  const double v = number(n, where, path);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(where, path, "expected a whole number, found " + shown(n));
  return static_cast<int>(v);
}

std::string text(const YAML::Node& n, const std::string& where, const std::string& path)
{
  if (!n || !n.IsScalar())
    fail(where, path, "expected a name, found " + (n ? shown(n) : std::string("nothing")));
  return n.as<std::string>();
}

std::vector<double> numbers(const YAML::Node& n, std::size_t count, const std::string& where, const std::string& path,
                            const std::string& form)
{
  if (!n || !n.IsSequence() || n.size() != count)
    fail(where, path, "expected " + form + ", found " + (n ? shown(n) : std::string("nothing")));
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i)
    v.push_back(number(n[i], where, path + "[" + std::to_string(i) + "]"));
  return v;
}

factory_geometry::Cell cell(const YAML::Node& n, const std::string& where, const std::string& path)
{
  const auto v = numbers(n, 2, where, path, "a cell [x, y]");
  factory_geometry::Cell c;
  c.x = static_cast<int>(v[0]);
  c.y = static_cast<int>(v[1]);
  if (c.x != v[0] || c.y != v[1])
    fail(where, path, "cell coordinates are whole numbers, found " + shown(n));
  return c;
}

void onlyKeys(const YAML::Node& n, const std::set<std::string>& known, const std::string& where,
              const std::string& path)
{
  for (const auto& kv : n)
  {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key))
    {
      std::string list;
      for (const auto& k : known)
        list += (list.empty() ? "" : ", ") + k;
      fail(where, path + "." + key, "unknown key; known: " + list);
    }
  }
}
}  // namespace

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw TagError(path + ": cannot be read (missing file or no permission)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const TagMount* TagList::find(int id) const
{
  for (const auto& t : tags)
    if (t.id == id)
      return &t;
  return nullptr;
}

TagList parseTagList(const std::string& yaml_text, const std::string& where)
{
  const YAML::Node root = parse(yaml_text, where);
  if (!root.IsMap() || !root["standalone_tags"])
    throw TagError(where + ": needs `standalone_tags:`, a list of {id, size, name, offset: [x, y, z, yaw]}");
  const YAML::Node list = root["standalone_tags"];
  if (!list.IsSequence())
    fail(where, "standalone_tags", "expected a list of {id, size, name, offset}, found " + shown(list));
  TagList out;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string path = "standalone_tags[" + std::to_string(i) + "]";
    const YAML::Node t = list[i];
    if (!t.IsMap())
      fail(where, path, "expected {id, size, name, offset}, found " + shown(t));
    onlyKeys(t, { "id", "size", "name", "offset" }, where, path);
    TagMount m;
    m.id = integer(t["id"], where, path + ".id");
    if (m.id < 0)
      fail(where, path + ".id", "tag ids are >= 0, found " + std::to_string(m.id));
    m.size = number(t["size"], where, path + ".size");
    if (!(m.size > 0.0 && m.size < 2.0))
      fail(where, path + ".size", "the black square's edge in metres, 0 < size < 2, found " + shown(t["size"]));
    if (t["name"])
      m.name = text(t["name"], where, path + ".name");
    const auto off = numbers(t["offset"], 4, where, path + ".offset",
                             "[x, y, z, yaw] of the tag centre in base_link (m, m, m, rad)");
    m.x = off[0];
    m.y = off[1];
    m.z = off[2];
    m.yaw = off[3];
    if (out.find(m.id))
      fail(where, path + ".id", "tag " + std::to_string(m.id) + " is listed twice; list each tag once");
    out.tags.push_back(m);
  }
  return out;
}

TagList loadTagList(const std::string& path)
{
  return parseTagList(readFile(path), path);
}

std::vector<KnownTag> loadCalibrationTags(const std::string& path, const factory_geometry::WorkspaceGeometry& ws)
{
  const YAML::Node root = parse(readFile(path), path);
  const YAML::Node list = root.IsMap() ? root["calibration_tags"] : YAML::Node();
  if (!list || !list.IsSequence())
    throw TagError(path + ": needs `calibration_tags:`, a list of {id, size, cell: [x, y] or position: [x, y], "
                          "z, yaw}");
  std::vector<KnownTag> out;
  std::set<int> ids;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string p = "calibration_tags[" + std::to_string(i) + "]";
    const YAML::Node t = list[i];
    if (!t.IsMap())
      fail(path, p, "expected {id, size, cell or position, z, yaw}, found " + shown(t));
    onlyKeys(t, { "id", "size", "cell", "position", "z", "yaw" }, path, p);
    KnownTag k;
    k.id = integer(t["id"], path, p + ".id");
    if (!ids.insert(k.id).second)
      fail(path, p + ".id", "tag " + std::to_string(k.id) + " is listed twice");
    k.size = number(t["size"], path, p + ".size");
    if (!(k.size > 0.0 && k.size < 2.0))
      fail(path, p + ".size", "the black square's edge in metres, 0 < size < 2");
    factory_geometry::Point2D local;
    if (t["cell"] && t["position"])
      fail(path, p, "give cell or position, not both");
    if (t["cell"])
      local = ws.cellCentreLocal(cell(t["cell"], path, p + ".cell"));
    else
    {
      const auto xy = numbers(t["position"], 2, path, p + ".position", "[x, y] in the workspace frame (m)");
      local.x = xy[0];
      local.y = xy[1];
    }
    const double z = t["z"] ? number(t["z"], path, p + ".z") : 0.0;
    const double yaw = t["yaw"] ? number(t["yaw"], path, p + ".yaw") : 0.0;
    const factory_geometry::Point2D m = ws.toMap(local);
    k.tag_in_map = poseFromXyzRpy(m.x, m.y, z, 0.0, 0.0, ws.origin_yaw + yaw);
    out.push_back(k);
  }
  return out;
}

}  // namespace factory_perception
