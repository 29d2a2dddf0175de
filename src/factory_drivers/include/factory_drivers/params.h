// A driver's parameters as a tree (what the parameter server holds under the node's `~`),
// read by the ROS-free core. The node reads the common settings; each backend reads its own
// `<backend>/…` part in onInitialize, as costmap_2d's layers read `<costmap>/<layer>/…`.
// Every default a read falls back to is noted, so the node can log them once.
#ifndef FACTORY_DRIVERS_PARAMS_H
#define FACTORY_DRIVERS_PARAMS_H

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace factory_drivers
{
// Bad configuration: the node logs it FATAL and exits before it advertises anything.
class DriverConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

class Params
{
public:
  // An empty tree: every read gives its fallback.
  Params();
  // `root` prefixes parameter names in messages, e.g. "~" or "/w1/driver/".
  explicit Params(const YAML::Node& tree, const std::string& root = "~");

  // The part under `key` ("nxt" -> "~nxt/…"), sharing the list of defaults used.
  Params scoped(const std::string& key) const;

  // The value at `key` ('/' separates levels), or `fallback` when it is not set. Each throws
  // DriverConfigError naming the parameter when the value is of the wrong kind.
  double getDouble(const std::string& key, double fallback) const;
  int getInt(const std::string& key, int fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  // A list of numbers; `size` > 0 requires exactly that many.
  std::vector<double> getDoubles(const std::string& key, const std::vector<double>& fallback, size_t size = 0) const;

  bool has(const std::string& key) const;
  // The subtree at `key` (an undefined node if unset), for structured values.
  YAML::Node node(const std::string& key) const;
  // "~nxt/device": the parameter's full name, for messages.
  std::string name(const std::string& key) const;

  // "motion/max_speed=0.2, nxt/device=/dev/rfcomm0" (names below the root), in the order they
  // were read; empty if none.
  std::string defaultsUsed() const;

  // Something a reader wants the operator to know ("~youbot/primitives not set: …"); shared
  // like the defaults, logged once by the node.
  void warn(const std::string& message) const;
  const std::vector<std::string>& warnings() const { return *warnings_; }

  // A YAML value as a number / a list of numbers; DriverConfigError naming `where` otherwise.
  static double toDouble(const YAML::Node& value, const std::string& where);
  static std::vector<double> toDoubles(const YAML::Node& value, const std::string& where);
  // One line for messages: "[0.5, 1]", "{cell_size: 0.5}", "nothing" when unset.
  static std::string describe(const YAML::Node& value);

private:
  template <typename T>
  T get(const std::string& key, const T& fallback, const char* kind) const;
  YAML::Node lookup(const std::string& key) const;
  void noteDefault(const std::string& key, const std::string& value) const;

  YAML::Node tree_;
  std::string root_;  // "~"
  std::string path_;  // below the root: "" or "nxt/"
  std::shared_ptr<std::vector<std::string>> defaults_;
  std::shared_ptr<std::vector<std::string>> warnings_;
};

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_PARAMS_H
