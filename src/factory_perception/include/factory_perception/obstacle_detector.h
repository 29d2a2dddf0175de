// Kinect obstacle detection for one team's workspace (issue 11), ROS-free: an organised cloud
// and the camera pose in `<team>/workspace` in, per-cell evidence and the occupied cells out.
//
// Per frame: validate the cloud, transform it into the workspace frame (corrected by the floor
// plane fit), crop it to the workspace box and the height band (PCL CropBox), then split every
// cell into columns of `column_size`. From the camera model and pose, each column has an
// expected count: the points the bare floor would give it. A column is seen when it holds at
// least `min_column_fill` of that count (less: hidden behind something, or out of view); it is
// an obstacle column when the points in [min_height, max_height] reach
// `column_obstacle_ratio` of it. Ratios against the expected count make the point density
// (which falls with distance) irrelevant, keep the floor's depth noise out, and keep out the
// floor points that noise along the rays carries, lifted, into the shadows behind objects. A
// cell's evidence is its obstacle columns over its seen columns: normalised by how much of
// the cell the camera sees, so a far or half-hidden cell is not penalised; a cell seen less
// than `min_visible_fraction` is unknown this frame. An unorganised cloud (no pixel grid) falls
// back to the columns' own counts. Columns
// within `edge_margin` of the grid's outer edge are left out (see the setting).
//
// The floor: a RANSAC plane (PCL SACSegmentation on a VoxelGrid-downsampled band around
// z = 0) corrects the calibrated pose's tilt and height. It is fitted once, and again only
// when the camera pose changes or the floor drifts from z = 0 for `refit_frames` frames.
//
// Over frames: a cell becomes occupied after `frames_to_occupy` consecutive frames with
// evidence and free after `frames_to_free` consecutive frames seen without; unknown frames
// change neither count. Cells under tracked robots are never reported (see process()).
// Scenario obstacles are always obstacles.
#ifndef FACTORY_PERCEPTION_OBSTACLE_DETECTOR_H
#define FACTORY_PERCEPTION_OBSTACLE_DETECTOR_H

