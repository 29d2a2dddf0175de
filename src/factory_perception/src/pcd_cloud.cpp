#include <factory_perception/pcd_cloud.h>
#include <factory_perception/printable.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <pcl/console/print.h>

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace factory_perception
{
CloudView OwnedCloud::view() const
{
  CloudView v = layout;
  v.data = data.data();
  v.size = data.size();
  return v;
}

namespace
{
// LZF (binary_compressed) expands at most 264 bytes from a 3-byte back reference.
constexpr std::uint64_t kMaxLzfRatio = 88;
constexpr std::size_t kMaxHeaderBytes = 65536;

std::string pcdFormatHint()
{
  return "expected a PCD v0.7 header: FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS, DATA";
}

bool unsignedNumber(const std::string& word, std::uint64_t* value)
{
  if (word.empty() || word.size() > 12 || word.find_first_not_of("0123456789") != std::string::npos)
    return false;
  *value = std::stoull(word);
  return true;
}
}  // namespace

std::string parsePcdHeader(const std::string& text, PcdHeader* header)
{
  // Parsed here, before PCL sees the file: PCL 1.13 crashes on a file without a header, and
  // allocates what a header declares before it checks that the data can hold it.
  PcdHeader h;
  std::set<std::string> seen;
  std::vector<std::string> names, types;
  std::vector<std::uint64_t> sizes, counts;
  std::size_t at = 0;
  bool have_data = false;
  while (at < text.size() && !have_data)
  {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos)
      return "its header does not end (no DATA line in the first " + std::to_string(text.size()) + " bytes); " +
             pcdFormatHint();
    std::string line = text.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    std::vector<std::string> values;
    while (words >> word)
      values.push_back(word);
    if (key.empty())
      continue;
    if (!seen.insert(key).second)
      return "its header has two " + printable(key) + " lines";
    if (key == "VERSION" || key == "VIEWPOINT")
      continue;
    auto numbers = [&](std::vector<std::uint64_t>* out) -> std::string {
      for (const std::string& v : values)
      {
        std::uint64_t n = 0;
        if (!unsignedNumber(v, &n))
          return "its " + key + " line has '" + printable(v) + "', not a whole number >= 0";
        out->push_back(n);
      }
      return "";
    };
    std::string bad;
    if (key == "FIELDS")
      names = values;
    else if (key == "TYPE")
      types = values;
    else if (key == "SIZE")
      bad = numbers(&sizes);
    else if (key == "COUNT")
      bad = numbers(&counts);
    else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS")
    {
      std::vector<std::uint64_t> one;
      bad = numbers(&one);
      if (bad.empty() && one.size() != 1)
        bad = "its " + key + " line needs one number";
      if (bad.empty())
        (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = one[0];
    }
    else if (key == "DATA")
    {
      if (values.size() != 1 || (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed"))
        return "its DATA line is '" + printable(line) + "'; expected DATA ascii, binary or binary_compressed";
      h.data = values[0];
      h.data_offset = at;
      have_data = true;
    }
    else
      return "its header has an unknown line '" + printable(line) + "'; " + pcdFormatHint();
    if (!bad.empty())
      return bad;
  }
  for (const char* key : { "FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS", "DATA" })
    if (!seen.count(key))
      return std::string("its header has no ") + key + " line (" + pcdFormatHint() + ")";
  if (!seen.count("HEIGHT"))
    h.height = 1;
  if (!seen.count("COUNT"))
    counts.assign(names.size(), 1);
  if (names.empty() || names.size() > 256 || sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size())
    return "its header lists " + std::to_string(names.size()) + " fields with " + std::to_string(sizes.size()) +
           " sizes, " + std::to_string(types.size()) + " types and " + std::to_string(counts.size()) +
           " counts; they must match (1..256 fields)";
  h.point_step = 0;
  h.values_per_point = 0;
  for (std::size_t i = 0; i < names.size(); ++i)
  {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8)
      return "field " + printable(names[i]) + " has SIZE " + std::to_string(sizes[i]) + "; expected 1, 2, 4 or 8";
    if (types[i] != "F" && types[i] != "I" && types[i] != "U")
      return "field " + printable(names[i]) + " has TYPE " + printable(types[i]) + "; expected F, I or U";
    if (types[i] == "F" && sizes[i] < 4)
      return "field " + printable(names[i]) + " is a float of SIZE " + std::to_string(sizes[i]) +
             "; floats have SIZE 4 or 8";
    if (counts[i] < 1 || counts[i] > 65536)
      return "field " + printable(names[i]) + " has COUNT " + std::to_string(counts[i]) + "; expected 1..65536";
    h.point_step += sizes[i] * counts[i];
    h.values_per_point += counts[i];
  }
  if (h.width < 1 || h.height < 1 || h.width > (1ull << 32) - 1 || h.height > (1ull << 32) - 1 ||
      h.width * h.height != h.points)
    return "its header declares WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
           " but POINTS " + std::to_string(h.points) + "; POINTS must be WIDTH x HEIGHT, each at least 1";
  *header = h;
  return "";
}

std::string checkPcdBody(const PcdHeader& h, std::uint64_t data_bytes, std::uint64_t compressed_bytes,
                         std::uint64_t uncompressed_bytes)
{
  std::ostringstream out;
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() / 64;
  if (h.points > limit / h.point_step)
  {
    out << "its header declares " << h.points << " points of " << h.point_step << " bytes: more than any file holds";
    return out.str();
  }
  const std::uint64_t needed = h.points * h.point_step;
  if (h.data == "binary" && data_bytes < needed)
    out << "its header declares " << h.points << " points x " << h.point_step << " bytes = " << needed
        << " bytes of binary data, but the file holds " << data_bytes << " after the header (truncated, or a wrong "
        << "WIDTH/HEIGHT/POINTS)";
  else if (h.data == "ascii" && (data_bytes + 1) / 2 < h.points * h.values_per_point)
    out << "its header declares " << h.points << " points x " << h.values_per_point << " values, but the " << data_bytes
        << " bytes of ascii data after the header hold at most " << (data_bytes + 1) / 2
        << " values (truncated, or a wrong WIDTH/HEIGHT/POINTS)";
  else if (h.data == "binary_compressed")
  {
    if (data_bytes < 8 || compressed_bytes > data_bytes - 8)
      out << "its compressed data declares " << compressed_bytes << " bytes, but the file holds "
          << (data_bytes < 8 ? 0 : data_bytes - 8) << " after the header and the sizes (truncated)";
    else if (uncompressed_bytes != needed)
      out << "its compressed data unpacks to " << uncompressed_bytes << " bytes, but its header declares " << h.points
          << " points x " << h.point_step << " bytes = " << needed;
    else if (needed > compressed_bytes * kMaxLzfRatio + 64)
      out << "its header declares " << needed << " bytes of points, but " << compressed_bytes
          << " bytes of LZF data unpack to at most " << compressed_bytes * kMaxLzfRatio
          << " (a wrong WIDTH/HEIGHT/POINTS)";
  }
  return out.str();
}

bool readPcd(const std::string& path, OwnedCloud* cloud, std::string* error)
{
  std::ifstream in(path, std::ios::binary);
  struct stat info;
  if (!in || ::stat(path.c_str(), &info) != 0)
  {
    *error = path + ": cannot read (missing file or no permission)";
    return false;
  }
  if (!S_ISREG(info.st_mode))
  {
    *error = path + ": not a regular file (a directory or a device); give a .pcd file";
    return false;
  }
  std::string head(std::min<std::size_t>(kMaxHeaderBytes, std::size_t(info.st_size)), '\0');
  in.read(&head[0], std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  PcdHeader header;
  std::string problem = parsePcdHeader(head, &header);
  if (problem.empty())
  {
    const std::uint64_t data_bytes = std::uint64_t(info.st_size) - header.data_offset;
    std::uint32_t sizes[2] = { 0, 0 };  // compressed, uncompressed (little-endian uint32)
    if (header.data == "binary_compressed" && data_bytes >= 8)
    {
      in.clear();
      in.seekg(std::streamoff(header.data_offset));
      unsigned char raw[8] = {};
      in.read(reinterpret_cast<char*>(raw), 8);
      for (int i = 0; i < 2; ++i)
        sizes[i] = std::uint32_t(raw[4 * i]) | std::uint32_t(raw[4 * i + 1]) << 8 |
                   std::uint32_t(raw[4 * i + 2]) << 16 | std::uint32_t(raw[4 * i + 3]) << 24;
    }
    problem = checkPcdBody(header, data_bytes, sizes[0], sizes[1]);
  }
  if (!problem.empty())
  {
    *error = path + ": not a readable PCD file: " + problem;
    return false;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors are ours, in one line
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  int status = -1;
  try
  {
    status = reader.read(path, blob, origin, orientation, version);
  }
  catch (const std::exception& e)  // PCL throws on some malformed headers
  {
    *error = path + ": not a readable PCD file: " + e.what();
    return false;
  }
  if (status < 0)
  {
    *error = path + ": not a readable PCD file (bad header or truncated data; expected ascii, binary or "
                    "binary_compressed PCD v0.7)";
    return false;
  }
  cloud->data = std::move(blob.data);
  CloudView& v = cloud->layout;
  v.width = blob.width;
  v.height = blob.height;
  v.point_step = blob.point_step;
  v.row_step = blob.row_step;
  v.is_bigendian = blob.is_bigendian;
  v.frame_id = blob.header.frame_id;
  v.fields.clear();
  for (const pcl::PCLPointField& f : blob.fields)
    v.fields.push_back(CloudField{ f.name, f.offset, f.datatype, f.count });
  return true;
}

bool writePcd(const std::string& path, const CloudView& cloud, std::string* error)
{
  const std::string bad = checkCloudLayout(cloud, CloudExpectation{ 0, 0, "" }, nullptr);
  if (!bad.empty())
  {
    *error = bad;
    return false;
  }
  pcl::PCLPointCloud2 blob;
  blob.width = cloud.width;
  blob.height = cloud.height;
  blob.point_step = cloud.point_step;
  blob.row_step = cloud.row_step;
  blob.is_bigendian = cloud.is_bigendian;
  blob.is_dense = false;
  blob.header.frame_id = cloud.frame_id;
  for (const CloudField& f : cloud.fields)
  {
    pcl::PCLPointField p;
    p.name = f.name;
    p.offset = f.offset;
    p.datatype = f.datatype;
    p.count = f.count;
    blob.fields.push_back(p);
  }
  blob.data.assign(cloud.data, cloud.data + std::size_t(cloud.row_step) * cloud.height);
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCDWriter writer;
  if (writer.writeBinaryCompressed(path, blob) != 0)
  {
    *error = path + ": cannot write the PCD file (directory missing, or no permission)";
    return false;
  }
  return true;
}

}  // namespace factory_perception
