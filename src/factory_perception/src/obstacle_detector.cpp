// The one translation unit of the obstacle library that includes PCL's filters and
// segmentation (they compile slowly).
#include <factory_perception/obstacle_detector.h>

#include <pcl/filters/crop_box.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/common/transforms.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace factory_perception
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

std::string checkSettings(const ObstacleDetectorSettings& s)
{
  std::ostringstream out;
  auto bad = [&out](const char* name, double value, const char* rule) {
    out << name << ": " << value << " " << rule;
    return out.str();
  };
  if (!(s.min_height > 0.0))
    return bad("min_height", s.min_height, "must be > 0 m (the floor is z = 0)");
  if (!(s.max_height > s.min_height))
    return bad("max_height", s.max_height, "must be above min_height");
  if (!(s.floor_band >= 0.0))
    return bad("floor_band", s.floor_band, "must be >= 0 m");
  if (!(s.column_size > 0.0))
    return bad("column_size", s.column_size, "must be > 0 m");
  if (!(s.min_obstacle_area >= 1e-6))
    return bad("min_obstacle_area", s.min_obstacle_area, "must be >= 1e-6 m^2 (1 mm^2)");
  if (!(s.depth_noise >= 0.0 && s.depth_noise < 0.1))
    return bad("depth_noise", s.depth_noise, "must be in [0, 0.1) 1/m (Kinect v1: 2.85e-3)");
  if (!(s.noise_sigmas >= 0.0 && s.noise_sigmas <= 10.0))
    return bad("noise_sigmas", s.noise_sigmas, "must be in [0, 10]");
  if (!(s.depth_quantisation >= 0.0 && s.depth_quantisation < 0.1))
    return bad("depth_quantisation", s.depth_quantisation, "must be in [0, 0.1) 1/m (Kinect v1: 2.87e-3)");
  if (!(s.min_column_fill > 0.0 && s.min_column_fill <= 1.0))
    return bad("min_column_fill", s.min_column_fill, "must be in (0, 1]");
  {
    const std::string camera = checkIntrinsics(s.camera);
    if (!camera.empty())
      return "camera: " + camera;
  }
  if (!(s.min_obstacle_height >= 0.0 && s.min_obstacle_height <= s.max_height))
    return bad("min_obstacle_height", s.min_obstacle_height, "must be in [0, max_height] m");
  if (s.min_column_points < 1)
    return bad("min_column_points", s.min_column_points, "must be >= 1");
  if (!(s.column_obstacle_ratio > 0.0 && s.column_obstacle_ratio <= 1.0))
    return bad("column_obstacle_ratio", s.column_obstacle_ratio, "must be in (0, 1]");
  if (!(s.min_visible_fraction > 0.0 && s.min_visible_fraction <= 1.0))
    return bad("min_visible_fraction", s.min_visible_fraction, "must be in (0, 1]");
  if (!(s.edge_margin >= 0.0))
    return bad("edge_margin", s.edge_margin, "must be >= 0 m");
  if (!(s.min_evidence >= 0.0 && s.min_evidence <= 1.0))
    return bad("min_evidence", s.min_evidence, "must be in [0, 1]");
  if (s.min_obstacle_columns < 1)
    return bad("min_obstacle_columns", s.min_obstacle_columns, "must be >= 1");
  if (s.frames_to_occupy < 1)
    return bad("frames_to_occupy", s.frames_to_occupy, "must be >= 1 (2 or more keeps one-frame blips out)");
  if (s.frames_to_free < 1)
    return bad("frames_to_free", s.frames_to_free, "must be >= 1");
  if (!(s.robot_margin >= 0.0))
    return bad("robot_margin", s.robot_margin, "must be >= 0 m");
  if (!(s.min_valid_fraction >= 0.0 && s.min_valid_fraction < 1.0))
    return bad("min_valid_fraction", s.min_valid_fraction, "must be in [0, 1)");
  if (s.fit_floor)
  {
    if (!(s.floor_fit_band > 0.0))
      return bad("floor_fit_band", s.floor_fit_band, "must be > 0 m");
    if (!(s.floor_fit_margin >= 0.0))
      return bad("floor_fit_margin", s.floor_fit_margin, "must be >= 0 m");
    if (!(s.floor_voxel > 0.0))
      return bad("floor_voxel", s.floor_voxel, "must be > 0 m");
    if (!(s.floor_distance > 0.0))
      return bad("floor_distance", s.floor_distance, "must be > 0 m");
    if (s.floor_iterations < 1)
      return bad("floor_iterations", s.floor_iterations, "must be >= 1");
    if (s.min_floor_inliers < 3)
      return bad("min_floor_inliers", s.min_floor_inliers, "must be >= 3");
    if (!(s.min_floor_fraction >= 0.0 && s.min_floor_fraction <= 1.0))
      return bad("min_floor_fraction", s.min_floor_fraction, "must be in [0, 1]");
    if (!(s.floor_distance < s.floor_fit_band))
      return bad("floor_distance", s.floor_distance, "must be below floor_fit_band");
    if (!(s.max_floor_tilt > 0.0 && s.max_floor_tilt < M_PI / 2))
      return bad("max_floor_tilt", s.max_floor_tilt, "must be in (0, pi/2) rad");
    if (!(s.max_floor_offset > 0.0))
      return bad("max_floor_offset", s.max_floor_offset, "must be > 0 m");
    if (!(s.refit_offset > 0.0))
      return bad("refit_offset", s.refit_offset, "must be > 0 m");
    if (s.refit_frames < 1 || s.refit_retry_frames < 1)
      return bad("refit_frames", std::min(s.refit_frames, s.refit_retry_frames),
                 "must be >= 1 (refit_frames and refit_retry_frames)");
  }
  return "";
}

