#include "factory_perception/tag_localizer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/calib3d.hpp>

namespace factory_perception
{
namespace
{
// libapriltag's tag frame for pose (x right, y down, z into the tag) is IPPE_SQUARE's object
// frame; ours has y up and z out of the face: a half turn about x.
const cv::Affine3d kOursInApriltag(cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1), cv::Vec3d(0, 0, 0));

bool hasDistortion(const CameraModel& c)
{
  return std::any_of(c.D.begin(), c.D.end(), [](double v) { return v != 0.0; });
}

cv::Mat distortion(const CameraModel& c)
{
  if (!hasDistortion(c))
    return cv::Mat();
  return cv::Mat(c.D, true).reshape(1, 1);
}

std::vector<cv::Point2d> openCvCorners(const TagDetection& d)
{
  std::vector<cv::Point2d> px;
  for (const auto& p : d.corners)
    px.push_back(apriltagToOpenCv(p));
  return px;
}

double angleToUp(const cv::Affine3d& tag_in_map)
{
  const cv::Matx33d R = tag_in_map.rotation();
  return std::acos(std::max(-1.0, std::min(1.0, R(2, 2))));
}

std::string tagName(int id)
{
  return "tag " + std::to_string(id);
}
}  // namespace

std::string checkCameraModel(const CameraModel& c)
{
  std::ostringstream out;
  const double fx = c.K(0, 0), fy = c.K(1, 1), cx = c.K(0, 2), cy = c.K(1, 2);
  if (c.width <= 0 || c.height <= 0 || c.width > kMaxImageSide || c.height > kMaxImageSide)
    out << "size " << c.width << "x" << c.height << " is not a camera image size";
  else if (!(fx > 0.0 && fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy))
    out << "focal length fx " << fx << ", fy " << fy << " px: uncalibrated (K is zero); calibrate the camera";
  else if (!(cx >= 0.0 && cx <= c.width && cy >= 0.0 && cy <= c.height))
    out << "principal point (" << cx << ", " << cy << ") lies outside the " << c.width << "x" << c.height << " image";
  else if (c.K(1, 0) != 0.0 || c.K(2, 0) != 0.0 || c.K(2, 1) != 0.0 || c.K(2, 2) != 1.0)
    out << "K is not an upper-triangular camera matrix with K[2][2] = 1";
  else if (hasDistortion(c))
  {
    const std::size_t n = c.D.size();
    if (c.distortion_model == "plumb_bob" && n != 5)
      out << "distortion plumb_bob needs 5 coefficients, found " << n;
    else if (c.distortion_model == "rational_polynomial" && n != 8)
      out << "distortion rational_polynomial needs 8 coefficients, found " << n;
    else if (c.distortion_model != "plumb_bob" && c.distortion_model != "rational_polynomial")
      out << "distortion model '" << c.distortion_model << "' is not supported; use plumb_bob or "
          << "rational_polynomial";
    else if (std::any_of(c.D.begin(), c.D.end(), [](double v) { return !std::isfinite(v); }))
      out << "distortion coefficients are not finite";
  }
  return out.str();
}

CameraModel pinholeCamera(int width, int height, double f)
{
  CameraModel c;
  c.width = width;
  c.height = height;
  c.K = cv::Matx33d(f, 0, (width - 1) / 2.0, 0, f, (height - 1) / 2.0, 0, 0, 1);
  c.D.assign(5, 0.0);
  return c;
}

cv::Affine3d poseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw)
{
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cyw = std::cos(yaw), syw = std::sin(yaw);
  const cv::Matx33d Rz(cyw, -syw, 0, syw, cyw, 0, 0, 0, 1);
  const cv::Matx33d Ry(cp, 0, sp, 0, 1, 0, -sp, 0, cp);
  const cv::Matx33d Rx(1, 0, 0, 0, cr, -sr, 0, sr, cr);
  return cv::Affine3d(Rz * Ry * Rx, cv::Vec3d(x, y, z));
}

