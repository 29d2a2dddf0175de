#include <factory_perception/pcd_cloud.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <pcl/console/print.h>

#include <fstream>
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
// PCL 1.13's reader crashes on a file without a PCD header: check the header's keys first.
std::string missingHeaderKey(std::ifstream& in)
{
  std::set<std::string> keys;
  std::string line;
  for (int lines = 0; lines < 64 && std::getline(in, line); ++lines)
  {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    keys.insert(key);
    if (key == "DATA")
      break;
  }
  for (const char* key : { "FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS", "DATA" })
    if (!keys.count(key))
      return key;
  return "";
}
}  // namespace

bool readPcd(const std::string& path, OwnedCloud* cloud, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = path + ": cannot read (missing file or no permission)";
    return false;
  }
  const std::string missing = missingHeaderKey(in);
  if (!missing.empty())
  {
    *error = path + ": not a readable PCD file: its header has no " + missing +
             " line (expected a PCD v0.7 header: FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS, DATA)";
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
