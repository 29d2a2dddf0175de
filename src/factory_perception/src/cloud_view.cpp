#include <factory_perception/cloud_view.h>
#include <factory_perception/printable.h>

#include <sstream>

namespace factory_perception
{
namespace
{
bool hostIsBigEndian()
{
  const std::uint16_t one = 1;
  return *reinterpret_cast<const std::uint8_t*>(&one) == 0;
}

std::string fieldNames(const std::vector<CloudField>& fields)
{
  std::string names;
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (i == 8)
      return names + " ... (" + std::to_string(fields.size()) + " fields)";
    else
      names += (names.empty() ? "" : " ") + printable(fields[i].name, 16);
  return names.empty() ? "none" : names;
}
}  // namespace

std::string checkCloudLayout(const CloudView& cloud, const CloudExpectation& expected, XyzOffsets* offsets)
{
  std::ostringstream out;
  if (!expected.frame_id.empty() && cloud.frame_id != expected.frame_id)
  {
    out << "cloud frame '" << printable(cloud.frame_id) << "' is not the camera's '" << expected.frame_id
        << "' (a cloud from another camera, or a wrong remap)";
    return out.str();
  }
  if (cloud.width == 0 || cloud.height == 0)
  {
    out << "empty cloud (" << cloud.width << "x" << cloud.height << " points)";
    return out.str();
  }
  if (cloud.height == 1 && expected.height > 1)
  {
    out << "unorganised cloud (" << cloud.width << " points in one row); expected an organised " << expected.width
        << "x" << expected.height << " cloud straight from the depth camera";
    return out.str();
  }
  if ((expected.width && cloud.width != expected.width) || (expected.height && cloud.height != expected.height))
  {
    out << "cloud is " << cloud.width << "x" << cloud.height << ", expected an organised " << expected.width << "x"
        << expected.height << " cloud (Kinect v1 depth at full resolution)";
    return out.str();
  }
  if (cloud.is_bigendian != hostIsBigEndian())
    return "cloud byte order differs from this machine's; convert it before sending";
  const char* names[3] = { "x", "y", "z" };
  std::uint32_t found[3] = { 0, 0, 0 };
  for (int i = 0; i < 3; ++i)
  {
    const CloudField* field = nullptr;
    for (const CloudField& f : cloud.fields)
      if (f.name == names[i])
        field = &f;
    if (!field)
    {
      out << "cloud has no field '" << names[i] << "' (fields: " << fieldNames(cloud.fields)
          << "); expected float32 x, y, z (XYZ, XYZRGB or XYZRGBA)";
      return out.str();
    }
    if (field->datatype != CloudField::kFloat32 || field->count != 1)
    {
      out << "cloud field '" << names[i] << "' has datatype " << int(field->datatype) << " x" << field->count
          << "; expected one float32 (datatype 7)";
      return out.str();
    }
    if (std::uint64_t(field->offset) + 4 > cloud.point_step)  // 64-bit: an offset near 2^32 must not wrap
    {
      out << "cloud field '" << names[i] << "' at byte " << field->offset << " lies outside the point step of "
          << cloud.point_step << " bytes";
      return out.str();
    }
    found[i] = field->offset;
  }
  if (cloud.row_step < std::uint64_t(cloud.width) * cloud.point_step)
  {
    out << "cloud row step " << cloud.row_step
        << " bytes is less than width x point step = " << std::uint64_t(cloud.width) * cloud.point_step;
    return out.str();
  }
  const std::uint64_t needed = std::uint64_t(cloud.row_step) * cloud.height;
  if (cloud.data == nullptr || cloud.size < needed)
  {
    out << "cloud data holds " << cloud.size << " bytes; its header needs row step x height = " << needed
        << " (truncated message?)";
    return out.str();
  }
  if (offsets)
    *offsets = XyzOffsets{ found[0], found[1], found[2] };
  return "";
}

CloudView XyzCloud::view() const
{
  CloudView v;
  v.data = reinterpret_cast<const std::uint8_t*>(xyz.data());
  v.size = xyz.size() * sizeof(float);
  v.width = width;
  v.height = height;
  v.point_step = 12;
  v.row_step = 12 * width;
  v.is_bigendian = hostIsBigEndian();
  v.fields = { { "x", 0, CloudField::kFloat32, 1 },
               { "y", 4, CloudField::kFloat32, 1 },
               { "z", 8, CloudField::kFloat32, 1 } };
  v.frame_id = frame_id;
  return v;
}

}  // namespace factory_perception