std::array<double, 6> xyzRpy(const cv::Affine3d& pose)
{
  const cv::Matx33d R = pose.rotation();
  const cv::Vec3d t = pose.translation();
  const double pitch = std::atan2(-R(2, 0), std::sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0)));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-9)
  {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  }
  else  // gimbal lock: yaw carries the whole turn about z
  {
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return { t[0], t[1], t[2], roll, pitch, yaw };
}

cv::Affine3d opticalInBody()
{
  // Columns: the optical x (right), y (down), z (forward) axes in the body frame.
  return cv::Affine3d(cv::Matx33d(0, 0, 1, -1, 0, 0, 0, -1, 0), cv::Vec3d(0, 0, 0));
}

double planarYaw(const cv::Affine3d& pose)
{
  const cv::Matx33d R = pose.rotation();
  return std::atan2(R(1, 0), R(0, 0));
}

cv::Affine3d TagMount::tagInBase() const
{
  return poseFromXyzRpy(x, y, z, 0.0, 0.0, yaw);
}

std::string checkSettings(const LocalizerSettings& s)
{
  std::ostringstream out;
  if (!(s.max_tilt > 0.0 && s.max_tilt < M_PI / 2))
    out << "max_tilt: " << s.max_tilt << " rad is outside (0, pi/2)";
  else if (!(s.max_height_error > 0.0))
    out << "max_height_error: " << s.max_height_error << " m must be > 0";
  else if (!(s.max_reprojection_error > 0.0))
    out << "max_reprojection_error: " << s.max_reprojection_error << " px must be > 0";
  return out.str();
}

std::array<cv::Point3d, 4> tagCorners(double size)
{
  const double h = size / 2.0;
  return { cv::Point3d(-h, -h, 0), cv::Point3d(h, -h, 0), cv::Point3d(h, h, 0), cv::Point3d(-h, h, 0) };
}

TagLocalizer::TagLocalizer(const CameraModel& camera, const cv::Affine3d& optical_in_map,
                           const LocalizerSettings& settings)
  : camera_(camera), optical_in_map_(optical_in_map), settings_(settings)
{
  std::string problem = checkCameraModel(camera);
  if (problem.empty())
    problem = checkSettings(settings);
  if (!problem.empty())
    throw TagError(problem);
}

std::vector<PnpSolution> TagLocalizer::solvePnp(const TagDetection& detection, double size) const
{
  const double h = size / 2.0;
  // IPPE_SQUARE's required object order, which is libapriltag's corner order.
  const std::vector<cv::Point3d> object = { { -h, h, 0 }, { h, h, 0 }, { h, -h, 0 }, { -h, -h, 0 } };
  const std::vector<cv::Point2d> image = openCvCorners(detection);
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat errors;
  cv::solvePnPGeneric(object, image, cv::Mat(camera_.K), distortion(camera_), rvecs, tvecs, false,
                      cv::SOLVEPNP_IPPE_SQUARE, cv::noArray(), cv::noArray(), errors);
  std::vector<PnpSolution> out;
  for (std::size_t i = 0; i < rvecs.size(); ++i)
  {
    PnpSolution s;
    const cv::Affine3d apriltag_in_optical(cv::Vec3d(rvecs[i]), cv::Vec3d(tvecs[i]));
    s.tag_in_optical = apriltag_in_optical * kOursInApriltag;
    s.reprojection_error = errors.empty() ? 0.0 : errors.at<double>(static_cast<int>(i));
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(),
            [](const PnpSolution& a, const PnpSolution& b) { return a.reprojection_error < b.reprojection_error; });
  return out;
}

