// save_cloud OUT.pcd [--timeout S]: writes the next cloud on kinect/depth/points as a
// binary_compressed PCD (all its fields, organised as it came), for detect_obstacles and for
// checking a Kinect's calibration offline. Run it in the team's namespace:
//   ROS_NAMESPACE=team1 rosrun factory_perception save_cloud empty_grid.pcd
#include <factory_perception/cloud_msg.h>
#include <factory_perception/pcd_cloud.h>

#include <ros/ros.h>

#include <cstdlib>
#include <string>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "save_cloud", ros::init_options::AnonymousName);
  std::string out;
  double timeout_s = 10.0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--timeout" && i + 1 < argc)
      timeout_s = std::atof(argv[++i]);
    else if (out.empty() && !a.empty() && a[0] != '-')
      out = a;
    else
    {
      ROS_FATAL("save_cloud: unexpected '%s'; usage: save_cloud OUT.pcd [--timeout S]", a.c_str());
      return 2;
    }
  }
  if (out.empty() || !(timeout_s > 0))
  {
    ROS_FATAL("save_cloud: usage: save_cloud OUT.pcd [--timeout S] (S > 0)");
    return 2;
  }
  ros::NodeHandle nh;
  const std::string topic = nh.resolveName("kinect/depth/points");
  const auto msg = ros::topic::waitForMessage<sensor_msgs::PointCloud2>(topic, nh, ros::Duration(timeout_s));
  if (!msg)
  {
    ROS_FATAL("save_cloud: no cloud on %s within %.1f s (is the Kinect up? run me in the team's namespace)",
              topic.c_str(), timeout_s);
    return 2;
  }
  auto view = factory_perception::viewOf(*msg);
  std::string error;
  if (!factory_perception::writePcd(out, view, &error))
  {
    ROS_FATAL("save_cloud: %s", error.c_str());
    return 2;
  }
  ROS_INFO("save_cloud: %ux%u cloud of %s (frame %s) written to %s", msg->width, msg->height, topic.c_str(),
           msg->header.frame_id.c_str(), out.c_str());
  return 0;
}
