// calibrate_camera IMAGE --workspace SCENARIO TEAM --camera-info YAML --tags FILE [--family F]
// Extrinsic calibration of a team's overhead camera (no roscore): lay at least 4 tags flat at
// known places of the workspace (FILE: `calibration_tags: [{id, size, cell: [x, y]}, ...]`),
// take IMAGE with the camera, and this prints the residual of every tag, the camera pose, and
// the `camera_pose:` line to paste into the team's entry of the floor's cameras file
// (map -> <team>/overhead_camera).
// Exit 0 ok; 1 calibration failed or too inaccurate; 2 bad input.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <camera_calibration_parsers/parse.h>
#include <opencv2/core/utils/logger.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "factory_perception/camera_info_msg.h"
#include "factory_perception/image_file.h"
#include "factory_perception/tag_config.h"
#include "factory_perception/tag_detector.h"
#include "factory_perception/tag_localizer.h"
#include "factory_perception/team_workspace.h"

namespace fp = factory_perception;

namespace
{
constexpr double kMaxRmsPx = 2.0;  // beyond: the fit is not trustworthy

int usage(const std::string& error)
{
  if (!error.empty())
    std::fprintf(stderr, "calibrate_camera: %s\n", error.c_str());
  std::fprintf(error.empty() ? stdout : stderr,
               "usage: calibrate_camera IMAGE --workspace SCENARIO TEAM --camera-info YAML --tags FILE "
               "[--family FAMILY]\n");
  return error.empty() ? 0 : 2;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string image, scenario, team, info_file, tags_file, family = "tag36h11";
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto need = [&](int n) { return i + n < argc; };
    if (a == "-h" || a == "--help")
      return usage("");
    if (a == "--workspace")
    {
      if (!need(2))
        return usage("--workspace needs SCENARIO TEAM");
      scenario = argv[++i];
      team = argv[++i];
    }
    else if (a == "--camera-info" || a == "--tags" || a == "--family")
    {
      if (!need(1))
        return usage(a + " needs a value");
      (a == "--camera-info" ? info_file : a == "--tags" ? tags_file : family) = argv[++i];
    }
    else if (!a.empty() && a[0] == '-')
      return usage("unknown option " + a);
    else if (image.empty())
      image = a;
    else
      return usage("one image only (found " + image + " and " + a + ")");
  }
  if (image.empty() || scenario.empty() || info_file.empty() || tags_file.empty())
    return usage("IMAGE, --workspace, --camera-info and --tags are required");

  fp::TeamWorkspace share;
  std::vector<fp::KnownTag> known;
  fp::CameraModel camera;
  try
  {
    share = fp::loadTeamWorkspace(scenario, team);
    known = fp::loadCalibrationTags(tags_file, share.geometry);
    fp::readFile(info_file);  // a clear error for a missing file
  }
  catch (const fp::TagError& e)
  {
    std::fprintf(stderr, "calibrate_camera: %s\n", e.what());
    return 2;
  }
  catch (const fp::WorkspaceError& e)
  {
    std::fprintf(stderr, "calibrate_camera: %s\n", e.what());
    return 2;
  }
  sensor_msgs::CameraInfo info;
  std::string name;
  if (!camera_calibration_parsers::readCalibration(info_file, name, info))
  {
    std::fprintf(stderr,
                 "calibrate_camera: %s: not a ROS camera calibration file (image_width, camera_matrix, "
                 "distortion_coefficients, ...)\n",
                 info_file.c_str());
    return 2;
  }
  camera = fp::cameraModelOf(info);
  const std::string bad_camera = fp::checkCameraModel(camera);
  if (!bad_camera.empty())
  {
    std::fprintf(stderr, "calibrate_camera: %s: %s\n", info_file.c_str(), bad_camera.c_str());
    return 2;
  }
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // our one line says it
  cv::Mat gray;
  std::string image_error;
  if (!fp::readGrayImage(image, fp::minimumImageSide(1.0), &gray, &image_error))
  {
    std::fprintf(stderr, "calibrate_camera: %s\n", image_error.c_str());
    return 2;
  }
  if (gray.cols != camera.width || gray.rows != camera.height)
  {
    std::fprintf(stderr,
                 "calibrate_camera: %s is %dx%d but %s calibrates %dx%d; take the photo at the "
                 "calibrated resolution\n",
                 image.c_str(), gray.cols, gray.rows, info_file.c_str(), camera.width, camera.height);
    return 2;
  }
  fp::TagDetectorSettings ds;
  ds.family = family;
  ds.quad_decimate = 1.0;
  ds.max_hamming = 0;  // calibration wants certain ids
  const std::string bad = fp::checkSettings(ds);
  if (!bad.empty())
    return usage(bad);
  const fp::TagDetector detector(ds);
  const std::vector<fp::TagDetection> found = detector.detect(gray);
  const fp::CalibrationResult r = fp::calibrateExtrinsics(camera, found, known, 4);
  std::printf("calibrate_camera: %s, team %s, %zu tags detected, %zu known\n", image.c_str(), share.team.c_str(),
              found.size(), known.size());
  for (int id : r.unused)
    std::printf("  tag %d detected but not in %s: not used\n", id, tags_file.c_str());
  for (int id : r.missing)
    std::printf("  tag %d of %s not detected\n", id, tags_file.c_str());
  if (!r.ok)
  {
    std::fprintf(stderr, "calibrate_camera: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("  %-6s %12s %12s %10s\n", "tag", "reproj [px]", "position [m]", "yaw [deg]");
  for (const auto& res : r.residuals)
    std::printf("  %-6d %12.3f %12.4f %10.2f\n", res.id, res.reprojection_error, res.position_error,
                res.yaw_error * 180.0 / M_PI);
  const auto p = fp::xyzRpy(r.body_in_map);
  std::printf("  RMS reprojection error %.3f px over %zu corners\n", r.rms_error, r.residuals.size() * 4);
  std::printf("camera %s/overhead_camera in map: x %.4f y %.4f z %.4f m, roll %.4f pitch %.4f yaw %.4f rad\n",
              share.team.c_str(), p[0], p[1], p[2], p[3], p[4], p[5]);
  std::printf("paste into the floor's cameras file (factory.launch cameras:=FILE, see "
              "config/perception/cameras_example.yaml):\n");
  std::printf("%s:\n  camera_pose: [%.4f, %.4f, %.4f, %.5f, %.5f, %.5f]   # map -> %s/overhead_camera, "
              "calibrate_camera %s\n",
              share.team.c_str(), p[0], p[1], p[2], p[3], p[4], p[5], share.team.c_str(), image.c_str());
  if (r.rms_error > kMaxRmsPx)
  {
    std::fprintf(stderr,
                 "calibrate_camera: RMS error %.2f px > %.1f px: check the tag positions and sizes in %s, "
                 "and the intrinsics\n",
                 r.rms_error, kMaxRmsPx, tags_file.c_str());
    return 1;
  }
  return 0;
}