TagPoseEstimate TagLocalizer::tagPose(const TagDetection& detection, double size, double expected_height) const
{
  TagPoseEstimate e;
  const std::vector<PnpSolution> solutions = solvePnp(detection, size);
  if (solutions.empty())
  {
    e.rejected = tagName(detection.id) + ": no pose (degenerate corners)";
    return e;
  }
  // Planar ambiguity: a robot's tag lies face up, so the solution nearer up is the real one.
  std::size_t best = 0;
  for (std::size_t i = 1; i < solutions.size(); ++i)
    if (angleToUp(optical_in_map_ * solutions[i].tag_in_optical) <
        angleToUp(optical_in_map_ * solutions[best].tag_in_optical))
      best = i;
  e.tag_in_map = optical_in_map_ * solutions[best].tag_in_optical;
  e.reprojection_error = solutions[best].reprojection_error;
  e.other_error = solutions.size() > 1 ? solutions[1 - best].reprojection_error : e.reprojection_error;
  e.tilt = angleToUp(e.tag_in_map);
  e.height_error = e.tag_in_map.translation()[2] - expected_height;
  std::ostringstream why;
  why.precision(3);
  if (e.reprojection_error > settings_.max_reprojection_error)
    why << tagName(detection.id) << ": reprojection error " << e.reprojection_error << " px > "
        << settings_.max_reprojection_error << " px (tag not flat, or camera_info wrong?)";
  else if (e.tilt > settings_.max_tilt)
    why << tagName(detection.id) << ": tilted " << e.tilt * 180.0 / M_PI << " deg from face up (max "
        << settings_.max_tilt * 180.0 / M_PI << "): extrinsics wrong or tag not flat?";
  else if (std::abs(e.height_error) > settings_.max_height_error)
    why << tagName(detection.id) << ": seen at height " << e.tag_in_map.translation()[2] << " m, mounted at "
        << expected_height << " m: wrong size in the tag list (" << size << " m) or wrong extrinsics?";
  e.rejected = why.str();
  e.ok = e.rejected.empty();
  return e;
}

bool TagLocalizer::pixelToPlane(const cv::Point2d& pixel, double height, cv::Point3d& out) const
{
  std::vector<cv::Point2d> in = { pixel }, normalised;
  cv::undistortPoints(in, normalised, cv::Mat(camera_.K), distortion(camera_));
  const cv::Vec3d ray_optical(normalised[0].x, normalised[0].y, 1.0);
  const cv::Vec3d ray = optical_in_map_.rotation() * ray_optical;
  const cv::Vec3d origin = optical_in_map_.translation();
  if (std::abs(ray[2]) < 1e-12)
    return false;
  const double s = (height - origin[2]) / ray[2];
  if (!(s > 0.0))
    return false;
  const cv::Vec3d p = origin + s * ray;
  out = cv::Point3d(p[0], p[1], p[2]);
  return true;
}

std::vector<cv::Point2d> TagLocalizer::project(const std::vector<cv::Point3d>& map_points) const
{
  std::vector<cv::Point2d> out;
  if (map_points.empty())
    return out;
  const cv::Affine3d map_in_optical = optical_in_map_.inv();
  cv::projectPoints(map_points, cv::Vec3d(map_in_optical.rvec()), cv::Vec3d(map_in_optical.translation()),
                    cv::Mat(camera_.K), distortion(camera_), out);
  return out;
}

RobotPoseEstimate TagLocalizer::robotPose(const TagDetection& detection, const TagMount& mount) const
{
  RobotPoseEstimate r;
  r.tag = tagPose(detection, mount.size, mount.z);
  if (!r.tag.ok)
  {
    r.rejected = r.tag.rejected;
    return r;
  }
  factory_geometry::Pose2D tag2d;
  if (settings_.known_height)
  {
    std::array<cv::Point3d, 4> p;
    for (int k = 0; k < 4; ++k)
      if (!pixelToPlane(apriltagToOpenCv(detection.corners[k]), mount.z, p[k]))
      {
        r.rejected = tagName(detection.id) + ": corner rays do not meet the tag plane (camera above it?)";
        return r;
      }
    // Corners bottom-left, bottom-right, top-right, top-left: x runs 0->1 and 3->2.
    const cv::Point3d centre = (p[0] + p[1] + p[2] + p[3]) * 0.25;
    const cv::Point3d xdir = (p[1] - p[0]) + (p[2] - p[3]);
    tag2d.x = centre.x;
    tag2d.y = centre.y;
    tag2d.yaw = std::atan2(xdir.y, xdir.x);
  }
  else
  {
    tag2d.x = r.tag.tag_in_map.translation()[0];
    tag2d.y = r.tag.tag_in_map.translation()[1];
    tag2d.yaw = planarYaw(r.tag.tag_in_map);
  }
  factory_geometry::Pose2D mount2d;
  mount2d.x = mount.x;
  mount2d.y = mount.y;
  mount2d.yaw = mount.yaw;
  r.pose = factory_geometry::compose(tag2d, factory_geometry::inverse(mount2d));
  r.quality = std::max(0.0, std::min(1.0, detection.decision_margin / 100.0)) / (1.0 + r.tag.reprojection_error);
  r.ok = true;
  return r;
}

