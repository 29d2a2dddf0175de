// camera_node: a real overhead camera through OpenCV's VideoCapture (a V4L2 index or device
// path, a video file, or a stream URL), publishing image_raw + camera_info (image_transport)
// with the calibration from a ROS calibration YAML (camera_info_manager).
//
// Params: ~device ("0", "/dev/video0", a file or an URL), ~width, ~height [px], ~fps [Hz],
// ~camera_name, ~camera_info_url (file:///... or package://...), ~frame_id.
// A device that cannot be opened is one FATAL line with a hint; nothing is advertised.
#include <cctype>
#include <memory>
#include <string>

#include <camera_info_manager/camera_info_manager.h>
#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>
#include <ros/ros.h>

#include "factory_perception/node_util.h"

namespace factory_perception
{
class CameraNode
{
public:
  CameraNode() : pnh_("~"), it_(nh_) {}

  bool start()
  {
    prefix_ = ros::this_node::getName();
    std::string defaults;
    for (const char* key : { "device", "width", "height", "fps", "frame_id", "camera_name", "camera_info_url" })
      if (!pnh_.hasParam(key))
        defaults += (defaults.empty() ? "" : ", ") + std::string(key);
    device_ = pnh_.param<std::string>("device", "0");
    width_ = pnh_.param("width", 640);
    height_ = pnh_.param("height", 480);
    fps_ = pnh_.param("fps", 15.0);
    frame_id_ = pnh_.param<std::string>("frame_id", "overhead_camera_optical");
    const std::string name = pnh_.param<std::string>("camera_name", "overhead_camera");
    const std::string url = pnh_.param<std::string>("camera_info_url", "");
    if (!defaults.empty())
      ROS_INFO("%s: defaults used for %s (device \"0\", 640x480, 15 Hz, frame overhead_camera_optical, "
               "camera_name overhead_camera, no calibration)",
               prefix_.c_str(), defaults.c_str());
    if (width_ <= 0 || height_ <= 0 || !(fps_ > 0.0 && fps_ <= 120.0))
    {
      ROS_FATAL("%s: ~width %d, ~height %d must be > 0 px and ~fps %.1f in (0, 120] Hz", prefix_.c_str(), width_,
                height_, fps_);
      return false;
    }
    // OpenCV's backends each warn when they cannot open the device; the one line below says it.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    if (!open())
    {
      ROS_FATAL("%s: cannot open camera '%s': no such device, busy, or unreadable; check `ls /dev/video*`, "
                "permissions (group video), or set ~device to an index, a device path or a stream URL",
                prefix_.c_str(), device_.c_str());
      return false;
    }
    info_.reset(new camera_info_manager::CameraInfoManager(pnh_, name));
    if (url.empty() || !info_->validateURL(url) || !info_->loadCameraInfo(url))
      ROS_WARN("%s: no usable calibration at ~camera_info_url '%s': camera_info is uncalibrated, so "
               "ar_localization cannot localise; calibrate (camera_calibration) and set the URL",
               prefix_.c_str(), url.c_str());
    const sensor_msgs::CameraInfo ci = info_->getCameraInfo();
    if (info_->isCalibrated() && (static_cast<int>(ci.width) != width_ || static_cast<int>(ci.height) != height_))
      ROS_WARN("%s: the calibration at %s is for %ux%u but the camera delivers %dx%d; recalibrate at this "
               "resolution or set ~width/~height to match",
               prefix_.c_str(), url.c_str(), ci.width, ci.height, width_, height_);
    pub_ = it_.advertiseCamera("image_raw", 1);
    ROS_INFO("%s: %s at %dx%d, %.1f Hz, frame %s", prefix_.c_str(), device_.c_str(), width_, height_, fps_,
             frame_id_.c_str());
    return true;
  }

  void spin()
  {
    ros::Rate rate(fps_);
    int failures = 0;
    while (ros::ok())
    {
      cv::Mat frame;
      if (!capture_.read(frame) || frame.empty())
      {
        ++failures;
        ROS_WARN_THROTTLE(5.0, "%s: no frame from %s (%d in a row; reopened after every 10)", prefix_.c_str(),
                          device_.c_str(), failures);
        if (failures % 10 == 0)
          open();
        ros::Duration(0.1).sleep();
        ros::spinOnce();
        continue;
      }
      failures = 0;
      std_msgs::Header header;
      header.stamp = ros::Time::now();
      header.frame_id = frame_id_;
      const char* encoding = frame.channels() == 1 ? "mono8" : "bgr8";
      sensor_msgs::CameraInfoPtr ci(new sensor_msgs::CameraInfo(info_->getCameraInfo()));
      ci->header = header;
      if (!info_->isCalibrated())
      {
        ci->width = static_cast<uint32_t>(frame.cols);
        ci->height = static_cast<uint32_t>(frame.rows);
      }
      pub_.publish(cv_bridge::CvImage(header, encoding, frame).toImageMsg(), ci);
      ros::spinOnce();
      rate.sleep();
    }
  }

private:
  bool open()
  {
    capture_.release();
    const bool index = !device_.empty() && device_.find_first_not_of("0123456789") == std::string::npos;
    const bool ok = index ? capture_.open(std::stoi(device_), cv::CAP_ANY) : capture_.open(device_, cv::CAP_ANY);
    if (!ok || !capture_.isOpened())
      return false;
    capture_.set(cv::CAP_PROP_FRAME_WIDTH, width_);
    capture_.set(cv::CAP_PROP_FRAME_HEIGHT, height_);
    capture_.set(cv::CAP_PROP_FPS, fps_);
    const int w = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    const int h = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (w > 0 && h > 0 && (w != width_ || h != height_))
    {
      ROS_WARN("%s: %s delivers %dx%d, not the %dx%d asked for; using %dx%d", prefix_.c_str(), device_.c_str(), w, h,
               width_, height_, w, h);
      width_ = w;
      height_ = h;
    }
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher pub_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> info_;
  cv::VideoCapture capture_;
  std::string device_, frame_id_, prefix_;
  int width_ = 640, height_ = 480;
  double fps_ = 15.0;
};
}  // namespace factory_perception

int main(int argc, char** argv)
{
  ros::init(argc, argv, "camera_node");
  factory_perception::CameraNode node;
  if (!node.start())
  {
    factory_perception::drainRosout();
    return 2;
  }
  node.spin();
  return 0;
}
