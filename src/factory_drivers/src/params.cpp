#include "factory_drivers/params.h"

#include <sstream>

namespace factory_drivers
{
namespace
{
bool isSet(const YAML::Node& v)
{
  return v.IsDefined() && !v.IsNull();
}

}  // namespace

std::string Params::describe(const YAML::Node& v)
{
  if (!isSet(v))
    return "nothing";
  YAML::Emitter out;
  out << YAML::Flow << v;
  return out.c_str();
}

void Params::warn(const std::string& message) const
{
  warnings_->push_back(message);
}

Params::Params() : Params(YAML::Node(YAML::NodeType::Map)) {}

Params::Params(const YAML::Node& tree, const std::string& root)
  : tree_(tree)
  , root_(root)
  , defaults_(std::make_shared<std::vector<std::string>>())
  , warnings_(std::make_shared<std::vector<std::string>>())
{
}

Params Params::scoped(const std::string& key) const
{
  Params p(*this);
  p.tree_.reset(lookup(key));  // reset: rebinds (assignment would overwrite the subtree)
  if (!isSet(p.tree_))
    p.tree_.reset(YAML::Node(YAML::NodeType::Map));
  p.path_ = path_ + key + "/";
  return p;
}

YAML::Node Params::lookup(const std::string& key) const
{
  YAML::Node cur(tree_);
  std::istringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '/'))
  {
    if (part.empty())
      continue;
    if (!cur.IsMap())
      return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& parent = cur;  // const: operator[] must not insert
    const YAML::Node child = parent[part];
    if (!child.IsDefined())  // a missing key gives an invalid node: only IsDefined() is safe on it
      return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(child);
  }
  return cur;
}

bool Params::has(const std::string& key) const
{
  return isSet(lookup(key));
}

YAML::Node Params::node(const std::string& key) const
{
  return lookup(key);
}

std::string Params::name(const std::string& key) const
{
  return root_ + path_ + key;
}

void Params::noteDefault(const std::string& key, const std::string& value) const
{
  defaults_->push_back(path_ + key + "=" + value);
}

std::string Params::defaultsUsed() const
{
  std::string s;
  for (const std::string& d : *defaults_)
    s += (s.empty() ? "" : ", ") + d;
  return s;
}

template <typename T>
T Params::get(const std::string& key, const T& fallback, const char* kind) const
{
  const YAML::Node v = lookup(key);
  if (!isSet(v))
  {
    std::ostringstream os;
    os << std::boolalpha << fallback;
    noteDefault(key, os.str());
    return fallback;
  }
  try
  {
    if (v.IsScalar())
      return v.as<T>();
  }
  catch (const YAML::Exception&)
  {
  }
  throw DriverConfigError(name(key) + " must be " + kind + ", found " + describe(v));
}

double Params::getDouble(const std::string& key, double fallback) const
{
  return get<double>(key, fallback, "a number");
}

int Params::getInt(const std::string& key, int fallback) const
{
  return get<int>(key, fallback, "an integer");
}

bool Params::getBool(const std::string& key, bool fallback) const
{
  return get<bool>(key, fallback, "true or false");
}

std::string Params::getString(const std::string& key, const std::string& fallback) const
{
  return get<std::string>(key, fallback, "a string");
}

std::vector<double> Params::getDoubles(const std::string& key, const std::vector<double>& fallback, size_t size) const
{
  const YAML::Node v = lookup(key);
  if (!isSet(v))
  {
    std::ostringstream os;
    os << "[";
    for (size_t i = 0; i < fallback.size(); ++i)
      os << (i ? ", " : "") << fallback[i];
    os << "]";
    noteDefault(key, os.str());
    return fallback;
  }
  const std::vector<double> out = toDoubles(v, name(key));
  if (size && out.size() != size)
    throw DriverConfigError(name(key) + " must be a list of " + std::to_string(size) + " numbers, found " +
                            std::to_string(out.size()));
  return out;
}

double Params::toDouble(const YAML::Node& value, const std::string& where)
{
  try
  {
    if (value.IsScalar())
      return value.as<double>();
  }
  catch (const YAML::Exception&)
  {
  }
  throw DriverConfigError(where + " must be a number, found " + describe(value));
}

std::vector<double> Params::toDoubles(const YAML::Node& value, const std::string& where)
{
  if (!value.IsSequence())
    throw DriverConfigError(where + " must be a list of numbers, e.g. [0.0, 0.5], found " + describe(value));
  std::vector<double> out;
  for (size_t i = 0; i < value.size(); ++i)
    out.push_back(toDouble(value[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace factory_drivers