namespace
{
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point& t)
{
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

Eigen::Affine3f toEigen(const RigidTransform& t)
{
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      m(i, j) = static_cast<float>(t.r[i * 3 + j]);
    m(i, 3) = static_cast<float>(t.t[i]);
  }
  return Eigen::Affine3f(m);
}

// The rotation taking the unit normal n onto +z, and the shift putting the plane at z = 0.
RigidTransform floorCorrection(double a, double b, double c, double d)
{
  RigidTransform t;
  const double s = std::sqrt(a * a + b * b);  // |n x z|
  if (s > 1e-12)
  {
    // Rodrigues about the unit axis k = (b, -a, 0) / s by the angle acos(c)
    const double kx = b / s, ky = -a / s, cos_t = c, sin_t = s, v = 1 - cos_t;
    t.r = { cos_t + kx * kx * v, kx * ky * v,         ky * sin_t,   //
            kx * ky * v,         cos_t + ky * ky * v, -kx * sin_t,  //
            -ky * sin_t,         kx * sin_t,          cos_t };
  }
  t.t = { 0.0, 0.0, d };
  return t;
}
}  // namespace

struct ObstacleDetector::Impl
{
  struct Track
  {
    int hits = 0;    // consecutive frames with evidence
    int misses = 0;  // consecutive frames seen without evidence
    bool occupied = false;
  };

  TeamWorkspace ws;
  ObstacleDetectorSettings s;
  int width = 0, height = 0, k = 1;  // cells, columns per cell edge
  double cell = 0.5, column = 0.05;
  std::vector<bool> is_static;
  std::vector<bool> in_edge;  // per column: within edge_margin of the grid's outer edge
  std::vector<int> usable;    // per cell: columns outside the edge band
  std::vector<Track> tracks;
  std::vector<bool> visible;
  std::vector<bool> under_robot;
  FloorFit floor;
  // expected floor points per column, for the pose and correction they were computed for
  std::vector<float> expected;
  RigidTransform expected_for;
  std::uint32_t expected_width = 0, expected_height = 0;
  bool have_expected = false;

  // Per column: the height threshold and the floor band at its depth (the noise model).
  std::vector<float> threshold, band_below;
  float deepest_band = 0.f, highest_threshold = 0.f;

  // A column is an obstacle when about half its expected points are above its threshold: the
  // threshold is against the noise of that median, 1.25 sigma / sqrt(expected points).
  void computeThresholds(const RigidTransform& to_workspace, bool with_expected)
  {
    const int columns = width_cells() * k * k;
    threshold.assign(columns, float(s.min_height));
    band_below.assign(columns, float(s.floor_band));
    const factory_geometry::WorkspaceGeometry& g = ws.geometry;
    for (int y = 1; y <= height; ++y)
      for (int x = 1; x <= width; ++x)
      {
        const factory_geometry::Point2D c = g.cellCentreLocal(Cell{ x, y });
        for (int sy = 0; sy < k; ++sy)
          for (int sx = 0; sx < k; ++sx)
          {
            const double px = c.x - cell / 2 + (sx + 0.5) * column, py = c.y - cell / 2 + (sy + 0.5) * column;
            const HeightNoise noise = heightNoiseAt(to_workspace, px, py, 0.0);  // the column's floor point
            const int j = index(Cell{ x, y }) * k * k + sy * k + sx;
            const double points = with_expected ? std::max(1.0, double(expected[j])) : 1.0;
            threshold[j] = float(
                std::max(s.min_height, s.noise_sigmas * 1.25 * noise.sigma / std::sqrt(points) + noise.terrace / 2));
            // a point's own noise, and the terrace it was rounded to
            band_below[j] = float(std::max(s.floor_band, 3.0 * noise.pointSigma() + noise.terrace / 2));
          }
      }
    deepest_band = *std::max_element(band_below.begin(), band_below.end());
    highest_threshold = *std::max_element(threshold.begin(), threshold.end());
  }