CalibrationResult calibrateExtrinsics(const CameraModel& camera, const std::vector<TagDetection>& detections,
                                      const std::vector<KnownTag>& known, int min_tags)
{
  CalibrationResult r;
  r.error = checkCameraModel(camera);
  if (!r.error.empty())
    return r;
  std::map<int, const KnownTag*> by_id;
  for (const auto& k : known)
    by_id[k.id] = &k;
  std::map<int, const TagDetection*> seen;
  for (const auto& d : detections)
  {
    if (!by_id.count(d.id))
      r.unused.push_back(d.id);
    else if (seen.count(d.id))
    {
      r.error = "tag " + std::to_string(d.id) + " is detected twice; each calibration tag must be unique";
      return r;
    }
    else
      seen[d.id] = &d;
  }
  for (const auto& k : known)
    if (!seen.count(k.id))
      r.missing.push_back(k.id);
  if (static_cast<int>(seen.size()) < min_tags)
  {
    r.error = "found " + std::to_string(seen.size()) + " of the known tags, need at least " + std::to_string(min_tags) +
              " (spread over the floor, not in a line)";
    return r;
  }
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const auto& s : seen)
  {
    const KnownTag& k = *by_id[s.first];
    const auto corners = tagCorners(k.size);
    for (int c = 0; c < 4; ++c)
    {
      const cv::Vec3d m = k.tag_in_map * cv::Vec3d(corners[c].x, corners[c].y, corners[c].z);
      object.emplace_back(m[0], m[1], m[2]);
      image.push_back(apriltagToOpenCv(s.second->corners[c]));
    }
  }
  cv::Mat rvec, tvec;
  const cv::Mat K(camera.K), D = distortion(camera);
  if (!cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_SQPNP))
  {
    r.error = "no camera pose fits the tags (are the known positions right?)";
    return r;
  }
  cv::solvePnPRefineLM(object, image, K, D, rvec, tvec);
  const cv::Affine3d map_in_optical{ cv::Vec3d(rvec), cv::Vec3d(tvec) };
  r.optical_in_map = map_in_optical.inv();
  r.body_in_map = r.optical_in_map * opticalInBody().inv();

  std::vector<cv::Point2d> reprojected;
  cv::projectPoints(object, rvec, tvec, K, D, reprojected);
  double total = 0.0;
  LocalizerSettings loose;
  loose.max_tilt = 1.5;
  loose.max_height_error = 1e6;
  loose.max_reprojection_error = 1e6;
  const TagLocalizer check(camera, r.optical_in_map, loose);
  std::size_t i = 0;
  for (const auto& s : seen)
  {
    const KnownTag& k = *by_id[s.first];
    CalibrationResidual res;
    res.id = s.first;
    double sum = 0.0;
    for (int c = 0; c < 4; ++c, ++i)
    {
      const cv::Point2d d = reprojected[i] - image[i];
      sum += d.dot(d);
    }
    total += sum;
    res.reprojection_error = std::sqrt(sum / 4.0);
    TagMount floor_tag;
    floor_tag.id = k.id;
    floor_tag.size = k.size;
    floor_tag.z = k.tag_in_map.translation()[2];
    const RobotPoseEstimate est = check.robotPose(*s.second, floor_tag);
    if (est.ok)
    {
      res.position_error = std::hypot(est.pose.x - k.tag_in_map.translation()[0],
                                      est.pose.y - k.tag_in_map.translation()[1]);
      res.yaw_error = std::abs(factory_geometry::normalizeAngle(est.pose.yaw - planarYaw(k.tag_in_map)));
    }
    else
      res.position_error = res.yaw_error = std::nan("");
    r.residuals.push_back(res);
  }
  r.rms_error = std::sqrt(total / static_cast<double>(object.size()));
  r.ok = true;
  return r;
}

}  // namespace factory_perception
