// <team>/ar_localization: localises the robots under a team's overhead camera by their
// AprilTags and draws the operator's augmented view. A thin node over the ROS-free core
// (tag_detector.h, tag_localizer.h, ar_view.h): it reads params, checks every input at the
// boundary, calls the core and publishes.
//
// In:  overhead_camera/image_raw (image_transport), overhead_camera/camera_info, plan,
//      execution/status, obstacles, transfer_events, /<robot>/battery.
// Out: tf map -> <robot>/base_link, robot_poses (factory_msgs/RobotPoseArray), tag_detections
//      (factory_msgs/TagDetectionArray), ar_view and ar_view_throttled (sensor_msgs/Image rgb8,
//      ar_view_throttled/compressed as compressed_image_transport names it, JPEG: what a bag records,
//      drawn only while subscribed), static tf map -> <team>/overhead_camera -> ..._optical.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/TransformStamped.h>
#include <image_transport/image_transport.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <factory_msgs/ExecutionStatus.h>
#include <factory_msgs/ObstacleGrid.h>
#include <factory_msgs/Plan.h>
#include <factory_msgs/RobotPoseArray.h>
#include <factory_msgs/TagDetectionArray.h>
#include <factory_msgs/TransferEvent.h>

#include "factory_perception/ar_view.h"
#include "factory_perception/printable.h"
#include "factory_perception/camera_image.h"
#include "factory_perception/camera_info_msg.h"
#include "factory_perception/node_util.h"
#include "factory_perception/tag_config.h"
#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_judge.h"
#include "factory_perception/tag_localizer.h"
#include "factory_perception/team_workspace.h"

namespace factory_perception
{
namespace fg = factory_geometry;

namespace
{
geometry_msgs::TransformStamped toTransform(const cv::Affine3d& a, const std::string& parent, const std::string& child,
                                            const ros::Time& stamp)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  const cv::Vec3d p = a.translation();
  t.transform.translation.x = p[0];
  t.transform.translation.y = p[1];
  t.transform.translation.z = p[2];
  const cv::Matx33d R = a.rotation();
  tf2::Quaternion q;
  tf2::Matrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)).getRotation(q);
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

struct RobotTrack
{
  int tag = -1;
  bool expected = false;  // this team's robot now (its own and not lent, or borrowed and arrived)
  bool localised_here = false;
  ros::Time last_seen;
  ros::Time expected_since;  // when it became this team's (start, or arrival)
  fg::Pose2D pose;
  double battery = -1.0;
  ros::Subscriber battery_sub;
};
}  // namespace

class ArLocalizationNode
{
public:
  ArLocalizationNode() : pnh_("~"), it_(nh_) {}