  // Column j's threshold lets it see an object of min_obstacle_height (thresholds not yet
  // computed: assumed so).
  bool lowEnough(int j) const
  {
    return s.min_obstacle_height <= 0.0 || !have_thresholds || threshold[j] <= s.min_obstacle_height;
  }

  // The noise model at a point seen from `camera` (the cloud frame in the workspace): height
  // sigma of the depth noise and height of a depth terrace, each camera height x its
  // coefficient x the point's depth along the optical axis (the rotation's third column).
  struct HeightNoise
  {
    double sigma, terrace;
    // a point's own height sigma, with the terrace as a uniform step
    double pointSigma() const { return std::sqrt(sigma * sigma + terrace * terrace / 12.0); }
  };
  HeightNoise heightNoiseAt(const RigidTransform& camera, double x, double y, double z) const
  {
    const auto& r = camera.r;
    const double depth = std::max(0.0, r[2] * (x - camera.t[0]) + r[5] * (y - camera.t[1]) + r[8] * (z - camera.t[2]));
    const double height_per_depth = std::fabs(camera.t[2]) * depth;
    return HeightNoise{ height_per_depth * s.depth_noise, height_per_depth * s.depth_quantisation };
  }

  // The band's points within a range-aware distance of the plane `model`: the larger of
  // floor_distance and 2.5 sigma of noise and terraces at the point's depth from `camera`.
  void selectFloorInliers(const Eigen::VectorXf& model, const RigidTransform& camera, std::vector<int>& inliers) const
  {
    const double n = Eigen::Vector3d(model[0], model[1], model[2]).norm();
    inliers.clear();
    for (std::size_t i = 0; i < band->size(); ++i)
    {
      const pcl::PointXYZ& p = (*band)[i];
      const double sigma = heightNoiseAt(camera, p.x, p.y, p.z).pointSigma();
      const double limit = std::min(s.floor_fit_band, std::max(s.floor_distance, 2.5 * sigma));
      if (std::fabs(model[0] * p.x + model[1] * p.y + model[2] * p.z + model[3]) / n <= limit)
        inliers.push_back(int(i));
    }
  }

  // The depth camera's model scaled to a cloud of width x height pixels (pixel centres kept).
  PinholeIntrinsics cameraAt(std::uint32_t width, std::uint32_t height) const
  {
    PinholeIntrinsics cam = s.camera;
    const double scale_x = double(width) / cam.width, scale_y = double(height) / cam.height;
    cam.fx *= scale_x;
    cam.cx = (cam.cx + 0.5) * scale_x - 0.5;
    cam.fy *= scale_y;
    cam.cy = (cam.cy + 0.5) * scale_y - 0.5;
    return cam;
  }

  // Rays of the pixels (every second one, counted four times) that meet z = 0 within the fit
  // area: what the bare floor in view gives the fit.
  double floorInView(const RigidTransform& to_workspace, std::uint32_t width_px, std::uint32_t height_px) const
  {
    const PinholeIntrinsics cam = cameraAt(width_px, height_px);
    const auto& r = to_workspace.r;
    const double ox = to_workspace.t[0], oy = to_workspace.t[1], oz = to_workspace.t[2];
    const double m = s.floor_fit_margin;
    double hits = 0.0;
    for (std::uint32_t v = 0; v < height_px; v += 2)
      for (std::uint32_t u = 0; u < width_px; u += 2)
      {
        const double rx = (u - cam.cx) / cam.fx, ry = (v - cam.cy) / cam.fy;
        const double dz = r[6] * rx + r[7] * ry + r[8];
        if (dz > -1e-9)
          continue;
        const double t = -oz / dz;
        const double x = ox + t * (r[0] * rx + r[1] * ry + r[2]), y = oy + t * (r[3] * rx + r[4] * ry + r[5]);
        if (x >= -m && y >= -m && x <= ws.widthM() + m && y <= ws.heightM() + m)
          hits += 4.0;
      }
    return hits;
  }

