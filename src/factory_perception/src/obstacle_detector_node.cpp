// obstacle_detector: the thin ROS node around the obstacle library, one per team
// (<team>/obstacle_detector). In: kinect/depth/points (organised PointCloud2), its frame's pose
// in <team>/workspace from tf2 at the cloud's stamp, kinect/depth/camera_info (optional),
// robot poses (~robot_pose_source). Out: latched `obstacles` (ObstacleGrid, on change),
// latched `obstacle_grid` (OccupancyGrid: occupied / free / unknown), latched
// `obstacle_markers` (MarkerArray) and `diagnostics`. No PCL header here. See
// docs/perception.md for the parameters.
#include <factory_perception/cloud_msg.h>
#include <factory_perception/node_util.h>
#include <factory_perception/obstacle_detector.h>
#include <factory_perception/team_workspace.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <factory_msgs/ObstacleGrid.h>
#include <factory_msgs/RobotPoseArray.h>
#include <factory_msgs/TransferEvent.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace factory_perception
{
namespace
{
std::string cellList(const std::vector<Cell>& cells)
{
  std::string out;
  for (const Cell& c : cells)
    out += (out.empty() ? "" : " ") + factory_geometry::formatCell(c);
  return out.empty() ? "none" : out;
}
}  // namespace

class ObstacleDetectorNode
{
public:
  ObstacleDetectorNode() : pnh_("~"), tf_listener_(tf_buffer_) {}

  // "" when ready, else the one line to log FATAL (nothing is advertised before).
  std::string setUp()
  {
    try
    {
      workspace_ = parseTeamWorkspace(readKeptShare(pnh_), pnh_.resolveName("scenario_yaml"), "");
    }
    catch (const WorkspaceError& e)
    {
      return e.what();
    }
    team_ = workspace_.team;
    workspace_frame_ = team_ + "/workspace";
    camera_frame_ = pnh_.param<std::string>("camera_frame", team_ + "/kinect_optical_frame");

    std::vector<std::string> defaults;
    auto number = [&](const char* name, double& value) {
      if (!pnh_.getParam(name, value))
        defaults.push_back(std::string(name) + " " + std::to_string(value));
    };
    auto whole = [&](const char* name, int& value) {
      if (!pnh_.getParam(name, value))
        defaults.push_back(std::string(name) + " " + std::to_string(value));
    };
    ObstacleDetectorSettings& s = settings_;
    int width = int(s.cloud_width), height = int(s.cloud_height);
    whole("cloud_width", width);
    whole("cloud_height", height);
    s.cloud_width = std::uint32_t(std::max(0, width));
    s.cloud_height = std::uint32_t(std::max(0, height));
    number("min_valid_fraction", s.min_valid_fraction);
    number("min_height", s.min_height);
    number("max_height", s.max_height);
    number("floor_band", s.floor_band);
    number("column_size", s.column_size);
    number("min_obstacle_area", s.min_obstacle_area);
    number("depth_noise", s.depth_noise);
    number("depth_quantisation", s.depth_quantisation);
    number("noise_sigmas", s.noise_sigmas);
    whole("min_column_points", s.min_column_points);
    number("min_obstacle_height", s.min_obstacle_height);
    number("min_column_fill", s.min_column_fill);
    number("column_obstacle_ratio", s.column_obstacle_ratio);
    number("min_visible_fraction", s.min_visible_fraction);
    number("edge_margin", s.edge_margin);
    number("min_evidence", s.min_evidence);
    whole("min_obstacle_columns", s.min_obstacle_columns);
    whole("frames_to_occupy", s.frames_to_occupy);
    whole("frames_to_free", s.frames_to_free);
    number("robot_margin", s.robot_margin);
    if (!pnh_.getParam("fit_floor", s.fit_floor))
      defaults.push_back(std::string("fit_floor ") + (s.fit_floor ? "true" : "false"));
    number("floor_fit_band", s.floor_fit_band);
    number("floor_fit_margin", s.floor_fit_margin);
    number("floor_voxel", s.floor_voxel);
    number("floor_distance", s.floor_distance);
    whole("floor_iterations", s.floor_iterations);
    whole("min_floor_inliers", s.min_floor_inliers);
    number("min_floor_fraction", s.min_floor_fraction);
    number("max_floor_tilt", s.max_floor_tilt);
    number("max_floor_offset", s.max_floor_offset);
    number("refit_offset", s.refit_offset);
    whole("refit_frames", s.refit_frames);
    whole("refit_retry_frames", s.refit_retry_frames);
    number("pose_change_translation", s.pose_change_translation);
    number("pose_change_rotation", s.pose_change_rotation);
    number("tf_timeout", tf_timeout_s_);
    number("robot_wait", robot_wait_s_);
    number("robot_pose_timeout", robot_pose_timeout_s_);
    number("cloud_timeout", cloud_timeout_s_);
    if (!pnh_.getParam("robot_pose_source", pose_source_))
      defaults.push_back("robot_pose_source " + pose_source_);
    if (!pnh_.getParam("ground_truth_topic", ground_truth_topic_))
      defaults.push_back("ground_truth_topic " + ground_truth_topic_);
    if (width < 0 || height < 0)
      return "~cloud_width/~cloud_height must be >= 0 (0 accepts any)";
    const std::string bad = checkSettings(s);
    if (!bad.empty())
      return "~" + bad;
    if (!(tf_timeout_s_ >= 0) || !(robot_wait_s_ >= 0) || !(robot_pose_timeout_s_ > 0) || !(cloud_timeout_s_ > 0))
      return "~tf_timeout and ~robot_wait must be >= 0 s, ~robot_pose_timeout and ~cloud_timeout > 0 s";
    static const std::set<std::string> sources = { "tf", "robot_poses", "ground_truth", "none" };
    if (!sources.count(pose_source_))
      return "~robot_pose_source: '" + pose_source_ + "' is not one of tf, robot_poses, ground_truth, none";
    if (pose_source_ == "ground_truth" && ground_truth_topic_.find("{robot}") == std::string::npos)
      return "~ground_truth_topic: '" + ground_truth_topic_ + "' has no {robot} (e.g. /{robot}/ground_truth)";
    if (!defaults.empty())
    {
      std::string list;
      for (const std::string& d : defaults)
        list += (list.empty() ? "" : ", ") + d;
      ROS_INFO("%s: obstacle_detector defaults used: %s", team_.c_str(), list.c_str());
    }

    obstacles_pub_ = nh_.advertise<factory_msgs::ObstacleGrid>("obstacles", 1, true);
    grid_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("obstacle_grid", 1, true);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("obstacle_markers", 1, true);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 5);
    info_sub_ = nh_.subscribe("kinect/depth/camera_info", 1, &ObstacleDetectorNode::onCameraInfo, this);
    if (pose_source_ == "robot_poses")
      poses_sub_ = nh_.subscribe("robot_poses", 5, &ObstacleDetectorNode::onRobotPoses, this);
    if (pose_source_ == "ground_truth")
      for (const TeamRobot& r : workspace_.robots)
      {
        std::string topic = ground_truth_topic_;
        topic.replace(topic.find("{robot}"), 7, r.name);
        truth_subs_.push_back(
            nh_.subscribe<nav_msgs::Odometry>(topic, 5, [this, r](const nav_msgs::Odometry::ConstPtr& m) {
              onGroundTruth(r.name, *m);
            }));
      }
    transfer_sub_ = nh_.subscribe("transfer_events", 20, &ObstacleDetectorNode::onTransfer, this);
    cloud_sub_ = nh_.subscribe("kinect/depth/points", 1, &ObstacleDetectorNode::onCloud, this);
    diagnostics_timer_ = nh_.createTimer(ros::Duration(1.0), &ObstacleDetectorNode::onDiagnostics, this);
    started_ = ros::Time::now();
    last_diagnostics_ = started_;
    // the scenario's obstacles are known before the first cloud
    publishGrid(ros::Time::now(), std::vector<CellState>(), true);
    ROS_INFO("%s: obstacle detector up: %dx%d cells of %.2f m, %zu scenario obstacle(s), camera %s, robots "
             "from %s",
             team_.c_str(), workspace_.geometry.width, workspace_.geometry.height, workspace_.geometry.cell_size,
             workspace_.obstacles.size(), camera_frame_.c_str(), pose_source_.c_str());
    return "";
  }

private:
  struct TrackedPose
  {
    double x = 0.0, y = 0.0;  // [m] workspace frame
    ros::Time stamp;
  };

  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& m)
  {
    if (detector_ || m->K[0] <= 0.0 || m->K[4] <= 0.0 || m->width == 0 || m->height == 0)
      return;
    settings_.camera.width = m->width;
    settings_.camera.height = m->height;
    settings_.camera.fx = m->K[0];
    settings_.camera.cx = m->K[2];
    settings_.camera.fy = m->K[4];
    settings_.camera.cy = m->K[5];
    have_camera_info_ = true;
  }

  void onRobotPoses(const factory_msgs::RobotPoseArray::ConstPtr& m)
  {
    std::lock_guard<std::mutex> lock(poses_mutex_);
    for (const factory_msgs::RobotPose& p : m->poses)
    {
      const factory_geometry::Point2D local =
          workspace_.geometry.toLocal(factory_geometry::Point2D{ p.pose.position.x, p.pose.position.y });
      poses_[p.robot] = TrackedPose{ local.x, local.y, p.header.stamp.isZero() ? m->header.stamp : p.header.stamp };
    }
  }

  void onGroundTruth(const std::string& robot, const nav_msgs::Odometry& m)
  {
    const factory_geometry::Point2D local =
        workspace_.geometry.toLocal(factory_geometry::Point2D{ m.pose.pose.position.x, m.pose.pose.position.y });
    std::lock_guard<std::mutex> lock(poses_mutex_);
    poses_[robot] = TrackedPose{ local.x, local.y, m.header.stamp };
  }

  // A robot brought to our pit stop: until a pose of it comes (the camera must find its tag
  // first), the Kinect sees a body no pose masks, beside the pit stop where it parks.
  void onTransfer(const factory_msgs::TransferEvent::ConstPtr& e)
  {
    if (e->event != factory_msgs::TransferEvent::ROBOT_ARRIVED || e->to_team != team_)
      return;
    std::lock_guard<std::mutex> lock(poses_mutex_);
    arriving_[e->robot] = ros::Time::now();
  }

  // Every `<robot>/base_link` tf knows, in the workspace frame: the team's robots and any robot
  // another team lent us. At the cloud's stamp where tf has it (a moving robot is where the
  // camera saw it), else the latest.
  void updatePosesFromTf(const ros::Time& stamp)
  {
    std::vector<std::string> frames;
    tf_buffer_._getFrameStrings(frames);
    const std::string suffix = "/base_link";
    for (const std::string& f : frames)
    {
      if (f.size() <= suffix.size() || f.compare(f.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      for (const ros::Time& at : { stamp, ros::Time(0) })
      {
        try
        {
          const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(workspace_frame_, f, at);
          std::lock_guard<std::mutex> lock(poses_mutex_);
          poses_[f.substr(0, f.size() - suffix.size())] = TrackedPose{ t.transform.translation.x,
                                                                       t.transform.translation.y, t.header.stamp };
          break;
        }
        catch (const tf2::TransformException&)
        {
        }
      }
    }
  }

  std::vector<RobotFootprint> footprints(const ros::Time& now, std::vector<std::string>* missing,
                                         std::vector<std::string>* stale)
  {
    std::lock_guard<std::mutex> lock(poses_mutex_);
    std::vector<RobotFootprint> out;
    for (const auto& kv : poses_)
    {
      double radius = workspace_.max_robot_radius;
      bool own = false;
      for (const TeamRobot& r : workspace_.robots)
        if (r.name == kv.first)
        {
          radius = r.radius;
          own = true;
        }
      // a stale pose still masks where the robot was last seen: it is likelier there than gone;
      // only the team's own robots are worth a warning (a visitor's pose goes stale once it
      // leaves this camera's view)
      if ((now - kv.second.stamp).toSec() > robot_pose_timeout_s_)
      {
        if (own)
          stale->push_back(kv.first);
        else
          ROS_DEBUG_THROTTLE(10.0, "%s: pose of visiting robot %s is stale; masking its last cells", team_.c_str(),
                             kv.first.c_str());
      }
      out.push_back(RobotFootprint{ kv.first, kv.second.x, kv.second.y, radius });
    }
    for (const TeamRobot& r : workspace_.robots)
      if (!poses_.count(r.name))
        missing->push_back(r.name);
    // an arrived robot without a pose since its arrival masks the whole pit stop (it parks off
    // the centre) and freezes its neighbours, for up to robot_wait
    for (auto it = arriving_.begin(); it != arriving_.end();)
    {
      const auto pose = poses_.find(it->first);
      if (pose != poses_.end() && pose->second.stamp >= it->second)
        it = arriving_.erase(it);
      else if ((now - it->second).toSec() > robot_wait_s_)
      {
        ROS_WARN("%s: %s arrived at the pit stop %.0f s ago and has no pose yet (from %s): no longer masking "
                 "the pit stop for it",
                 team_.c_str(), it->first.c_str(), robot_wait_s_, pose_source_.c_str());
        it = arriving_.erase(it);
      }
      else
      {
        const factory_geometry::Point2D c = workspace_.geometry.cellCentreLocal(workspace_.pit_stop);
        out.push_back(
            RobotFootprint{ it->first, c.x, c.y, workspace_.max_robot_radius + workspace_.geometry.cell_size / 2 });
        ++it;
      }
    }
    return out;
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg)
  {
    ++clouds_;
    const ros::Time now = ros::Time::now();
    last_cloud_ = now;
    // --- robots first: an untracked robot must not become an obstacle
    if (pose_source_ == "tf")
      updatePosesFromTf(msg->header.stamp);
    std::vector<std::string> missing, stale;
    std::vector<RobotFootprint> robots;
    if (pose_source_ != "none")
      robots = footprints(now, &missing, &stale);
    if (!missing.empty() && (now - started_).toSec() < robot_wait_s_)
    {
      ROS_INFO_THROTTLE(5.0, "%s: waiting for the poses of %s (from %s) before the first map", team_.c_str(),
                        join(missing).c_str(), pose_source_.c_str());
      return;
    }
    if (!missing.empty())
      ROS_WARN_THROTTLE(10.0, "%s: no pose of %s after %.0f s (from %s): their cells may be reported as obstacles",
                        team_.c_str(), join(missing).c_str(), robot_wait_s_, pose_source_.c_str());
    if (!stale.empty())
      ROS_WARN_THROTTLE(10.0, "%s: poses of %s older than %.1f s; masking their last known cells", team_.c_str(),
                        join(stale).c_str(), robot_pose_timeout_s_);

    // --- the cloud's layout and frame, before tf or PCL see it
    CloudView view = viewOf(*msg);
    const std::string bad =
        checkCloudLayout(view, CloudExpectation{ settings_.cloud_width, settings_.cloud_height, camera_frame_ },
                         nullptr);
    if (!bad.empty())
    {
      reject(bad);
      return;
    }

    // --- the cloud frame's pose in the workspace at the cloud's stamp
    CameraPose pose;
    try
    {
      const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(workspace_frame_, msg->header.frame_id,
                                                                           msg->header.stamp,
                                                                           ros::Duration(tf_timeout_s_));
      const auto& q = t.transform.rotation;
      pose = poseFromQuaternion(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z, q.x,
                                q.y, q.z, q.w);
    }
    catch (const tf2::TransformException& e)
    {
      reject("no tf " + workspace_frame_ + " <- " + msg->header.frame_id + " at the cloud's stamp (" + e.what() +
             "); is the Kinect's static tf published (calibration) and the clock right?");
      return;
    }
    if (!detector_)
    {
      if (!have_camera_info_)
        ROS_WARN("%s: no camera_info on %s yet; using the Kinect v1 default intrinsics (fx %.0f)", team_.c_str(),
                 info_sub_.getTopic().c_str(), settings_.camera.fx);
      detector_.reset(new ObstacleDetector(workspace_, settings_));
    }

    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Cell> before = detector_->perceivedCells();
    const FrameResult r = detector_->process(view, pose, robots, camera_frame_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok)
    {
      reject(r.error);
      return;
    }
    ++processed_;
    ms_sum_ += ms;
    ms_count_++;
    last_error_.clear();
    const FloorFit& f = detector_->floor();
    if (r.refitted)
    {
      if (f.valid)
        ROS_INFO("%s: floor fitted (fit %d): tilt %.2f deg, offset %+.1f cm, residual %.1f cm", team_.c_str(), f.fits,
                 f.tilt * 180 / M_PI, f.offset * 100, f.residual * 100);
      else
        ROS_WARN("%s: floor fit failed: %s; using the calibrated pose as it is", team_.c_str(), f.error.c_str());
    }
    if (!resolution_said_)  // once: what this camera pose can and cannot see
    {
      resolution_said_ = true;
      const std::vector<Cell> unresolved = detector_->unresolvedCells();
      ROS_INFO("%s: columns of %.1f cm; height threshold %.1f..%.1f cm over the grid (depth noise)", team_.c_str(),
               detector_->columnSize() * 100, settings_.min_height * 100, detector_->maxHeightThreshold() * 100);
      if (!unresolved.empty())
        ROS_WARN("%s: %zu cell(s) %s cannot be resolved from this camera pose (too few pixels a column at their "
                 "range, out of view, or a threshold above min_obstacle_height %.1f cm): reported unknown, never free",
                 team_.c_str(), unresolved.size(), cellList(unresolved).c_str(), settings_.min_obstacle_height * 100);
    }
    const std::vector<CellState> states = detector_->states();
    if (r.changed)
      ROS_INFO("%s: perceived obstacles now %s (were %s)", team_.c_str(), cellList(detector_->perceivedCells()).c_str(),
               cellList(before).c_str());
    publishGrid(msg->header.stamp, states, r.changed || first_map_);
    first_map_ = false;
  }

  static std::string join(const std::vector<std::string>& names)
  {
    std::string out;
    for (const std::string& n : names)
      out += (out.empty() ? "" : ", ") + n;
    return out;
  }

  // One warning per kind of problem every 5 s (a kind: the reason's first words), so a second
  // problem is not hidden behind the first one's throttle.
  void reject(const std::string& why)
  {
    ++rejected_;
    last_error_ = why;
    const std::string kind = why.substr(0, std::min<std::size_t>(why.size(), 20));
    const ros::Time now = ros::Time::now();
    auto it = warned_.find(kind);
    if (it != warned_.end() && (now - it->second).toSec() < 5.0)
      return;
    warned_[kind] = now;
    ROS_WARN("%s: cloud ignored, last good map kept: %s", team_.c_str(), why.c_str());
  }

  void publishGrid(const ros::Time& stamp, const std::vector<CellState>& states, bool obstacles_changed)
  {
    const std::vector<Cell> perceived = detector_ ? detector_->perceivedCells() : std::vector<Cell>();
    if (obstacles_changed)
    {
      factory_msgs::ObstacleGrid g;
      g.header.stamp = stamp;
      g.header.frame_id = workspace_frame_;
      g.team = team_;
      g.width = workspace_.geometry.width;
      g.height = workspace_.geometry.height;
      g.cell_size = workspace_.geometry.cell_size;
      for (const Cell& c : workspace_.obstacles)
        g.static_cells.push_back(toMsg(c));
      for (const Cell& c : perceived)
        g.perceived_cells.push_back(toMsg(c));
      obstacles_pub_.publish(g);
    }
    if (!obstacles_changed && states == last_states_)
      return;
    last_states_ = states;
    nav_msgs::OccupancyGrid grid;
    grid.header.stamp = stamp;
    grid.header.frame_id = workspace_frame_;
    grid.info.map_load_time = stamp;
    grid.info.resolution = float(workspace_.geometry.cell_size);
    grid.info.width = workspace_.geometry.width;
    grid.info.height = workspace_.geometry.height;
    grid.info.origin.orientation.w = 1.0;
    std::set<std::pair<int, int>> fixed;
    for (const Cell& c : workspace_.obstacles)
      fixed.insert({ c.x, c.y });
    for (int y = 1; y <= workspace_.geometry.height; ++y)
      for (int x = 1; x <= workspace_.geometry.width; ++x)
      {
        const std::size_t i = std::size_t((y - 1) * workspace_.geometry.width + (x - 1));
        const CellState s = i < states.size() ? states[i]
                                              : (fixed.count({ x, y }) ? CellState::Occupied : CellState::Unknown);
        grid.data.push_back(s == CellState::Occupied ? 100 : s == CellState::Free ? 0 : -1);
      }
    grid_pub_.publish(grid);
    markers_pub_.publish(markers(stamp, grid, perceived));
  }

  static factory_msgs::Cell toMsg(const Cell& c)
  {
    factory_msgs::Cell m;
    m.x = c.x;
    m.y = c.y;
    return m;
  }

  visualization_msgs::MarkerArray markers(const ros::Time& stamp, const nav_msgs::OccupancyGrid& grid,
                                          const std::vector<Cell>& perceived) const
  {
    visualization_msgs::MarkerArray out;
    const double c = workspace_.geometry.cell_size;
    auto layer = [&](int id, const char* ns, float r, float g, float b, float a, double height) {
      visualization_msgs::Marker m;
      m.header.stamp = stamp;
      m.header.frame_id = workspace_frame_;
      m.ns = team_ + "/" + ns;
      m.id = id;
      m.type = visualization_msgs::Marker::CUBE_LIST;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.scale.x = c * 0.9;
      m.scale.y = c * 0.9;
      m.scale.z = height;
      m.color.r = r;
      m.color.g = g;
      m.color.b = b;
      m.color.a = a;
      return m;
    };
    visualization_msgs::Marker seen = layer(0, "perceived_obstacles", 0.9f, 0.2f, 0.1f, 0.8f, 0.10);
    visualization_msgs::Marker fixed = layer(1, "scenario_obstacles", 0.4f, 0.4f, 0.4f, 0.8f, 0.10);
    visualization_msgs::Marker unknown = layer(2, "unknown_cells", 0.6f, 0.6f, 0.9f, 0.3f, 0.01);
    std::set<std::pair<int, int>> p;
    for (const Cell& cell : perceived)
      p.insert({ cell.x, cell.y });
    for (int y = 1; y <= workspace_.geometry.height; ++y)
      for (int x = 1; x <= workspace_.geometry.width; ++x)
      {
        const factory_geometry::Point2D centre = workspace_.geometry.cellCentreLocal(Cell{ x, y });
        geometry_msgs::Point pt;
        pt.x = centre.x;
        pt.y = centre.y;
        const std::int8_t v = grid.data[std::size_t((y - 1) * workspace_.geometry.width + (x - 1))];
        if (v == 100)
        {
          pt.z = 0.05;
          (p.count({ x, y }) ? seen : fixed).points.push_back(pt);
        }
        else if (v < 0)
        {
          pt.z = 0.005;
          unknown.points.push_back(pt);
        }
      }
    for (visualization_msgs::Marker* m : { &seen, &fixed, &unknown })
    {
      if (m->points.empty())
        m->action = visualization_msgs::Marker::DELETE;
      out.markers.push_back(*m);
    }
    return out;
  }

  void onDiagnostics(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = now;
    diagnostic_msgs::DiagnosticStatus st;
    st.name = team_ + "/obstacle_detector";
    st.hardware_id = camera_frame_;
    const double window = (now - last_diagnostics_).toSec();
    const double rate = window > 0 ? (processed_ - processed_at_last_) / window : 0.0;
    const bool silent = last_cloud_.isZero() ? (now - started_).toSec() > cloud_timeout_s_
                                             : (now - last_cloud_).toSec() > cloud_timeout_s_;
    if (silent)
    {
      st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      st.message = "no cloud on " + cloud_sub_.getTopic();
      ROS_WARN_THROTTLE(5.0, "%s: no cloud on %s for %.1f s (expected every 0.1 s or faster)", team_.c_str(),
                        cloud_sub_.getTopic().c_str(), (now - (last_cloud_.isZero() ? started_ : last_cloud_)).toSec());
    }
    else if (!last_error_.empty())
    {
      st.level = diagnostic_msgs::DiagnosticStatus::WARN;
      st.message = last_error_;
    }
    else if (detector_ && settings_.fit_floor && !detector_->floor().valid)
    {
      st.level = diagnostic_msgs::DiagnosticStatus::WARN;
      st.message = "no floor fit: " + detector_->floor().error;
    }
    else
    {
      st.level = diagnostic_msgs::DiagnosticStatus::OK;
      st.message = "ok";
    }
    auto kv = [&st](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue p;
      p.key = k;
      p.value = v;
      st.values.push_back(p);
    };
    auto num = [](double v, int precision) {
      std::ostringstream o;
      o.setf(std::ios::fixed);
      o.precision(precision);
      o << v;
      return o.str();
    };
    kv("rate [Hz]", num(rate, 1));
    kv("clouds received", std::to_string(clouds_));
    kv("clouds processed", std::to_string(processed_));
    kv("clouds rejected", std::to_string(rejected_));
    kv("processing [ms] (mean)", ms_count_ ? num(ms_sum_ / ms_count_, 2) : "-");
    if (detector_)
    {
      const FloorFit& f = detector_->floor();
      kv("floor fit", f.valid ? "valid" : ("none: " + f.error));
      kv("floor fits", std::to_string(f.fits));
      kv("floor residual [m]", num(f.residual, 4));
      kv("floor tilt [deg]", num(f.tilt * 180 / M_PI, 2));
      kv("floor offset [m]", num(f.offset, 4));
      kv("perceived cells", cellList(detector_->perceivedCells()));
      int unknown = 0;
      for (CellState s : last_states_)
        unknown += s == CellState::Unknown ? 1 : 0;
      kv("unknown cells", std::to_string(unknown));
    }
    array.status.push_back(st);
    diagnostics_pub_.publish(array);
    processed_at_last_ = processed_;
    last_diagnostics_ = now;
    ms_sum_ = 0;
    ms_count_ = 0;
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  TeamWorkspace workspace_;
  ObstacleDetectorSettings settings_;
  std::unique_ptr<ObstacleDetector> detector_;
  std::string team_, workspace_frame_, camera_frame_;
  std::string pose_source_ = "tf";
  std::string ground_truth_topic_ = "/{robot}/ground_truth";
  double tf_timeout_s_ = 0.1, robot_wait_s_ = 10.0, robot_pose_timeout_s_ = 2.0, cloud_timeout_s_ = 2.0;
  bool have_camera_info_ = false, first_map_ = true, resolution_said_ = false;
  ros::Publisher obstacles_pub_, grid_pub_, markers_pub_, diagnostics_pub_;
  ros::Subscriber cloud_sub_, info_sub_, poses_sub_, transfer_sub_;
  std::vector<ros::Subscriber> truth_subs_;
  ros::Timer diagnostics_timer_;
  std::mutex poses_mutex_;
  std::map<std::string, TrackedPose> poses_;
  std::map<std::string, ros::Time> arriving_;  // robot -> when it arrived, until a pose of it comes
  std::vector<CellState> last_states_;
  ros::Time started_, last_cloud_, last_diagnostics_;
  long clouds_ = 0, processed_ = 0, rejected_ = 0, processed_at_last_ = 0;
  double ms_sum_ = 0.0;
  long ms_count_ = 0;
  std::string last_error_;
  std::map<std::string, ros::Time> warned_;
};

}  // namespace factory_perception

int main(int argc, char** argv)
{
  ros::init(argc, argv, "obstacle_detector");
  factory_perception::ObstacleDetectorNode node;
  const std::string error = node.setUp();
  if (!error.empty())
  {
    ROS_FATAL("obstacle_detector: %s", error.c_str());
    return 2;
  }
  ros::spin();
  return 0;
}
