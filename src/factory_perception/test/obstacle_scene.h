// Scenes of known geometry for the obstacle tests and the benchmark: team1 of the toy factory
// (5 x 3 cells of 0.5 m, scenario obstacle (3, 2)) seen by a Kinect v1 on the south side.
#ifndef FACTORY_PERCEPTION_TEST_OBSTACLE_SCENE_H
#define FACTORY_PERCEPTION_TEST_OBSTACLE_SCENE_H

#include <factory_perception/camera_pose.h>
#include <factory_perception/obstacle_detector.h>
#include <factory_perception/synthetic_scene.h>
#include <factory_perception/team_workspace.h>

#include <cmath>
#include <utility>
#include <vector>

namespace factory_perception
{
namespace test
{
inline TeamWorkspace toyTeam()
{
  TeamWorkspace ws;
  ws.team = "team1";
  ws.geometry.width = 5;
  ws.geometry.height = 3;
  ws.geometry.cell_size = 0.5;
  ws.obstacles = { Cell{ 3, 2 } };
  for (const auto& r : { std::make_pair("w1", Cell{ 1, 2 }), std::make_pair("d1", Cell{ 2, 1 }) })
  {
    TeamRobot robot;
    robot.name = r.first;
    robot.type = robot.name == "w1" ? "wet_worker" : "dry_worker";
    robot.radius = 0.15;
    robot.start = r.second;
    ws.robots.push_back(robot);
  }
  return ws;
}

// kinect_link 0.4 m south of the grid, 2.2 m up, looking north 62 deg down: sees every cell.
inline CameraPose kinectBody()
{
  return CameraPose{ 1.25, -0.4, 2.2, 0.0, 1.089, M_PI / 2 };
}

inline CameraPose kinectOptical()
{
  return opticalFromBody(kinectBody());
}

inline SensorModel kinectNoise(std::uint32_t seed)
{
  SensorModel s;
  s.depth_noise = 2.85e-3;
  s.dropout = 0.01;
  s.disparity_step = 0.125;
  s.seed = seed;
  return s;
}

// A box standing in a cell: `size` m square, `height` m tall, centred in the cell.
inline SceneBox boxInCell(const TeamWorkspace& ws, Cell c, double size, double height)
{
  const factory_geometry::Point2D m = ws.geometry.cellCentreLocal(c);
  return SceneBox{ m.x - size / 2, m.y - size / 2, 0.0, m.x + size / 2, m.y + size / 2, height };
}

// The scene with the scenario obstacle as a 0.36 m box (7 cm from its cell's edges, more than
// noise plus a few cm of calibration error) and the given extra boxes.
inline SyntheticScene sceneWith(const TeamWorkspace& ws, const std::vector<SceneBox>& extra)
{
  SyntheticScene scene;
  for (const Cell& c : ws.obstacles)
    scene.boxes.push_back(boxInCell(ws, c, 0.36, 0.25));
  scene.boxes.insert(scene.boxes.end(), extra.begin(), extra.end());
  return scene;
}

inline XyzCloud render(const SyntheticScene& scene, std::uint32_t seed, const CameraPose& optical = kinectOptical())
{
  XyzCloud cloud = renderScene(scene, optical, PinholeIntrinsics(), kinectNoise(seed));
  cloud.frame_id = "team1/kinect_optical_frame";
  return cloud;
}

}  // namespace test
}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TEST_OBSTACLE_SCENE_H