  // Casts every pixel's ray onto z = 0 and counts the hits per column.
  void computeExpected(const RigidTransform& to_workspace, std::uint32_t width, std::uint32_t height)
  {
    const int per_cell = k * k;
    expected.assign(width_cells() * per_cell, 0.f);
    const PinholeIntrinsics cam = cameraAt(width, height);
    const auto& r = to_workspace.r;
    const double ox = to_workspace.t[0], oy = to_workspace.t[1], oz = to_workspace.t[2];
    for (std::uint32_t v = 0; v < height; ++v)
      for (std::uint32_t u = 0; u < width; ++u)
      {
        const double rx = (u - cam.cx) / cam.fx, ry = (v - cam.cy) / cam.fy;
        const double dz = r[6] * rx + r[7] * ry + r[8];
        if (dz > -1e-9)
          continue;
        const double t = -oz / dz;  // the depth, since the optical ray has z = 1
        const double x = ox + t * (r[0] * rx + r[1] * ry + r[2]), y = oy + t * (r[3] * rx + r[4] * ry + r[5]);
        const int col = columnOf(x, y);
        if (col >= 0)
          expected[col] += 1.f;
      }
    expected_for = to_workspace;
    have_thresholds = false;  // they depend on the expected counts
    expected_width = width;
    expected_height = height;
    have_expected = true;
  }

  int width_cells() const { return width * height; }

  // The column holding a workspace point, or -1 off the grid.
  int columnOf(double x, double y) const
  {
    const factory_geometry::WorkspaceGeometry& g = ws.geometry;
    const Cell c = g.cellAtLocal(x, y);
    if (c.x < 1 || c.x > width || c.y < 1 || c.y > height)
      return -1;
    const factory_geometry::Point2D centre = g.cellCentreLocal(c);
    const int sx = std::min(k - 1, std::max(0, int((x - (centre.x - cell / 2)) / column)));
    const int sy = std::min(k - 1, std::max(0, int((y - (centre.y - cell / 2)) / column)));
    return index(c) * k * k + sy * k + sx;
  }
  RigidTransform thresholds_for;
  bool have_thresholds = false;
  CameraPose fit_pose;
  bool need_fit = true;
  int drift_frames = 0;
  int retry_in = 0;
  // reused buffers
  Cloud::Ptr raw{ new Cloud }, in_workspace{ new Cloud }, cropped{ new Cloud }, band{ new Cloud }, voxels{ new Cloud };
  std::vector<int> total, above, floor_n;
  std::vector<double> floor_sum;

  int index(const Cell& c) const { return (c.y - 1) * width + (c.x - 1); }

