// The one bridge from a sensor_msgs/PointCloud2 to the ROS-free CloudView, for the nodes and
// tools that receive clouds from ROS (the obstacle library itself never sees a message).
#ifndef FACTORY_PERCEPTION_CLOUD_MSG_H
#define FACTORY_PERCEPTION_CLOUD_MSG_H

#include <factory_perception/cloud_view.h>

#include <sensor_msgs/PointCloud2.h>

namespace factory_perception
{
// Borrows msg's bytes: the view is valid while msg lives.
inline CloudView viewOf(const sensor_msgs::PointCloud2& msg)
{
  CloudView view;
  view.data = msg.data.data();
  view.size = msg.data.size();
  view.width = msg.width;
  view.height = msg.height;
  view.point_step = msg.point_step;
  view.row_step = msg.row_step;
  view.is_bigendian = msg.is_bigendian;
  view.frame_id = msg.header.frame_id;
  for (const auto& f : msg.fields)
    view.fields.push_back(CloudField{ f.name, f.offset, f.datatype, f.count });
  return view;
}

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_CLOUD_MSG_H