  // false: a FATAL was logged, nothing was advertised.
  bool start()
  {
    try
    {
      readParams();
    }
    catch (const TagError& e)
    {
      ROS_FATAL("%s: %s", prefix_.c_str(), e.what());
      return false;
    }
    catch (const WorkspaceError& e)
    {
      ROS_FATAL("%s: %s", prefix_.c_str(), e.what());
      return false;
    }
    static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        toTransform(camera_in_map_, map_frame_, camera_frame_, ros::Time::now()),
        toTransform(opticalInBody(), camera_frame_, optical_frame_, ros::Time::now()) });
    poses_pub_ = nh_.advertise<factory_msgs::RobotPoseArray>("robot_poses", 5);
    detections_pub_ = nh_.advertise<factory_msgs::TagDetectionArray>("tag_detections", 5);
    view_pub_ = it_.advertise("ar_view", 1);
    slow_view_pub_ = it_.advertise("ar_view_throttled", 1);
    // The recorded view: JPEG on the name image_transport's compressed plugin uses, published
    // here because Debian has no such plugin (image_transport subscribers still read it).
    slow_jpeg_pub_ = nh_.advertise<sensor_msgs::CompressedImage>("ar_view_throttled/compressed", 1);
    info_sub_ = nh_.subscribe("overhead_camera/camera_info", 1, &ArLocalizationNode::onCameraInfo, this);
    image_sub_ = it_.subscribe("overhead_camera/image_raw", 1, &ArLocalizationNode::onImage, this);
    plan_sub_ = nh_.subscribe("plan", 1, &ArLocalizationNode::onPlan, this);
    status_sub_ = nh_.subscribe("execution/status", 5, &ArLocalizationNode::onStatus, this);
    obstacles_sub_ = nh_.subscribe("obstacles", 1, &ArLocalizationNode::onObstacles, this);
    transfer_sub_ = nh_.subscribe("transfer_events", 20, &ArLocalizationNode::onTransfer, this);
    for (auto& kv : robots_)
      if (kv.second.expected)
        watchBattery(kv.first);
    started_ = ros::Time::now();
    check_timer_ = nh_.createTimer(ros::Duration(1.0), &ArLocalizationNode::onCheck, this);
    ROS_INFO("%s: localising %s by %s tags through %s (camera at %.2f, %.2f, %.2f m); tf map -> <robot>/base_link%s",
             prefix_.c_str(), expectedList().c_str(), detector_->family().name().c_str(), image_sub_.getTopic().c_str(),
             camera_in_map_.translation()[0], camera_in_map_.translation()[1], camera_in_map_.translation()[2],
             publish_tf_ ? "" : " off (~publish_tf false)");
    return true;
  }