  // floor_in_view: what the bare floor would give the fit (0: unknown, unorganised cloud)
  // camera: the calibrated pose of the cloud's frame, for each point's depth
  bool fitFloor(const Cloud::ConstPtr& cloud, const RigidTransform& camera, double floor_in_view)
  {
    floor.fits++;
    pcl::CropBox<pcl::PointXYZ> crop;
    // The floor around the grid too: at a crop's far edge, depth noise along the rays brings
    // lifted points in and takes lowered ones out, which tilts a plane fitted to the grid alone.
    const float margin = float(s.floor_fit_margin);
    crop.setMin(Eigen::Vector4f(-margin, -margin, -float(s.floor_fit_band), 1.f));
    crop.setMax(
        Eigen::Vector4f(float(ws.widthM()) + margin, float(ws.heightM()) + margin, float(s.floor_fit_band), 1.f));
    crop.setInputCloud(cloud);
    crop.filter(*band);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(float(s.floor_voxel), float(s.floor_voxel), float(s.floor_voxel));
    grid.setInputCloud(band);
    grid.filter(*voxels);
    std::ostringstream why;
    if (int(voxels->size()) < s.min_floor_inliers)
    {
      why << "only " << voxels->size() << " floor samples within " << s.floor_fit_band
          << " m of z = 0 in the workspace (need " << s.min_floor_inliers << "): is the camera pose right?";
      floor.error = why.str();
      return false;
    }
    pcl::SACSegmentation<pcl::PointXYZ> seg;  // fixed seed: deterministic
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setAxis(Eigen::Vector3f(0.f, 0.f, 1.f));
    seg.setEpsAngle(s.max_floor_tilt);
    seg.setDistanceThreshold(s.floor_distance);
    seg.setMaxIterations(s.floor_iterations);
    seg.setInputCloud(voxels);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    if (coefficients.values.size() != 4 || int(inliers.indices.size()) < s.min_floor_inliers)
    {
      why << "no floor plane: " << inliers.indices.size() << " of " << voxels->size() << " samples fit one (need "
          << s.min_floor_inliers << ")";
      floor.error = why.str();
      return false;
    }
    // RANSAC on the voxels finds the floor; its plane is one of many near it, and the voxel
    // centroids (two per column, split at z = 0) carry a tilt of their own. The plane is
    // refined on the points themselves: select the inliers, refit, until it settles.
    pcl::SampleConsensusModelPlane<pcl::PointXYZ> plane(band);
    Eigen::VectorXf model(4), refined(4);
    for (int i = 0; i < 4; ++i)
      model[i] = coefficients.values[i];
    for (int round = 0; round < 5; ++round)
    {
      selectFloorInliers(model, camera, inliers.indices);
      plane.optimizeModelCoefficients(inliers.indices, model, refined);
      const bool settled = (refined - model).norm() < 1e-5;
      model = refined;
      if (settled)
        break;
    }
    selectFloorInliers(model, camera, inliers.indices);
    double a = model[0], b = model[1], c = model[2], d = model[3];
    const double n = std::sqrt(a * a + b * b + c * c);
    a /= n, b /= n, c /= n, d /= n;
    if (c < 0)
      a = -a, b = -b, c = -c, d = -d;
    const double tilt = std::acos(std::min(1.0, c));
    const double offset = -(a * ws.widthM() / 2 + b * ws.heightM() / 2 + d) / c;
    if (tilt > s.max_floor_tilt || std::fabs(offset) > s.max_floor_offset)
    {
      why << "the best plane is tilted " << tilt << " rad and " << offset << " m from z = 0 (limits "
          << s.max_floor_tilt << " rad, " << s.max_floor_offset << " m): not the floor";
      floor.error = why.str();
      return false;
    }
    // A plane near the band's edge has its inliers cut off by the band: it may be noise or a
    // table top, and the floor itself is outside the band (the pose is off by more than it).
    if (std::fabs(offset) > s.floor_fit_band - s.floor_distance)
    {
      why << "the best plane is " << offset << " m from z = 0, at the edge of the fit band of +-" << s.floor_fit_band
          << " m (more than " << s.floor_fit_band - s.floor_distance
          << " m): not trusted; check the camera pose's height";
      floor.error = why.str();
      return false;
    }
    if (floor_in_view > 0.0 && inliers.indices.size() < s.min_floor_fraction * floor_in_view)
    {
      why << "the best plane holds " << inliers.indices.size() << " points where the floor in view gives about "
          << long(floor_in_view) << " (need " << int(100 * s.min_floor_fraction)
          << "%): not the floor; is the camera pose right, or the floor covered?";
      floor.error = why.str();
      return false;
    }
    double sum2 = 0.0;
    for (int i : inliers.indices)
    {
      const pcl::PointXYZ& p = (*band)[i];
      const double dist = a * p.x + b * p.y + c * p.z + d;
      sum2 += dist * dist;
    }
    floor.valid = true;
    floor.tilt = tilt;
    floor.offset = offset;
    floor.inliers = static_cast<int>(inliers.indices.size());
    floor.residual = std::sqrt(sum2 / inliers.indices.size());
    floor.correction = floorCorrection(a, b, c, d);
    floor.error.clear();
    return true;
  }
};

