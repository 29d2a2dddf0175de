#include "factory_geometry/run_store.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <vector>

namespace factory_geometry
{
namespace
{
// Like factory_planning.run_store: anything but [A-Za-z0-9_.-] becomes '_'.
std::string safeName(const std::string& s)
{
  std::string out = s;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
      c = '_';
  return out;
}

std::string stripSlashes(std::string s)
{
  while (!s.empty() && s.front() == '/')
    s.erase(0, 1);
  while (!s.empty() && s.back() == '/')
    s.pop_back();
  return s;
}

std::string errnoText()
{
  return std::strerror(errno);
}

void makeFolder(const std::string& path)
{
  // parents as needed (0700 for the ones made here)
  std::string partial;
  std::stringstream parts(path);
  std::string part;
  if (!path.empty() && path.front() == '/')
    partial = "/";
  while (std::getline(parts, part, '/'))
  {
    if (part.empty())
      continue;
    partial += (partial.empty() || partial.back() == '/' ? "" : "/") + part;
    if (::mkdir(partial.c_str(), 0700) != 0 && errno != EEXIST)
      throw RunStoreError(partial + ": cannot make the run store's folder (" + errnoText() + ")");
  }
}

void removeTree(const std::string& path)
{
  DIR* d = ::opendir(path.c_str());
  if (!d)
    return;
  std::vector<std::string> names;
  while (dirent* e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n != "." && n != "..")
      names.push_back(n);
  }
  ::closedir(d);
  for (const auto& n : names)
  {
    const std::string p = path + "/" + n;
    struct stat st;
    if (::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      removeTree(p);
    else
      ::unlink(p.c_str());
  }
  ::rmdir(path.c_str());
}

void removeStale(const std::string& root, const std::string& keep)
{
  DIR* d = ::opendir(root.c_str());
  if (!d)
    return;
  std::vector<std::string> stale;
  const double now = static_cast<double>(std::time(nullptr));
  while (dirent* e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n == "." || n == "..")
      continue;
    const std::string p = root + "/" + n;
    struct stat st;
    if (p != keep && ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode) &&
        now - static_cast<double>(st.st_mtime) > RunStore::kStaleS)
      stale.push_back(p);
  }
  ::closedir(d);
  for (const auto& p : stale)
    removeTree(p);
}
}  // namespace

RunStore::RunStore(const std::string& root, const std::string& run_id, const std::string& node,
                   const std::string& suffix)
{
  if (run_id.empty())
    throw RunStoreError("no run id (/run_id is set by roslaunch and roscore)");
  const std::string name = safeName(stripSlashes(node));
  if (name.empty())
    throw RunStoreError("no node name for the run store");
  folder_ = root + "/" + safeName(run_id);
  path_ = folder_ + "/" + name + "." + suffix;
  makeFolder(folder_);
  if (::chmod(folder_.c_str(), 0700) != 0)
    throw RunStoreError(folder_ + ": cannot make it private (" + errnoText() + ")");
  removeStale(root, folder_);
}

void RunStore::save(const std::string& text) const
{
  std::string tmpl = folder_ + "/.state-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());  // 0600
  if (fd < 0)
    throw RunStoreError(path_ + ": cannot write the node's state (" + errnoText() + ")");
  const std::string tmp(buf.data());
  size_t written = 0;
  bool ok = true;
  while (ok && written < text.size())
  {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR)
      continue;
    ok = n > 0;
    if (ok)
      written += static_cast<size_t>(n);
  }
  std::string why = ok ? "" : errnoText();
  if (ok && ::fchmod(fd, 0600) != 0)
  {
    ok = false;
    why = errnoText();
  }
  if (ok && ::fsync(fd) != 0)
  {
    ok = false;
    why = errnoText();
  }
  ::close(fd);
  if (ok && ::rename(tmp.c_str(), path_.c_str()) != 0)
  {
    ok = false;
    why = errnoText();
  }
  if (!ok)
  {
    ::unlink(tmp.c_str());
    throw RunStoreError(path_ + ": cannot write the node's state (" + why + ")");
  }
}

bool RunStore::load(std::string& text) const
{
  struct stat st;
  if (::stat(path_.c_str(), &st) != 0)
  {
    if (errno == ENOENT)
      return false;
    throw RunStoreError(path_ + ": unreadable state (" + errnoText() + "); remove it");
  }
  if (static_cast<std::size_t>(st.st_size) > kMaxBytes)
    throw RunStoreError(path_ + ": larger than " + std::to_string(kMaxBytes) + " bytes; not read");
  std::ifstream in(path_, std::ios::binary);
  if (!in)
    throw RunStoreError(path_ + ": unreadable state (" + errnoText() + "); remove it");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
    throw RunStoreError(path_ + ": unreadable state (read error); remove it");
  text = ss.str();
  return true;
}

void RunStore::clear() const
{
  ::unlink(path_.c_str());
}

std::string defaultRunStoreRoot()
{
  const char* ros_home = std::getenv("ROS_HOME");
  std::string base;
  if (ros_home && *ros_home)
    base = ros_home;
  else
  {
    const char* home = std::getenv("HOME");
    base = std::string(home && *home ? home : ".") + "/.ros";
  }
  return base + "/cogfactory/run_state";
}

}  // namespace factory_geometry