private:
  // --- params -----------------------------------------------------------------------------
  template <typename T>
  T param(const std::string& name, const T& fallback)
  {
    T v;
    if (pnh_.getParam(name, v))
      return v;
    std::ostringstream s;
    s << name << "=" << fallback;
    defaults_.push_back(s.str());
    return fallback;
  }

  void readParams()
  {
    share_ = parseTeamWorkspace(readKeptShare(pnh_), pnh_.resolveName("scenario_yaml"), "");
    team_ = share_.team;
    prefix_ = team_ + "/ar_localization";
    map_frame_ = param<std::string>("map_frame", "map");
    camera_frame_ = param<std::string>("camera_frame", team_ + "/overhead_camera");
    optical_frame_ = camera_frame_ + "_optical";
    publish_tf_ = param<bool>("publish_tf", true);
    margin_ = param<double>("workspace_margin", share_.geometry.cell_size / 2.0);
    if (!(margin_ >= 0.0))
      throw TagError("~workspace_margin: " + std::to_string(margin_) + " m must be >= 0");
    view_rate_ = param<double>("ar_view_rate", 5.0);
    slow_view_rate_ = param<double>("ar_view_throttled_rate", 1.0);
    slow_view_scale_ = param<double>("ar_view_throttled_scale", 0.5);
    stale_warning_ = param<double>("stale_warning", 2.0);
    info_timeout_ = param<double>("camera_info_timeout", 3.0);
    if (!(view_rate_ > 0.0) || !(slow_view_rate_ > 0.0) || !(slow_view_scale_ > 0.0 && slow_view_scale_ <= 1.0))
      throw TagError("~ar_view_rate and ~ar_view_throttled_rate must be > 0 Hz, ~ar_view_throttled_scale in (0, 1]");

    std::vector<double> pose;
    if (!pnh_.getParam("camera_pose", pose) || pose.size() != 6)
      throw TagError(pnh_.resolveName("camera_pose") + " must be [x, y, z, roll, pitch, yaw] of " + camera_frame_ +
                     " in map (m, rad; REP 103 body frame, x along the optical axis); calibrate_camera prints it");
    camera_in_map_ = poseFromXyzRpy(pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]);
    optical_in_map_ = camera_in_map_ * opticalInBody();

    TagDetectorSettings ds;
    ds.family = param<std::string>("family", ds.family);
    ds.quad_decimate = param<double>("quad_decimate", ds.quad_decimate);
    ds.quad_sigma = param<double>("quad_sigma", ds.quad_sigma);
    ds.refine_edges = param<bool>("refine_edges", ds.refine_edges);
    ds.nthreads = param<int>("nthreads", ds.nthreads);
    ds.decode_sharpening = param<double>("decode_sharpening", ds.decode_sharpening);
    // Decoding per family: a setting for one family must not follow a switch to another
    // (tag16h5 with tag36h11's hamming finds tags in any texture).
    for (const char* flat : { "max_hamming", "min_decision_margin" })
      if (pnh_.hasParam(flat))
        throw TagError(pnh_.resolveName(flat) + " is per family now: set " + pnh_.resolveName("decoding") + "/" +
                       ds.family + "/" + flat + " (docs/perception.md, tag decoding)");
    const FamilyDecoding decoding = familyDecoding(ds.family);
    const std::string per_family = "decoding/" + ds.family + "/";
    ds.max_hamming = param<int>(per_family + "max_hamming", decoding.max_hamming);
    ds.min_decision_margin = param<double>(per_family + "min_decision_margin", decoding.min_decision_margin);
    if (ds.max_hamming > decoding.max_hamming)
      ROS_WARN("%s: ~%smax_hamming %d is above %s's safe %d: expect false tags", prefix_.c_str(), per_family.c_str(),
               ds.max_hamming, ds.family.c_str(), decoding.max_hamming);
    const std::string bad = checkSettings(ds);
    if (!bad.empty())
      throw TagError("~" + bad);
    detector_.reset(new TagDetector(ds));
    loc_settings_.known_height = param<bool>("known_height", loc_settings_.known_height);
    loc_settings_.max_tilt = param<double>("max_tilt", loc_settings_.max_tilt);
    loc_settings_.max_height_error = param<double>("max_height_error", loc_settings_.max_height_error);
    loc_settings_.max_reprojection_error = param<double>("max_reprojection_error",
                                                         loc_settings_.max_reprojection_error);
    const std::string bad_loc = checkSettings(loc_settings_);
    if (!bad_loc.empty())
      throw TagError("~" + bad_loc);

    std::string tags_file;
    if (!pnh_.getParam("tags_file", tags_file))
      throw TagError(pnh_.resolveName("tags_file") + " is not set; give the tag list (config/perception/tags.yaml)");
    tags_ = loadTagList(tags_file);

    // Every robot of the factory by tag (robots move between teams), then this team's own.
    XmlRpc::XmlRpcValue registry;
    if (pnh_.getParam("robot_tags", registry))
    {
      if (registry.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw TagError(pnh_.resolveName("robot_tags") + " must be a map robot: tag id");
      for (auto& kv : registry)
      {
        if (kv.second.getType() != XmlRpc::XmlRpcValue::TypeInt)
          throw TagError(pnh_.resolveName("robot_tags") + "/" + kv.first + ": expected a tag id (whole number)");
        robots_[kv.first].tag = static_cast<int>(kv.second);
      }
    }
    else
      defaults_.push_back("robot_tags=(own robots only: borrowed robots are not localised)");
    for (const auto& r : share_.robots)
    {
      if (r.tag < 0)
        throw TagError(team_ + ": robot " + r.name + " has no `tag:` in the scenario; every robot needs a tag " +
                       "when the overhead camera localises it");
      RobotTrack& t = robots_[r.name];
      if (t.tag >= 0 && t.tag != r.tag)
        throw TagError("robot " + r.name + " has tag " + std::to_string(r.tag) + " in the scenario but " +
                       std::to_string(t.tag) + " in ~robot_tags; regenerate the floor files from the scenario");
      t.tag = r.tag;
      t.expected = true;
    }
    for (const auto& kv : robots_)
    {
      if (tag_to_robot_.count(kv.second.tag))
        throw TagError("tag " + std::to_string(kv.second.tag) + " is on both " + tag_to_robot_[kv.second.tag] +
                       " and " + kv.first + "; tags are unique in the factory");
      tag_to_robot_[kv.second.tag] = kv.first;
      if (kv.second.tag >= detector_->family().size())
        throw TagError("robot " + kv.first + ": tag " + std::to_string(kv.second.tag) + " does not exist in " +
                       detector_->family().name() + " (ids 0.." + std::to_string(detector_->family().size() - 1) + ")");
      const TagMount* m = tags_.find(kv.second.tag);
      if (!m && kv.second.expected)
        throw TagError(tags_file + ": no entry for tag " + std::to_string(kv.second.tag) + " of robot " + kv.first +
                       "; add `- {id: " + std::to_string(kv.second.tag) + ", size: 0.12, name: " + kv.first +
                       ", offset: [0.0, 0.0, 0.12, 0.0]}`");
      if (m && !m->name.empty() && m->name != kv.first)
        throw TagError(tags_file + ": tag " + std::to_string(m->id) + " is named " + m->name +
                       " but the scenario puts it on " + kv.first);
      if (!m)
        ROS_WARN("%s: %s: no entry for tag %d of robot %s: it is not localised if it visits", prefix_.c_str(),
                 tags_file.c_str(), kv.second.tag, kv.first.c_str());
    }
    if (!defaults_.empty())
    {
      std::string all;
      for (const auto& d : defaults_)
        all += (all.empty() ? "" : ", ") + d;
      ROS_INFO("%s: defaults used: %s", prefix_.c_str(), all.c_str());
    }
  }

  std::string expectedList() const
  {
    std::string s;
    for (const auto& kv : robots_)
      if (kv.second.expected)
        s += (s.empty() ? "" : ", ") + kv.first + " (tag " + std::to_string(kv.second.tag) + ")";
    return s.empty() ? "no robot" : s;
  }

  void watchBattery(const std::string& robot)
  {
    RobotTrack& t = robots_[robot];
    if (!t.battery_sub)
      t.battery_sub = nh_.subscribe<sensor_msgs::BatteryState>(
          "/" + robot + "/battery", 1, [this, robot](const sensor_msgs::BatteryStateConstPtr& b) {
            if (std::isfinite(b->percentage))
              robots_[robot].battery = std::max(0.0f, std::min(1.0f, b->percentage));
          });
  }

  // --- inputs -------------------------------------------------------------------------------
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info)
  {
    CameraModel c = cameraModelOf(*info);
    if (c.distortion_model.empty())
      c.distortion_model = "plumb_bob";
    const std::string problem = checkCameraModel(c);
    if (!problem.empty())
    {
      info_problem_ = "camera_info on " + info_sub_.getTopic() + ": " + problem;
      localizer_.reset();
      return;
    }
    info_problem_.clear();
    if (localizer_ && localizer_->camera().width == c.width && localizer_->camera().height == c.height &&
        localizer_->camera().K == c.K && localizer_->camera().D == c.D)
      return;
    localizer_.reset(new TagLocalizer(c, optical_in_map_, loc_settings_));
    ROS_INFO("%s: camera model %dx%d, f = %.1f px (%s)", prefix_.c_str(), c.width, c.height, c.K(0, 0),
             info_sub_.getTopic().c_str());
  }

  void onPlan(const factory_msgs::PlanConstPtr& plan)
  {
    actions_.clear();
    for (const auto& a : plan->actions)
    {
      PlanAction p;
      p.t = a.t;
      p.robot = a.robot;
      p.action = a.action;
      p.to.x = a.to.x;
      p.to.y = a.to.y;
      p.tool = a.tool;
      p.toy = a.toy;
      p.stage = a.stage;
      p.target = a.target;
      actions_.push_back(p);
    }
    commitments_.clear();
    for (const auto& c : plan->commitments)
    {
      PlanCommitment p;
      p.kind = c.kind;
      p.robot_type = c.robot_type;
      p.count = c.count;
      p.step = c.step;
      commitments_.push_back(p);
    }
    has_plan_ = true;
    makespan_ = plan->makespan;
  }

  void onStatus(const factory_msgs::ExecutionStatusConstPtr& s)
  {
    step_ = s->step;
    makespan_ = s->makespan > 0 ? s->makespan : makespan_;
    state_ = s->state;
  }

  void onObstacles(const factory_msgs::ObstacleGridConstPtr& g)
  {
    perceived_.clear();
    for (const auto& c : g->perceived_cells)
    {
      fg::Cell cell;
      cell.x = c.x;
      cell.y = c.y;
      perceived_.push_back(cell);
    }
  }

  // Who belongs to the team now: for the unseen-robot warnings and the labels of ar_view.
  // Localisation itself follows the workspace (a robot is localised by the camera of the
  // workspace it stands in), so a restarted node needs no event history.
  void onTransfer(const factory_msgs::TransferEventConstPtr& e)
  {
    if (e->event == factory_msgs::TransferEvent::TRANSFER_OUT && e->from_team == team_ && robots_.count(e->robot))
    {
      if (robots_[e->robot].expected)
        ROS_INFO("%s: %s lent (transfer_out): no longer expected here", prefix_.c_str(), e->robot.c_str());
      robots_[e->robot].expected = false;
    }
    else if (e->event == factory_msgs::TransferEvent::ROBOT_ARRIVED && e->to_team == team_)
    {
      if (!e->borrowed_as.empty())
        bound_[e->borrowed_as] = e->robot;
      if (!robots_.count(e->robot) || robots_[e->robot].tag < 0)
      {
        ROS_WARN_THROTTLE(5.0,
                          "%s: borrowed robot %s arrived but its tag is unknown (not in ~robot_tags): it "
                          "cannot be localised",
                          prefix_.c_str(), e->robot.c_str());
        return;
      }
      robots_[e->robot].expected = true;
      robots_[e->robot].expected_since = ros::Time::now();
      watchBattery(e->robot);
      ROS_INFO("%s: %s arrived (borrowed as %s): localising it here", prefix_.c_str(), e->robot.c_str(),
               e->borrowed_as.c_str());
    }
  }

  void onCheck(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    if (!image_seen_ && (now - started_).toSec() > info_timeout_)
      ROS_WARN_THROTTLE(10.0, "%s: no image on %s for %.1f s; is the camera up?", prefix_.c_str(),
                        image_sub_.getTopic().c_str(), (now - started_).toSec());
    if (!image_seen_)
      return;
    // One throttled line naming every robot overdue (a throttle per call site would name one).
    std::vector<std::string> overdue;
    for (const auto& kv : robots_)
    {
      const RobotTrack& t = kv.second;
      if (!t.expected)
        continue;
      const ros::Time since = std::max(t.last_seen, std::max(t.expected_since, started_));
      const double age = (now - since).toSec();
      if (age > stale_warning_)
      {
        char item[96];
        std::snprintf(item, sizeof(item), "%s (tag %d) for %.1f s", kv.first.c_str(), t.tag, age);
        overdue.push_back(item);
      }
    }
    if (!overdue.empty())
      ROS_WARN_THROTTLE(5.0,
                        "%s: not localised: %s (expected every frame): occluded, out of view, or outside "
                        "%s's workspace; their poses are stale",
                        prefix_.c_str(), join(overdue).c_str(), team_.c_str());
  }

  // --- the frame ----------------------------------------------------------------------------
  void onImage(const sensor_msgs::ImageConstPtr& msg)
  {
    image_seen_ = true;
    RawImage raw;
    raw.width = static_cast<int>(msg->width);
    raw.height = static_cast<int>(msg->height);
    raw.step = msg->step;
    raw.encoding = msg->encoding;
    raw.data = msg->data.data();
    raw.size = msg->data.size();
    const std::string bad = detector_->checkInput(raw);
    if (!bad.empty())
    {
      ROS_WARN_THROTTLE(5.0, "%s: image on %s rejected: %s; no poses from it", prefix_.c_str(),
                        image_sub_.getTopic().c_str(), bad.c_str());
      return;
    }
    if (first_image_.isZero())
      first_image_ = ros::Time::now();
    // Publishers connect in any order at start-up: a missing camera_info is news only after a while.
    const bool settled = (ros::Time::now() - first_image_).toSec() > info_timeout_;
    if (!localizer_)
    {
      if (!settled)
        return;
      if (!info_problem_.empty())
        ROS_WARN_THROTTLE(5.0, "%s: %s; no poses until it is fixed", prefix_.c_str(), info_problem_.c_str());
      else
        ROS_WARN_THROTTLE(5.0,
                          "%s: images arrive but no camera_info on %s; no poses until the camera driver "
                          "publishes it (check its camera_info_url)",
                          prefix_.c_str(), info_sub_.getTopic().c_str());
      return;
    }
    const CameraModel& cam = localizer_->camera();
    if (cam.width != raw.width || cam.height != raw.height)
    {
      ROS_WARN_THROTTLE(5.0,
                        "%s: camera_info is for %dx%d but the image is %dx%d; no poses (the calibration "
                        "belongs to another resolution)",
                        prefix_.c_str(), cam.width, cam.height, raw.width, raw.height);
      return;
    }
    if (!msg->header.frame_id.empty() && msg->header.frame_id != optical_frame_)
    {
      ROS_WARN_THROTTLE(5.0, "%s: image frame '%s' is not %s, the frame this node is calibrated for; no poses",
                        prefix_.c_str(), printable(msg->header.frame_id).c_str(), optical_frame_.c_str());
      return;
    }
    const cv::Mat gray = toGray(raw);
    const std::vector<TagDetection> found = detector_->detect(gray);
    const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;

    factory_msgs::RobotPoseArray poses;
    poses.header.stamp = stamp;
    poses.header.frame_id = map_frame_;
    factory_msgs::TagDetectionArray detections;
    detections.header = msg->header;
    detections.header.stamp = stamp;
    detections.family = detector_->family().name();
    std::vector<std::string> unknown, rejected;
    std::set<std::string> seen;
    std::vector<std::array<cv::Point2d, 4>> other_tags;
    std::map<std::string, const TagDetection*> robot_detection;
    const auto inside = [this](const fg::Pose2D& p) { return insideWorkspace(p); };
    for (const JudgedTag& judged : judgeTags(found, tag_to_robot_, tags_, *localizer_, team_, inside))
    {
      const TagDetection& d = *judged.detection;
      factory_msgs::TagDetection out;
      out.id = d.id;
      out.hamming = d.hamming;
      out.decision_margin = d.decision_margin;
      for (int k = 0; k < 4; ++k)
      {
        out.corners[2 * k] = d.corners[k].x;
        out.corners[2 * k + 1] = d.corners[k].y;
      }
      out.centre[0] = d.centre.x;
      out.centre[1] = d.centre.y;
      out.robot = judged.robot;
      out.rejected = judged.reason;
      switch (judged.verdict)
      {
        case TagVerdict::NOT_OURS:
          unknown.push_back(std::to_string(d.id));
          other_tags.push_back(d.corners);
          break;
        case TagVerdict::OUTSIDE_WORKSPACE: other_tags.push_back(d.corners); break;
        case TagVerdict::LOCALISED:
          out.localised = true;
          seen.insert(judged.robot);
          robot_detection[judged.robot] = &d;
          publishPose(judged.robot, d, judged.estimate, stamp, poses);
          break;
        case TagVerdict::DUPLICATE:
        case TagVerdict::NO_MOUNT:
        case TagVerdict::UNUSABLE: break;
      }
      if (warnsOfMissingPose(judged.verdict))
        rejected.push_back(judged.reason);
      detections.detections.push_back(out);
    }
    poses_pub_.publish(poses);
    detections_pub_.publish(detections);

    if (found.empty() && settled)
      ROS_WARN_THROTTLE(5.0, "%s: no tags in the image on %s (lights off, lens covered, camera moved?)",
                        prefix_.c_str(), image_sub_.getTopic().c_str());
    if (!unknown.empty())
      ROS_WARN_THROTTLE(5.0,
                        "%s: tag(s) %s are on no robot this camera localises (its team's robots and "
                        "the factory's exchangeable ones, ~robot_tags); ignored",
                        prefix_.c_str(), join(unknown).c_str());
    if (!rejected.empty())
      ROS_WARN_THROTTLE(5.0, "%s: no pose from %s", prefix_.c_str(), join(rejected).c_str());

    const ros::Time now = ros::Time::now();
    const bool fast = view_pub_.getNumSubscribers() > 0 && (now - last_view_).toSec() >= 1.0 / view_rate_;
    const bool slow = (slow_view_pub_.getNumSubscribers() > 0 || slow_jpeg_pub_.getNumSubscribers() > 0) &&
                      (now - last_slow_view_).toSec() >= 1.0 / slow_view_rate_;
    if (fast || slow)
    {
      cv::Mat rgb = toRgb(raw);
      drawArView(rgb, *localizer_, scene(seen, robot_detection, other_tags, stamp));
      if (fast)
      {
        last_view_ = now;
        view_pub_.publish(toImage(rgb, msg->header, stamp));
      }
      if (slow)
      {
        last_slow_view_ = now;
        cv::Mat small;
        cv::resize(rgb, small, cv::Size(), slow_view_scale_, slow_view_scale_, cv::INTER_AREA);
        if (slow_view_pub_.getNumSubscribers() > 0)
          slow_view_pub_.publish(toImage(small, msg->header, stamp));
        if (slow_jpeg_pub_.getNumSubscribers() > 0)
          slow_jpeg_pub_.publish(toJpeg(small, msg->header, stamp));
      }
    }
  }

  bool insideWorkspace(const fg::Pose2D& p) const
  {
    const fg::Point2D l = share_.geometry.toLocal({ p.x, p.y });
    const double w = share_.geometry.width * share_.geometry.cell_size;
    const double h = share_.geometry.height * share_.geometry.cell_size;
    return l.x >= -margin_ && l.x <= w + margin_ && l.y >= -margin_ && l.y <= h + margin_;
  }

  void publishPose(const std::string& robot, const TagDetection& d, const RobotPoseEstimate& est,
                   const ros::Time& stamp, factory_msgs::RobotPoseArray& poses)
  {
    RobotTrack& t = robots_[robot];
    if (!t.localised_here)
      ROS_INFO("%s: localising %s (tag %d) at (%.2f, %.2f) m", prefix_.c_str(), robot.c_str(), d.id, est.pose.x,
               est.pose.y);
    t.localised_here = true;
    t.last_seen = ros::Time::now();
    t.pose = est.pose;
    const cv::Affine3d base = poseFromXyzRpy(est.pose.x, est.pose.y, 0.0, 0.0, 0.0, est.pose.yaw);
    const geometry_msgs::TransformStamped tf = toTransform(base, map_frame_, robot + "/base_link", stamp);
    if (publish_tf_)
      tf_.sendTransform(tf);
    factory_msgs::RobotPose p;
    p.header = poses.header;
    p.robot = robot;
    p.tag_id = d.id;
    p.pose.position.x = tf.transform.translation.x;
    p.pose.position.y = tf.transform.translation.y;
    p.pose.position.z = 0.0;
    p.pose.orientation = tf.transform.rotation;
    const fg::Cell c = share_.geometry.cellAt(est.pose.x, est.pose.y);
    if (share_.geometry.contains(c))
    {
      p.cell.x = c.x;
      p.cell.y = c.y;
    }
    p.confidence = est.quality;
    poses.poses.push_back(p);
  }

  ArScene scene(const std::set<std::string>& seen, const std::map<std::string, const TagDetection*>& detections,
                const std::vector<std::array<cv::Point2d, 4>>& other_tags, const ros::Time& stamp)
  {
    ArScene s;
    s.team = team_;
    s.share = share_;
    s.perceived = perceived_;
    s.other_tags = other_tags;
    s.has_plan = has_plan_;
    if (has_plan_)
      s.plan = planProgress(share_, actions_, commitments_, std::max(0, step_), bound_);
    std::ostringstream status;
    if (!state_.empty())
      status << "step " << step_ << "/" << makespan_ << " " << state_;
    else if (has_plan_)
      status << "plan of " << makespan_ << " steps, not started";
    s.status = status.str();
    for (const auto& kv : robots_)
    {
      const RobotTrack& t = kv.second;
      if (!t.expected && !seen.count(kv.first))
        continue;
      ArRobot r;
      r.name = kv.first;
      r.seen = seen.count(kv.first) > 0;
      r.age = t.last_seen.isZero() ? -1.0 : std::max(0.0, (stamp - t.last_seen).toSec());
      r.pose = t.pose;
      const auto d = detections.find(kv.first);
      if (d != detections.end())
      {
        r.has_corners = true;
        r.corners = d->second->corners;
      }
      const auto tool = s.plan.tools.find(kv.first);
      if (tool != s.plan.tools.end())
        r.tool = tool->second;
      r.battery = t.battery;
      s.robots.push_back(r);
    }
    return s;
  }

  static sensor_msgs::CompressedImagePtr toJpeg(const cv::Mat& rgb, const std_msgs::Header& header,
                                                const ros::Time& stamp)
  {
    sensor_msgs::CompressedImagePtr out(new sensor_msgs::CompressedImage);
    out->header = header;
    out->header.stamp = stamp;
    out->format = "rgb8; jpeg compressed bgr8";
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::imencode(".jpg", bgr, out->data, { cv::IMWRITE_JPEG_QUALITY, 80 });
    return out;
  }

  static sensor_msgs::ImagePtr toImage(const cv::Mat& rgb, const std_msgs::Header& header, const ros::Time& stamp)
  {
    std_msgs::Header h = header;
    h.stamp = stamp;
    return cv_bridge::CvImage(h, "rgb8", rgb).toImageMsg();
  }

  static std::string join(const std::vector<std::string>& v)
  {
    std::string s;
    for (const auto& x : v)
      s += (s.empty() ? "" : "; ") + x;
    return s;
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  image_transport::Subscriber image_sub_;
  image_transport::Publisher view_pub_, slow_view_pub_;
  ros::Publisher slow_jpeg_pub_;
  ros::Subscriber info_sub_, plan_sub_, status_sub_, obstacles_sub_, transfer_sub_;
  ros::Publisher poses_pub_, detections_pub_;
  ros::Timer check_timer_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;

  std::string team_, prefix_ = "ar_localization", map_frame_, camera_frame_, optical_frame_;
  std::vector<std::string> defaults_;
  TeamWorkspace share_;
  TagList tags_;
  std::map<std::string, RobotTrack> robots_;
  std::map<int, std::string> tag_to_robot_;
  std::map<std::string, std::string> bound_;
  std::unique_ptr<TagDetector> detector_;
  std::unique_ptr<TagLocalizer> localizer_;
  LocalizerSettings loc_settings_;
  cv::Affine3d camera_in_map_, optical_in_map_;
  std::string info_problem_;
  bool publish_tf_ = true, image_seen_ = false, has_plan_ = false;
  double margin_ = 0.25, view_rate_ = 5.0, slow_view_rate_ = 1.0, slow_view_scale_ = 0.5;
  double stale_warning_ = 2.0, info_timeout_ = 3.0;
  ros::Time started_, first_image_, last_view_, last_slow_view_;
  std::vector<PlanAction> actions_;
  std::vector<PlanCommitment> commitments_;
  std::vector<fg::Cell> perceived_;
  int step_ = 0, makespan_ = 0;
  std::string state_;
};

}  // namespace factory_perception

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ar_localization");
  factory_perception::ArLocalizationNode node;
  if (!node.start())
  {
    factory_perception::drainRosout();
    return 2;
  }
  ros::spin();
  return 0;
}