ObstacleDetector::ObstacleDetector(const TeamWorkspace& workspace, const ObstacleDetectorSettings& settings)
  : impl_(new Impl)
{
  const std::string bad = checkSettings(settings);
  if (!bad.empty())
    throw std::invalid_argument(bad);
  if (workspace.geometry.width < 1 || workspace.geometry.height < 1 || !(workspace.geometry.cell_size > 0.0))
    throw std::invalid_argument("workspace of team '" + workspace.team + "' has no cells");
  Impl& m = *impl_;
  m.ws = workspace;
  m.s = settings;
  m.width = workspace.geometry.width;
  m.height = workspace.geometry.height;
  m.cell = workspace.geometry.cell_size;
  // Columns at most half the side of a solid part of min(min_obstacle_area, a quarter of the
  // cell), so such a part covers a whole column wherever it stands.
  const double column_edge =
      std::min({ settings.column_size, std::sqrt(settings.min_obstacle_area) / 2, workspace.geometry.cell_size / 4 });
  m.k = std::max(1, int(std::ceil(m.cell / column_edge - 1e-9)));
  m.column = m.cell / m.k;
  const int per_cell = m.k * m.k;
  const int edge = int(std::ceil(settings.edge_margin / m.column - 1e-9));  // columns
  m.in_edge.assign(m.width * m.height * per_cell, false);
  m.usable.assign(m.width * m.height, 0);
  for (int y = 1; y <= m.height; ++y)
    for (int x = 1; x <= m.width; ++x)
      for (int sy = 0; sy < m.k; ++sy)
        for (int sx = 0; sx < m.k; ++sx)
        {
          const int gx = (x - 1) * m.k + sx, gy = (y - 1) * m.k + sy;
          const bool near_edge = gx < edge || gy < edge || gx >= m.width * m.k - edge || gy >= m.height * m.k - edge;
          const int ci = m.index(Cell{ x, y });
          m.in_edge[ci * per_cell + sy * m.k + sx] = near_edge;
          m.usable[ci] += near_edge ? 0 : 1;
        }
  for (int ci = 0; ci < m.width * m.height; ++ci)
    if (m.usable[ci] == 0)
      throw std::invalid_argument("edge_margin " + std::to_string(settings.edge_margin) +
                                  " m leaves no column of a cell; make it smaller than half a cell");
  m.is_static.assign(m.width * m.height, false);
  for (const Cell& c : workspace.obstacles)
    if (workspace.geometry.contains(c))
      m.is_static[m.index(c)] = true;
  m.tracks.assign(m.width * m.height, Impl::Track());
  m.visible.assign(m.width * m.height, false);
  m.under_robot.assign(m.width * m.height, false);
  m.need_fit = settings.fit_floor;
}

ObstacleDetector::~ObstacleDetector() = default;

