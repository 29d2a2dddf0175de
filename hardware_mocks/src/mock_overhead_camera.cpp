// mock_overhead_camera: stands in for a team's overhead camera at the hardware boundary. It
// renders the real bitmaps of the tag family (libapriltag's family data) on every robot of the
// factory at the robot's true pose (/<robot>/ground_truth, nav_msgs/Odometry in map), through
// the calibrated camera model (camera_info_url, as camera_node loads it) at the calibrated pose
// (camera_pose), over a floor texture with blur, noise, changing light and an optional
// occluder, and publishes image_raw (rgb8) + camera_info like a camera driver. Seeded. Each
// robot is drawn where it is at the image's stamp (its last ground truth carried forward).
//
// Params: camera_info_url, camera_name, camera_pose [x, y, z, roll, pitch, yaw] (map ->
// <team>/overhead_camera, REP 103 body frame), frame_id, rate [Hz], seed, family, blur_sigma,
// noise_sigma, lighting_amplitude, lighting_period, occluder, occluder_period, tags_file,
// robot_tags {robot: tag}, body_size [m], truth_timeout [s], and for fault injection
// publish_camera_info (false: images only) and corrupt_every (every Nth image has a broken
// step; 0 = never).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <camera_info_manager/camera_info_manager.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/utils.h>

#include "factory_perception/camera_info_msg.h"
#include "factory_perception/node_util.h"
#include "factory_perception/synthetic_camera.h"
#include "factory_perception/tag_config.h"

namespace fp = factory_perception;

namespace
{
struct Robot
{
  fp::TagMount mount;
  ros::Subscriber sub;
  nav_msgs::Odometry truth;
  bool has_truth = false;
};
}  // namespace

class MockOverheadCamera
{
public:
  MockOverheadCamera() : pnh_("~"), it_(nh_) {}

  bool start()
  {
    prefix_ = ros::this_node::getName();
    try
    {
      configure();
    }
    catch (const fp::TagError& e)
    {
      ROS_FATAL("%s: %s", prefix_.c_str(), e.what());
      return false;
    }
    pub_ = it_.advertise("image_raw", 1);
    if (publish_info_)
      info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 1);
    timer_ = nh_.createTimer(ros::Duration(1.0 / rate_), &MockOverheadCamera::onTimer, this);
    started_ = ros::Time::now();
    ROS_INFO("%s: %dx%d %s at %.1f Hz, seed %d, %zu robot(s) with tags; camera_info %s%s", prefix_.c_str(), info_.width,
             info_.height, family_.c_str(), rate_, seed_, robots_.size(),
             publish_info_ ? "on" : "OFF (fault injection)",
             corrupt_every_ > 0 ? (", every " + std::to_string(corrupt_every_) + "th image corrupt").c_str() : "");
    return true;
  }