#include <factory_geometry/workspace_geometry.h>
#include <factory_perception/camera_pose.h>
#include <factory_perception/cloud_view.h>
#include <factory_perception/team_workspace.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace factory_perception
{
using factory_geometry::Cell;

struct ObstacleDetectorSettings
{
  // --- the cloud
  std::uint32_t cloud_width = 640;  // expected organised size (Kinect v1); 0 = any
  std::uint32_t cloud_height = 480;
  double min_valid_fraction = 0.02;  // fewer finite points than this fraction: the frame is rejected
  // --- the height band, workspace frame, floor at z = 0
  double min_height = 0.015;  // [m] a point at or above is obstacle; below is floor (and its noise)
  // The depth noise: sigma = depth_noise * z^2 along the ray (Kinect v1: 2.85e-3 1/m), which is
  // a height sigma of camera height * depth_noise * z at a floor column of depth z. A column's
  // height threshold is at least noise_sigmas of its median's sigma (1.25 sigma / sqrt of its
  // expected points), its floor band at least 3 sigma: both grow with depth^2.
  double depth_noise = 2.85e-3;  // [1/m]
  double noise_sigmas = 3.0;
  // The depth terraces: a structured-light sensor reports disparity in steps, so depth comes
  // in levels depth_quantisation * z^2 apart (Kinect v1: 1/8 px over fx 580 px and a 7.5 cm
  // baseline, 2.87e-3 1/m: 3.3 cm at 3.4 m, as tall as the noise). A column's median sits on
  // a level, up to half a step from the floor: the threshold adds that half step, and the
  // floor fit takes every point within 2.5 sigma of noise and terraces. 0: continuous depth.
  double depth_quantisation = 2.87e-3;  // [1/m]
  double max_height = 1.0;              // [m] points above are ignored (people, the ceiling)
  double floor_band = 0.05;             // [m] points below -floor_band are dropped (holes, outliers)
  // --- evidence
  // The depth camera's model: it says how many points the bare floor gives each column from the
  // current pose (the "expected" count), so evidence is normalised by what the camera could see.
  PinholeIntrinsics camera;  // Kinect v1 registered depth by default; scaled to the cloud's size
  // [m] largest column edge. Columns are at most half the side of min_obstacle_area and a
  // quarter of the cell, so a solid part of min(min_obstacle_area, cell^2 / 4) covers a whole
  // column wherever it stands; the camera's footprint at a column's range decides whether the
  // column is resolved (min_column_points) or unknown.
  double column_size = 0.05;
  double min_obstacle_area = 0.0009;  // [m^2] a solid part of min(this, cell^2 / 4) above the threshold marks its cell
  int min_column_points = 3;          // a column the floor would give fewer points is out of view
  // [m] the lowest object never reported free: a column whose threshold (noise and terraces at
  // its range) is above it cannot see such an object, and a cell with too few other columns is
  // not free on a frame without evidence (it stays unknown, or occupied; said at start). An
  // object that does show there still counts. 0: any threshold will do
  double min_obstacle_height = 0.05;
  double min_column_fill = 0.3;        // a column holding less of its expected points is hidden (unknown)
  double column_obstacle_ratio = 0.5;  // points in the band, over the expected, that make an obstacle column
  double min_visible_fraction = 0.25;  // a cell seen less than this is unknown this frame
  // [m] columns this close to the grid's outer edge give no evidence: depth noise runs along
  // the rays, and carries floor points from beyond the far edge into the box, lifted
  double edge_margin = 0.0;
  // obstacle share of the seen part of a cell that is evidence (0: the area rule alone; with 0
  // single noise columns of the oblique toy view turn cells occupied, see docs/perception.md)
  double min_evidence = 0.02;
  int min_obstacle_columns = 2;  // and at least this many obstacle columns
  // --- hysteresis
  int frames_to_occupy = 3;  // N: consecutive frames with evidence before a cell is occupied
  int frames_to_free = 5;    // M: consecutive frames seen without evidence before it is free again
  // --- robots
  double robot_margin = 0.05;  // [m] added to each robot's footprint radius
  // --- floor plane
  bool fit_floor = true;          // false: trust the calibrated pose (floor exactly z = 0)
  double floor_fit_band = 0.10;   // [m] points within this of z = 0 take part in the fit
  double floor_fit_margin = 1.0;  // [m] ... from the grid and this far around it
  double floor_voxel = 0.03;      // [m] VoxelGrid leaf of the fit's input
  // [m] RANSAC inlier distance; the least squares refit takes points within the larger of this
  // and 2.5 sigma of the depth noise and terraces at the point's depth (at most floor_fit_band),
  // so it sees the whole noisy floor, not a slice biased to one tilt or one terrace
  double floor_distance = 0.04;
  int floor_iterations = 200;   // RANSAC iterations
  int min_floor_inliers = 300;  // fewer: no floor found
  // a plane is the floor only if its inliers are at least this share of the points the floor
  // in view would give (organised clouds), and it lies inside the fit band by floor_distance
  double min_floor_fraction = 0.3;
  double max_floor_tilt = 0.17;           // [rad] a plane tilted more (~10 deg) is not the floor
  double max_floor_offset = 0.10;         // [m] a plane farther from z = 0 is not the floor
  double refit_offset = 0.008;            // [m] floor drift (a cell's mean floor height) that triggers a refit
  int refit_frames = 3;                   // consecutive drifting frames before refitting
  int refit_retry_frames = 30;            // after a failed fit, try again this many frames later
  double pose_change_translation = 0.01;  // [m] a camera pose change that triggers a refit
  double pose_change_rotation = 0.01;     // [rad]
};

// "" if the settings are usable, else the first bad one, its value and the rule.
std::string checkSettings(const ObstacleDetectorSettings& s);

enum class CellState : std::uint8_t
{
  Unknown,  // not seen in the last frame, and not occupied
  Free,
  Occupied,  // a scenario obstacle or a perceived one
};

// A robot's footprint in the workspace frame.
struct RobotFootprint
{
  std::string name;
  double x = 0.0;        // [m]
  double y = 0.0;        // [m]
  double radius = 0.15;  // [m] without the margin
};

struct CellEvidence
{
  Cell cell;
  double visible_fraction = 0.0;  // seen columns / columns of the cell
  double evidence = 0.0;          // obstacle columns / seen columns
  int obstacle_columns = 0;
  bool visible = false;  // visible_fraction >= min_visible_fraction
  bool hit = false;      // evidence of an obstacle this frame
  bool robot = false;    // under a tracked robot: ignored
};

struct FloorFit
{
  bool valid = false;     // false: the calibrated pose is used as it is
  int fits = 0;           // plane fits so far
  double tilt = 0.0;      // [rad] of the fitted floor against the calibrated z = 0
  double offset = 0.0;    // [m] height of the fitted floor at the workspace centre
  double residual = 0.0;  // [m] RMS distance of the inliers to the plane
  int inliers = 0;
  std::string error;          // why the last fit was rejected
  RigidTransform correction;  // applied after the pose: the fitted floor becomes z = 0
};

// Where a frame's time went [ms], for the benchmark and the diagnostics.
struct FrameTimings
{
  double read = 0.0;       // layout check, finite points out of the cloud
  double floor_fit = 0.0;  // only in frames that fit the floor
  double transform = 0.0;  // into the workspace frame (pcl::transformPointCloud)
  double crop = 0.0;       // pcl::CropBox
  double expected = 0.0;   // the floor's expected counts (only when the pose changed)
  double columns = 0.0;    // binning the points into columns
  double cells = 0.0;      // evidence, robots, hysteresis
  double total = 0.0;
};

struct FrameResult
{
  bool ok = false;
  std::string error;                // why the frame was rejected (the map is kept as it was)
  std::vector<CellEvidence> cells;  // row-major: y = 1..H, x = 1..W within
  int finite_points = 0;
  int cropped_points = 0;    // in the workspace box and height band
  bool refitted = false;     // the floor was fitted in this frame
  double floor_drift = 0.0;  // [m] largest |mean height| of a cell's floor columns in this frame
  bool changed = false;      // the perceived cells changed
  FrameTimings timings;
};

class ObstacleDetector
{
public:
  // Throws std::invalid_argument on bad settings or an empty workspace.
  ObstacleDetector(const TeamWorkspace& workspace, const ObstacleDetectorSettings& settings);
  ~ObstacleDetector();
  ObstacleDetector(const ObstacleDetector&) = delete;
  ObstacleDetector& operator=(const ObstacleDetector&) = delete;

  // One frame. `pose` is the cloud frame's pose in the workspace frame; `expected` what the
  // cloud must look like (size from the settings is used when `expected` leaves it 0). A bad
  // frame returns ok = false with the reason and leaves the map unchanged. A cell holding a
  // robot's centre is cleared; other cells its footprint (+ margin) touches are frozen for the
  // frame (neither count moves), so a robot passing an obstacle does not flicker it.
  FrameResult process(const CloudView& cloud, const CameraPose& pose, const std::vector<RobotFootprint>& robots,
                      const std::string& expected_frame = "");

  CellState state(const Cell& c) const;
  std::vector<CellState> states() const;     // row-major like FrameResult::cells
  std::vector<Cell> perceivedCells() const;  // occupied and not a scenario obstacle, sorted
  const std::vector<Cell>& staticCells() const;
  const FloorFit& floor() const;
  const TeamWorkspace& workspace() const;
  const ObstacleDetectorSettings& settings() const;
  double columnSize() const;  // [m] the columns' edge, from the cell and min_obstacle_area
  // After a frame: cells whose columns the camera cannot resolve from this pose (too few
  // pixels a column at their range, or out of view): always unknown, never free.
  std::vector<Cell> unresolvedCells() const;
  // [m] the highest height threshold over the grid (the noise model at the farthest column)
  double maxHeightThreshold() const;
  // The next frame fits the floor again.
  void requestRefit();
  // Forget every perceived cell (the scenario's stay).
  void reset();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_OBSTACLE_DETECTOR_H