FrameResult ObstacleDetector::process(const CloudView& view, const CameraPose& pose,
                                      const std::vector<RobotFootprint>& robots, const std::string& expected_frame)
{
  Impl& m = *impl_;
  const ObstacleDetectorSettings& s = m.s;
  FrameResult result;
  const Clock::time_point start = Clock::now();
  Clock::time_point t = start;
  CloudExpectation expected{ s.cloud_width, s.cloud_height, expected_frame };
  XyzOffsets at;
  result.error = checkCloudLayout(view, expected, &at);
  if (!result.error.empty())
    return result;

  // --- the finite points, unorganised (PCL's filters skip NaN anyway; this way they never see them)
  const std::size_t n = std::size_t(view.width) * view.height;
  Cloud& raw = *m.raw;
  raw.resize(n);
  std::size_t kept = 0;
  for (std::uint32_t row = 0; row < view.height; ++row)
  {
    const std::uint8_t* p = view.data + std::size_t(row) * view.row_step;
    for (std::uint32_t col = 0; col < view.width; ++col, p += view.point_step)
    {
      float xyz[3];
      std::memcpy(&xyz[0], p + at.x, 4);
      std::memcpy(&xyz[1], p + at.y, 4);
      std::memcpy(&xyz[2], p + at.z, 4);
      if (std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]))
        raw[kept++] = pcl::PointXYZ(xyz[0], xyz[1], xyz[2]);
    }
  }
  raw.resize(kept);
  raw.width = static_cast<std::uint32_t>(kept);
  raw.height = 1;
  raw.is_dense = true;
  result.finite_points = static_cast<int>(kept);
  result.timings.read = msSince(t);
  if (kept == 0 || kept < s.min_valid_fraction * n)
  {
    std::ostringstream why;
    why << "cloud has no usable depth: " << kept << " of " << n << " points finite (need "
        << int(std::ceil(s.min_valid_fraction * n)) << "); is the sensor covered or blinded?";
    result.error = why.str();
    return result;
  }

  // --- floor plane: once, then only when the camera moved or the floor drifted
  if (s.fit_floor)
  {
    if (m.floor.valid && (translationBetween(pose, m.fit_pose) > s.pose_change_translation ||
                          rotationBetween(pose, m.fit_pose) > s.pose_change_rotation))
      m.need_fit = true;
    if (!m.floor.valid && m.retry_in > 0 && --m.retry_in == 0)
      m.need_fit = true;
    if (m.need_fit)
    {
      pcl::transformPointCloud(raw, *m.in_workspace, toEigen(toTransform(pose)));
      m.fit_pose = pose;
      m.need_fit = false;
      m.drift_frames = 0;
      result.refitted = true;
      const double in_view = view.height > 1 ? m.floorInView(toTransform(pose), view.width, view.height) : 0.0;
      if (!m.fitFloor(m.in_workspace, toTransform(pose), in_view))
      {
        m.floor.valid = false;
        m.floor.correction = RigidTransform();
        m.retry_in = s.refit_retry_frames;
      }
    }
  }
  result.timings.floor_fit = msSince(t);
  const RigidTransform to_workspace = compose(m.floor.correction, toTransform(pose));
  pcl::transformPointCloud(raw, *m.in_workspace, toEigen(to_workspace));
  result.timings.transform = msSince(t);

  // --- what the bare floor would give each column (organised clouds: one ray per pixel)
  const bool organised = view.height > 1;
  if (organised && (!m.have_expected || m.expected_width != view.width || m.expected_height != view.height ||
                    m.expected_for.r != to_workspace.r || m.expected_for.t != to_workspace.t))
    m.computeExpected(to_workspace, view.width, view.height);
  result.timings.expected = msSince(t);

  if (!m.have_thresholds || m.thresholds_for.r != to_workspace.r || m.thresholds_for.t != to_workspace.t)
  {
    m.computeThresholds(to_workspace, organised);
    m.thresholds_for = to_workspace;
    m.have_thresholds = true;
  }

  // --- the workspace box and the height band (each column's band is applied when binning)

  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setMin(Eigen::Vector4f(0.f, 0.f, -m.deepest_band, 1.f));
  crop.setMax(Eigen::Vector4f(float(m.ws.widthM()), float(m.ws.heightM()), float(s.max_height), 1.f));
  crop.setInputCloud(m.in_workspace);
  crop.filter(*m.cropped);
  result.cropped_points = static_cast<int>(m.cropped->size());
  result.timings.crop = msSince(t);

  // --- columns
  const int cells = m.width * m.height, per_cell = m.k * m.k;
  m.total.assign(cells * per_cell, 0);
  m.above.assign(cells * per_cell, 0);
  m.floor_n.assign(cells * per_cell, 0);
  m.floor_sum.assign(cells * per_cell, 0.0);
  for (const pcl::PointXYZ& p : *m.cropped)
  {
    const int col = m.columnOf(p.x, p.y);
    if (col < 0 || p.z < -m.band_below[col])
      continue;  // on the far edge of the box (half-open cells), or below the column's floor band
    m.total[col]++;
    if (p.z >= m.threshold[col])
      m.above[col]++;
    if (std::fabs(p.z) < m.band_below[col])
    {
      m.floor_n[col]++;
      m.floor_sum[col] += p.z;
    }
  }

  result.timings.columns = msSince(t);

  // --- robots: the cell of each centre is cleared, cells the footprint touches are frozen
  const factory_geometry::WorkspaceGeometry& g = m.ws.geometry;
  std::vector<bool> robot_centre(cells, false);
  std::fill(m.under_robot.begin(), m.under_robot.end(), false);
  for (const RobotFootprint& r : robots)
  {
    const double reach = r.radius + s.robot_margin;
    const Cell at_centre = g.cellAtLocal(r.x, r.y);
    for (int y = 1; y <= m.height; ++y)
      for (int x = 1; x <= m.width; ++x)
      {
        const factory_geometry::Point2D c = g.cellCentreLocal(Cell{ x, y });
        const double dx = std::max(0.0, std::fabs(r.x - c.x) - m.cell / 2);
        const double dy = std::max(0.0, std::fabs(r.y - c.y) - m.cell / 2);
        if (dx * dx + dy * dy <= reach * reach)
          m.under_robot[m.index(Cell{ x, y })] = true;
      }
    if (g.contains(at_centre) && at_centre.x >= 1 && at_centre.y >= 1)
      robot_centre[m.index(at_centre)] = true;
  }

  // --- evidence and hysteresis
  const std::vector<Cell> before = perceivedCells();
  result.cells.resize(cells);
  int floor_cells = 0;
  for (int y = 1; y <= m.height; ++y)
    for (int x = 1; x <= m.width; ++x)
    {
      const int ci = m.index(Cell{ x, y });
      CellEvidence& e = result.cells[ci];
      e.cell = Cell{ x, y };
      int seen = 0, low_seen = 0, obstacle = 0, floor_n = 0;
      double floor_sum = 0.0;
      for (int j = ci * per_cell; j < (ci + 1) * per_cell; ++j)
      {
        if (m.in_edge[j])
          continue;
        // the count a seen column is judged against: the floor's expected, or its own
        const double base = organised ? double(m.expected[j]) : double(m.total[j]);
        if (base < s.min_column_points || m.total[j] < s.min_column_fill * base)
          continue;
        ++seen;
        low_seen += m.lowEnough(j);
        if (m.above[j] >= s.column_obstacle_ratio * base)
          ++obstacle;
        else
        {
          floor_n += m.floor_n[j];
          floor_sum += m.floor_sum[j];
        }
      }
      e.visible_fraction = double(seen) / m.usable[ci];
      e.evidence = seen ? double(obstacle) / seen : 0.0;
      e.obstacle_columns = obstacle;
      e.visible = e.visible_fraction >= s.min_visible_fraction;
      e.hit = e.visible && obstacle >= s.min_obstacle_columns && e.evidence >= s.min_evidence;
      // without a hit, a cell is free only if enough of it could show an object of
      // min_obstacle_height; else it is not seen this frame (unknown, or occupied as it was)
      if (!e.hit && double(low_seen) / m.usable[ci] < s.min_visible_fraction)
        e.visible = false;
      e.robot = m.under_robot[ci];
      m.visible[ci] = e.visible;
      Impl::Track& track = m.tracks[ci];
      if (robot_centre[ci])
        track = Impl::Track();
      else if (!e.robot && e.visible)
      {
        if (e.hit)
        {
          track.misses = 0;
          if (++track.hits >= s.frames_to_occupy)
            track.occupied = true;
        }
        else
        {
          track.hits = 0;
          if (++track.misses >= s.frames_to_free)
            track.occupied = false;
        }
      }
      // floor drift: the mean height of the floor columns (|z| < floor_band)
      if (e.visible && !e.robot && floor_n >= 50)
      {
        ++floor_cells;
        result.floor_drift = std::max(result.floor_drift, std::fabs(floor_sum / floor_n));
      }
    }
  if (s.fit_floor && floor_cells > 0 && !result.refitted)
  {
    m.drift_frames = result.floor_drift > s.refit_offset ? m.drift_frames + 1 : 0;
    if (m.drift_frames >= s.refit_frames)
      m.need_fit = true;
  }
  result.changed = perceivedCells() != before;
  result.ok = true;
  result.timings.cells = msSince(t);
  result.timings.total = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return result;
}