private:
  void configure()
  {
    const std::string url = pnh_.param<std::string>("camera_info_url", "");
    manager_.reset(
        new camera_info_manager::CameraInfoManager(pnh_, pnh_.param<std::string>("camera_name", "overhead_camera")));
    if (url.empty() || !manager_->validateURL(url) || !manager_->loadCameraInfo(url) || !manager_->isCalibrated())
      throw fp::TagError("~camera_info_url '" + url +
                         "': no calibration loaded; the mock renders through the "
                         "calibrated model (e.g. package://factory_config/perception/overhead_camera_640x480.yaml)");
    info_ = manager_->getCameraInfo();
    const fp::CameraModel camera = fp::cameraModelOf(info_);
    std::vector<double> pose;
    if (!pnh_.getParam("camera_pose", pose) || pose.size() != 6)
      throw fp::TagError(pnh_.resolveName("camera_pose") + " must be [x, y, z, roll, pitch, yaw] in map");
    const cv::Affine3d body = fp::poseFromXyzRpy(pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]);
    frame_id_ = pnh_.param<std::string>("frame_id", "overhead_camera_optical");
    rate_ = pnh_.param("rate", 10.0);
    if (!(rate_ >= 1.0 && rate_ <= 60.0))
      throw fp::TagError("~rate: " + std::to_string(rate_) + " Hz is outside 1..60");
    seed_ = pnh_.param("seed", 1);
    fp::SyntheticCameraSettings s;
    family_ = s.family = pnh_.param<std::string>("family", s.family);
    s.seed = static_cast<unsigned>(seed_);
    s.blur_sigma = pnh_.param("blur_sigma", s.blur_sigma);
    s.noise_sigma = pnh_.param("noise_sigma", s.noise_sigma);
    s.lighting_amplitude = pnh_.param("lighting_amplitude", s.lighting_amplitude);
    s.lighting_period = pnh_.param("lighting_period", s.lighting_period);
    s.occluder = pnh_.param("occluder", s.occluder);
    s.occluder_period = pnh_.param("occluder_period", s.occluder_period);
    const std::string bad = fp::checkSettings(s);
    if (!bad.empty())
      throw fp::TagError("~" + bad);
    camera_.reset(new fp::SyntheticCamera(camera, body * fp::opticalInBody(), s));
    body_size_ = pnh_.param("body_size", 0.3);
    truth_timeout_ = pnh_.param("truth_timeout", 1.0);
    publish_info_ = pnh_.param("publish_camera_info", true);
    corrupt_every_ = pnh_.param("corrupt_every", 0);

    std::string tags_file;
    if (!pnh_.getParam("tags_file", tags_file))
      throw fp::TagError(pnh_.resolveName("tags_file") + " is not set (the tag list: sizes and mounting offsets)");
    const fp::TagList tags = fp::loadTagList(tags_file);
    XmlRpc::XmlRpcValue registry;
    if (!pnh_.getParam("robot_tags", registry) || registry.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw fp::TagError(pnh_.resolveName("robot_tags") + " must be a map robot: tag id (every robot it may see)");
    for (auto& kv : registry)
    {
      if (kv.second.getType() != XmlRpc::XmlRpcValue::TypeInt)
        throw fp::TagError(pnh_.resolveName("robot_tags") + "/" + kv.first + ": expected a tag id");
      const int id = static_cast<int>(kv.second);
      const fp::TagMount* m = tags.find(id);
      if (!m)
      {
        ROS_WARN("%s: %s: no entry for tag %d of %s; that robot is drawn without a tag", prefix_.c_str(),
                 tags_file.c_str(), id, kv.first.c_str());
        continue;
      }
      const std::string robot = kv.first;
      Robot& r = robots_[robot];
      r.mount = *m;
      r.sub = nh_.subscribe<nav_msgs::Odometry>("/" + robot + "/ground_truth", 1,
                                                [this, robot](const nav_msgs::OdometryConstPtr& o) {
                                                  robots_[robot].truth = *o;
                                                  robots_[robot].has_truth = true;
                                                });
    }
  }

  void onTimer(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    std::vector<fp::SceneTag> tags;
    std::vector<fp::SceneBox> bodies;
    for (const auto& kv : robots_)
    {
      const Robot& r = kv.second;
      if (!r.has_truth || (now - r.truth.header.stamp).toSec() > truth_timeout_)
        continue;
      // The image is exposed now: carry the last ground truth forward by its twist (body frame).
      const auto& p = r.truth.pose.pose;
      const auto& v = r.truth.twist.twist;
      const double dt = std::max(0.0, std::min(0.2, (now - r.truth.header.stamp).toSec()));
      const double yaw = tf2::getYaw(p.orientation);
      const double x = p.position.x + (std::cos(yaw) * v.linear.x - std::sin(yaw) * v.linear.y) * dt;
      const double y = p.position.y + (std::sin(yaw) * v.linear.x + std::cos(yaw) * v.linear.y) * dt;
      const cv::Affine3d base = fp::poseFromXyzRpy(x, y, 0.0, 0.0, 0.0, yaw + v.angular.z * dt);
      fp::SceneBox b;
      b.pose_in_map = base;
      b.length = b.width = body_size_;
      b.height = std::max(0.02, r.mount.z - 0.005);
      bodies.push_back(b);
      fp::SceneTag t;
      t.id = r.mount.id;
      t.size = r.mount.size;
      t.tag_in_map = base * r.mount.tagInBase();
      tags.push_back(t);
    }
    const cv::Mat rgb = camera_->render(bodies, tags, (now - started_).toSec());
    sensor_msgs::ImagePtr img(new sensor_msgs::Image);
    img->header.stamp = now;
    img->header.frame_id = frame_id_;
    img->width = static_cast<uint32_t>(rgb.cols);
    img->height = static_cast<uint32_t>(rgb.rows);
    img->encoding = "rgb8";
    img->step = static_cast<uint32_t>(rgb.cols * 3);
    img->data.assign(rgb.datastart, rgb.dataend);
    ++frames_;
    if (corrupt_every_ > 0 && frames_ % corrupt_every_ == 0)
      img->step = img->width;  // a broken driver: the step of a mono image on RGB data
    pub_.publish(img);
    if (publish_info_)
    {
      sensor_msgs::CameraInfo ci = info_;
      ci.header = img->header;
      info_pub_.publish(ci);
    }
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  image_transport::Publisher pub_;
  ros::Publisher info_pub_;
  ros::Timer timer_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> manager_;
  std::unique_ptr<fp::SyntheticCamera> camera_;
  sensor_msgs::CameraInfo info_;
  std::map<std::string, Robot> robots_;
  std::string prefix_, frame_id_, family_;
  double rate_ = 10.0, body_size_ = 0.3, truth_timeout_ = 1.0;
  int seed_ = 1, corrupt_every_ = 0;
  long frames_ = 0;
  bool publish_info_ = true;
  ros::Time started_;
};

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mock_overhead_camera");
  MockOverheadCamera node;
  if (!node.start())
  {
    factory_perception::drainRosout();
    return 2;
  }
  ros::spin();
  return 0;
}
