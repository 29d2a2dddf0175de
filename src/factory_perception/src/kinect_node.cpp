// kinect_node: a real Kinect v1 through libfreenect (one per team). Publishes the registered
// depth (FREENECT_DEPTH_REGISTERED: millimetres in the RGB camera's model) as an organised
// 640x480 PointCloud2 on kinect/depth/points in <team>/kinect_optical_frame, its
// kinect/depth/camera_info, and the static tf <team>/workspace -> <team>/kinect_link (from
// ~kinect_pose, the mounting calibration) -> <team>/kinect_optical_frame. The depth -> cloud
// conversion is the library's depthToCloud (unit-tested). A missing Kinect is one FATAL line
// with a hint, before anything is advertised.
#include <factory_perception/camera_pose.h>
#include <factory_perception/depth_cloud.h>

#include <geometry_msgs/TransformStamped.h>
#include <libfreenect.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace factory_perception
{
namespace
{
geometry_msgs::TransformStamped staticTransform(const std::string& parent, const std::string& child,
                                                const CameraPose& p)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.translation.z = p.z;
  // q = qz(yaw) * qy(pitch) * qx(roll)
  const double cr = std::cos(p.roll / 2), sr = std::sin(p.roll / 2), cp = std::cos(p.pitch / 2),
               sp = std::sin(p.pitch / 2), cy = std::cos(p.yaw / 2), sy = std::sin(p.yaw / 2);
  t.transform.rotation.w = cr * cp * cy + sr * sp * sy;
  t.transform.rotation.x = sr * cp * cy - cr * sp * sy;
  t.transform.rotation.y = cr * sp * cy + sr * cp * sy;
  t.transform.rotation.z = cr * cp * sy - sr * sp * cy;
  return t;
}

class KinectNode
{
public:
  KinectNode() : pnh_("~") {}

  ~KinectNode()
  {
    if (device_)
    {
      freenect_stop_depth(device_);
      freenect_close_device(device_);
    }
    if (context_)
      freenect_shutdown(context_);
  }

  std::string setUp()
  {
    std::string ns = ros::this_node::getNamespace();
    while (!ns.empty() && ns.front() == '/')
      ns.erase(0, 1);
    team_ = pnh_.param<std::string>("team", ns);
    if (team_.empty())
      return "~team is empty and the node runs in the root namespace; launch it in <group ns=\"TEAM\">";
    std::vector<double> pose;
    if (!pnh_.getParam("kinect_pose", pose) || pose.size() != 6)
      return "no ~kinect_pose [x, y, z, roll, pitch, yaw] (the mounting calibration of " + team_ + "'s Kinect in " +
             team_ +
             "/workspace); load one: kinect_pose:=FILE.yaml "
             "(config/perception/kinect_pose_example.yaml, docs/perception.md)";
    body_ = CameraPose{ pose[0], pose[1], pose[2], pose[3], pose[4], pose[5] };
    std::vector<double> k;
    int width = 640, height = 480;
    pnh_.param("camera_info/image_width", width, width);
    pnh_.param("camera_info/image_height", height, height);
    if (pnh_.getParam("camera_info/camera_matrix/data", k) && k.size() == 9)
    {
      intrinsics_.fx = k[0];
      intrinsics_.cx = k[2];
      intrinsics_.fy = k[4];
      intrinsics_.cy = k[5];
    }
    else
      ROS_WARN("%s: no ~camera_info calibration; using the Kinect v1 defaults (fx %.0f)", team_.c_str(),
               intrinsics_.fx);
    if (width != 640 || height != 480)
      return "~camera_info is " + std::to_string(width) + "x" + std::to_string(height) +
             "; the Kinect's registered depth is 640x480";
    const std::string bad = checkIntrinsics(intrinsics_);
    if (!bad.empty())
      return "~camera_info: " + bad;
    double rate = 30.0;
    pnh_.param("rate", rate, rate);
    min_period_ = rate > 0 ? 1.0 / rate : 0.0;
    int index = 0;
    pnh_.param("device", index, 0);
    optical_frame_ = team_ + "/kinect_optical_frame";

    if (freenect_init(&context_, nullptr) < 0)
      return "libfreenect could not start (freenect_init failed): is libusb usable here?";
    freenect_set_log_level(context_, FREENECT_LOG_ERROR);
    freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
    const int devices = freenect_num_devices(context_);
    if (devices <= index)
      return "no Kinect v1 found (" + std::to_string(devices) + " device(s), asked for index " + std::to_string(index) +
             "): plug it in with its power adapter, check `lsusb | grep 045e:02ae`, and that this user may use "
             "it (udev rule for Microsoft Xbox NUI Camera); or run hardware:=mock";
    if (freenect_open_device(context_, &device_, index) < 0)
      return "the Kinect at index " + std::to_string(index) +
             " could not be opened: another process holds it, or no permission (udev rule)";
    freenect_set_user(device_, this);
    if (freenect_set_depth_mode(device_,
                                freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_REGISTERED)) < 0)
      return "the Kinect refused the registered 640x480 depth mode";
    freenect_set_depth_callback(device_, &KinectNode::onDepth);
    if (freenect_start_depth(device_) < 0)
      return "the Kinect's depth stream did not start";

    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("kinect/depth/points", 1);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("kinect/depth/camera_info", 1);
    broadcaster_.sendTransform(
        { staticTransform(team_ + "/workspace", team_ + "/kinect_link", body_),
          staticTransform(team_ + "/kinect_link", optical_frame_, CameraPose{ 0, 0, 0, -M_PI / 2, 0, -M_PI / 2 }) });
    ROS_INFO("%s: Kinect %d streaming registered depth at %s", team_.c_str(), index, formatPose(body_).c_str());
    return "";
  }

  void spin()
  {
    ros::Time last_frame = ros::Time::now();
    while (ros::ok())
    {
      timeval timeout{ 0, 200000 };
      if (freenect_process_events_timeout(context_, &timeout) < 0)
      {
        ROS_FATAL("%s: the Kinect stopped answering (USB unplugged?)", team_.c_str());
        return;
      }
      if (frames_ == last_count_)
      {
        if ((ros::Time::now() - last_frame).toSec() > 2.0)
          ROS_WARN_THROTTLE(5.0, "%s: no depth frame from the Kinect for %.1f s", team_.c_str(),
                            (ros::Time::now() - last_frame).toSec());
      }
      else
        last_frame = ros::Time::now();
      last_count_ = frames_;
      ros::spinOnce();
    }
  }

private:
  static void onDepth(freenect_device* device, void* depth, uint32_t /*timestamp*/)
  {
    static_cast<KinectNode*>(freenect_get_user(device))->publish(static_cast<const std::uint16_t*>(depth));
  }

  void publish(const std::uint16_t* depth_mm)
  {
    ++frames_;
    const ros::Time now = ros::Time::now();
    if (!last_published_.isZero() && (now - last_published_).toSec() < min_period_)
      return;
    last_published_ = now;
    const XyzCloud cloud = depthToCloud(depth_mm, intrinsics_, optical_frame_);
    sensor_msgs::PointCloud2 msg;
    msg.header.stamp = now;
    msg.header.frame_id = optical_frame_;
    msg.width = cloud.width;
    msg.height = cloud.height;
    msg.is_dense = false;
    msg.is_bigendian = false;
    msg.point_step = 12;
    msg.row_step = 12 * cloud.width;
    const char* names[3] = { "x", "y", "z" };
    for (int i = 0; i < 3; ++i)
    {
      sensor_msgs::PointField f;
      f.name = names[i];
      f.offset = 4 * i;
      f.datatype = sensor_msgs::PointField::FLOAT32;
      f.count = 1;
      msg.fields.push_back(f);
    }
    msg.data.resize(cloud.xyz.size() * sizeof(float));
    std::memcpy(msg.data.data(), cloud.xyz.data(), msg.data.size());
    cloud_pub_.publish(msg);
    sensor_msgs::CameraInfo info;
    info.header = msg.header;
    info.width = intrinsics_.width;
    info.height = intrinsics_.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = { intrinsics_.fx, 0, intrinsics_.cx, 0, intrinsics_.fy, intrinsics_.cy, 0, 0, 1 };
    info.R = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    info.P = { intrinsics_.fx, 0, intrinsics_.cx, 0, 0, intrinsics_.fy, intrinsics_.cy, 0, 0, 0, 1, 0 };
    info_pub_.publish(info);
  }

  ros::NodeHandle nh_, pnh_;
  std::string team_, optical_frame_;
  CameraPose body_;
  PinholeIntrinsics intrinsics_;
  double min_period_ = 0.0;
  freenect_context* context_ = nullptr;
  freenect_device* device_ = nullptr;
  ros::Publisher cloud_pub_, info_pub_;
  tf2_ros::StaticTransformBroadcaster broadcaster_;
  std::atomic<long> frames_{ 0 };
  long last_count_ = 0;
  ros::Time last_published_;
};
}  // namespace
}  // namespace factory_perception

int main(int argc, char** argv)
{
  ros::init(argc, argv, "kinect_node");
  factory_perception::KinectNode node;
  const std::string error = node.setUp();
  if (!error.empty())
  {
    ROS_FATAL("kinect_node: %s", error.c_str());
    return 2;
  }
  node.spin();
  return 0;
}