CellState ObstacleDetector::state(const Cell& c) const
{
  const Impl& m = *impl_;
  if (!m.ws.geometry.contains(c) || c.x < 1 || c.y < 1)
    return CellState::Unknown;
  const int i = m.index(c);
  if (m.is_static[i] || m.tracks[i].occupied)
    return CellState::Occupied;
  return (m.visible[i] || m.under_robot[i]) ? CellState::Free : CellState::Unknown;
}

std::vector<CellState> ObstacleDetector::states() const
{
  std::vector<CellState> out;
  for (int y = 1; y <= impl_->height; ++y)
    for (int x = 1; x <= impl_->width; ++x)
      out.push_back(state(Cell{ x, y }));
  return out;
}

std::vector<Cell> ObstacleDetector::perceivedCells() const
{
  const Impl& m = *impl_;
  std::vector<Cell> out;
  for (int y = 1; y <= m.height; ++y)
    for (int x = 1; x <= m.width; ++x)
    {
      const int i = m.index(Cell{ x, y });
      if (m.tracks[i].occupied && !m.is_static[i])
        out.push_back(Cell{ x, y });
    }
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<Cell>& ObstacleDetector::staticCells() const
{
  return impl_->ws.obstacles;
}

const FloorFit& ObstacleDetector::floor() const
{
  return impl_->floor;
}

const TeamWorkspace& ObstacleDetector::workspace() const
{
  return impl_->ws;
}

const ObstacleDetectorSettings& ObstacleDetector::settings() const
{
  return impl_->s;
}

double ObstacleDetector::columnSize() const
{
  return impl_->column;
}

std::vector<Cell> ObstacleDetector::unresolvedCells() const
{
  const Impl& m = *impl_;
  std::vector<Cell> out;
  if (!m.have_expected)
    return out;
  const int per_cell = m.k * m.k;
  for (int y = 1; y <= m.height; ++y)
    for (int x = 1; x <= m.width; ++x)
    {
      const int ci = m.index(Cell{ x, y });
      int resolved = 0;
      for (int j = ci * per_cell; j < (ci + 1) * per_cell; ++j)
        resolved += !m.in_edge[j] && m.expected[j] >= m.s.min_column_points && m.lowEnough(j);
      if (double(resolved) / m.usable[ci] < m.s.min_visible_fraction)
        out.push_back(Cell{ x, y });
    }
  return out;
}

double ObstacleDetector::maxHeightThreshold() const
{
  return impl_->have_thresholds ? impl_->highest_threshold : impl_->s.min_height;
}

void ObstacleDetector::requestRefit()
{
  impl_->need_fit = impl_->s.fit_floor;
}

void ObstacleDetector::reset()
{
  for (Impl::Track& t : impl_->tracks)
    t = Impl::Track();
}

}  // namespace factory_perception
