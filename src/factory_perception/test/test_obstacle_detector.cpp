// The obstacle library on synthetic Kinect clouds of known geometry (no roscore).
#include "obstacle_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>

using factory_perception::Cell;
using namespace factory_perception;
using namespace factory_perception::test;

namespace
{
std::set<std::pair<int, int>> cellSet(const std::vector<Cell>& cells)
{
  std::set<std::pair<int, int>> out;
  for (const Cell& c : cells)
    out.insert({ c.x, c.y });
  return out;
}

std::set<std::pair<int, int>> hits(const FrameResult& r)
{
  std::set<std::pair<int, int>> out;
  for (const CellEvidence& e : r.cells)
    if (e.hit)
      out.insert({ e.cell.x, e.cell.y });
  return out;
}

const std::string kFrame = "team1/kinect_optical_frame";

// Runs `frames` frames of one scene (a new noise seed each) and returns the last result.
FrameResult run(ObstacleDetector& d, const SyntheticScene& scene, int frames, std::uint32_t seed0,
                const std::vector<RobotFootprint>& robots = {}, const CameraPose& believed = kinectOptical(),
                const CameraPose& actual = kinectOptical())
{
  FrameResult r;
  for (int i = 0; i < frames; ++i)
  {
    const XyzCloud cloud = render(scene, seed0 + i, actual);
    r = d.process(cloud.view(), believed, robots, kFrame);
    EXPECT_TRUE(r.ok) << r.error;
  }
  return r;
}
}  // namespace

TEST(ObstacleDetector, KnownBoxesGiveExactlyThoseCells)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  // a 3 cm high plate far away, a 10 cm box near, a 20 cm box across no boundary, in a corner cell
  const SyntheticScene scene =
      sceneWith(ws, { boxInCell(ws, Cell{ 2, 3 }, 0.15, 0.03), boxInCell(ws, Cell{ 4, 1 }, 0.12, 0.10),
                      boxInCell(ws, Cell{ 5, 3 }, 0.25, 0.20) });
  const FrameResult r = run(d, scene, 4, 100);
  EXPECT_EQ(hits(r), (std::set<std::pair<int, int>>{ { 2, 3 }, { 3, 2 }, { 4, 1 }, { 5, 3 } }));
  EXPECT_EQ(cellSet(d.perceivedCells()), (std::set<std::pair<int, int>>{ { 2, 3 }, { 4, 1 }, { 5, 3 } }));
  EXPECT_EQ(d.state(Cell{ 3, 2 }), CellState::Occupied);  // the scenario's, never in perceivedCells
  EXPECT_EQ(d.state(Cell{ 1, 1 }), CellState::Free);
  for (const CellEvidence& e : r.cells)
    EXPECT_GT(e.visible_fraction, 0.5) << formatCell(e.cell) << " is barely seen from this pose";
}

TEST(ObstacleDetector, FloorNoiseAloneGivesNoCell)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  SyntheticScene floor_only;  // not even the scenario's box
  for (int i = 0; i < 20; ++i)
  {
    const XyzCloud cloud = render(floor_only, 200 + i);
    const FrameResult r = d.process(cloud.view(), kinectOptical(), {}, kFrame);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_TRUE(hits(r).empty()) << "frame " << i << ": " << hits(r).size() << " cells from noise";
  }
  EXPECT_TRUE(d.perceivedCells().empty());
}

TEST(ObstacleDetector, BoxStraddlingACellBoundaryOccupiesBothCells)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  // x from 0.9 to 1.1: cells 2 and 3 of row 1 (x = 1.0 is the boundary, half-open cells)
  const FrameResult r = run(d, sceneWith(ws, { SceneBox{ 0.9, 0.1, 0.0, 1.1, 0.3, 0.1 } }), 3, 300);
  EXPECT_EQ(hits(r), (std::set<std::pair<int, int>>{ { 2, 1 }, { 3, 1 }, { 3, 2 } }));
}

TEST(ObstacleDetector, RobotsOwnPointsAreNotReported)
{
  const TeamWorkspace ws = toyTeam();
  SyntheticScene scene = sceneWith(ws, {});
  scene.cylinders.push_back(SceneCylinder{ 0.25, 0.75, 0.15, 0.40 });  // w1 in (1, 2)
  const std::vector<RobotFootprint> robots = { { "w1", 0.25, 0.75, 0.15 } };

  ObstacleDetector tracked(ws, ObstacleDetectorSettings());
  const FrameResult r = run(tracked, scene, 8, 400, robots);
  EXPECT_TRUE(tracked.perceivedCells().empty()) << formatCell(tracked.perceivedCells().front());
  EXPECT_TRUE(r.cells[ws.geometry.width].robot);  // (1, 2)
  EXPECT_EQ(tracked.state(Cell{ 1, 2 }), CellState::Free);

  // the same cloud without the robot's pose: its points are an obstacle (the test can fail)
  ObstacleDetector untracked(ws, ObstacleDetectorSettings());
  run(untracked, scene, 8, 400);
  EXPECT_EQ(cellSet(untracked.perceivedCells()), (std::set<std::pair<int, int>>{ { 1, 2 } }));

  // once its pose arrives, the robot's cell is cleared at once
  run(untracked, scene, 1, 500, robots);
  EXPECT_TRUE(untracked.perceivedCells().empty());
}

TEST(ObstacleDetector, ARobotBetweenCellsFreezesTheCellsItTouches)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  // an obstacle in (2, 2); a robot crossing from (1, 2) to (1, 3) with its footprint's margin
  // reaching into (2, 2) and (2, 3)
  SyntheticScene scene = sceneWith(ws, { boxInCell(ws, Cell{ 2, 2 }, 0.2, 0.1) });
  run(d, scene, 3, 600);
  ASSERT_EQ(cellSet(d.perceivedCells()), (std::set<std::pair<int, int>>{ { 2, 2 } }));
  scene.cylinders.push_back(SceneCylinder{ 0.33, 1.0, 0.15, 0.4 });
  run(d, scene, 10, 610, { { "w1", 0.33, 1.0, 0.15 } });
  EXPECT_EQ(cellSet(d.perceivedCells()), (std::set<std::pair<int, int>>{ { 2, 2 } }))
      << "the obstacle next to a passing robot must stay";
}

TEST(ObstacleDetector, AOneFrameBlipNeverAppears)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetectorSettings s;
  ObstacleDetector d(ws, s);
  const SyntheticScene empty = sceneWith(ws, {});
  const SyntheticScene blip = sceneWith(ws, { boxInCell(ws, Cell{ 4, 2 }, 0.2, 0.2) });
  int seed = 700;
  for (int round = 0; round < 5; ++round)
  {
    // the blip lasts up to N - 1 frames, then the cell is seen empty
    for (int i = 0; i < s.frames_to_occupy - 1; ++i)
    {
      const XyzCloud cloud = render(blip, seed++);
      const FrameResult r = d.process(cloud.view(), kinectOptical(), {}, kFrame);
      ASSERT_TRUE(r.ok);
      EXPECT_EQ(hits(r).count({ 4, 2 }), 1u) << "the blip must be evidence, or this test shows nothing";
      EXPECT_FALSE(r.changed);
      EXPECT_TRUE(d.perceivedCells().empty());
    }
    const FrameResult r = run(d, empty, 1, seed++);
    EXPECT_FALSE(r.changed);
    EXPECT_TRUE(d.perceivedCells().empty());
  }
}

TEST(ObstacleDetector, AppearsAfterNFramesAndARemovedBoxDisappearsAfterMFrames)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetectorSettings s;
  s.frames_to_occupy = 3;
  s.frames_to_free = 4;
  ObstacleDetector d(ws, s);
  const SyntheticScene with_box = sceneWith(ws, { boxInCell(ws, Cell{ 1, 3 }, 0.2, 0.1) });
  const SyntheticScene without = sceneWith(ws, {});
  int seed = 800;
  for (int i = 1; i <= s.frames_to_occupy; ++i)
  {
    const FrameResult r = run(d, with_box, 1, seed++);
    EXPECT_EQ(r.changed, i == s.frames_to_occupy) << "frame " << i;
    EXPECT_EQ(d.perceivedCells().size(), i == s.frames_to_occupy ? 1u : 0u) << "frame " << i;
  }
  for (int i = 1; i <= s.frames_to_free; ++i)
  {
    const FrameResult r = run(d, without, 1, seed++);
    EXPECT_EQ(r.changed, i == s.frames_to_free) << "frame " << i;
    EXPECT_EQ(d.perceivedCells().size(), i == s.frames_to_free ? 0u : 1u) << "frame " << i;
  }
  EXPECT_EQ(d.state(Cell{ 1, 3 }), CellState::Free);
}

TEST(ObstacleDetector, CellsOutOfViewAreUnknownAndKeepTheirState)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  const SyntheticScene scene = sceneWith(ws, { boxInCell(ws, Cell{ 5, 3 }, 0.2, 0.1) });
  run(d, scene, 3, 900);
  ASSERT_EQ(cellSet(d.perceivedCells()), (std::set<std::pair<int, int>>{ { 5, 3 } }));
  // turn the camera west: the east columns leave the view
  CameraPose body = kinectBody();
  body.yaw += 0.45;
  body.x = 0.6;
  const CameraPose turned = opticalFromBody(body);
  const FrameResult r = run(d, scene, 6, 910, {}, turned, turned);
  int unknown = 0;
  for (const CellEvidence& e : r.cells)
    if (!e.visible)
    {
      ++unknown;
      EXPECT_FALSE(e.hit);
      EXPECT_NE(d.state(e.cell), CellState::Free) << formatCell(e.cell) << " is out of view: unknown, not free";
    }
  EXPECT_GT(unknown, 0) << "the turned camera should lose some cells";
  EXPECT_FALSE(r.cells[2 * 5 + 4].visible);  // (5, 3)
  EXPECT_EQ(d.state(Cell{ 5, 3 }), CellState::Occupied) << "an obstacle out of view is still there";
}

TEST(ObstacleDetector, AHalfSeenCellIsJudgedOnWhatIsSeen)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  // a tall box in (2, 1) hides part of (2, 2) behind it; an object in the seen part of (2, 2)
  const SyntheticScene scene =
      sceneWith(ws, { SceneBox{ 0.55, 0.30, 0.0, 0.95, 0.48, 0.6 }, SceneBox{ 0.85, 0.85, 0.0, 0.95, 0.95, 0.05 } });
  const FrameResult r = run(d, scene, 3, 1000);
  const CellEvidence& half = r.cells[1 * 5 + 1];  // (2, 2)
  EXPECT_LT(half.visible_fraction, 0.9);
  EXPECT_TRUE(half.hit) << "evidence " << half.evidence << " of a visible fraction " << half.visible_fraction;
}

TEST(ObstacleDetector, FloorFitCorrectsACalibrationAFewCentimetresOff)
{
  const TeamWorkspace ws = toyTeam();
  const SyntheticScene scene =
      sceneWith(ws, { boxInCell(ws, Cell{ 2, 3 }, 0.15, 0.03), boxInCell(ws, Cell{ 4, 1 }, 0.15, 0.05) });
  CameraPose believed_body = kinectBody();
  believed_body.z += 0.04;       // 4 cm too high
  believed_body.pitch -= 0.008;  // 0.5 deg; more also shifts the boxes sideways, which no floor fit corrects
  believed_body.roll += 0.008;
  const CameraPose believed = opticalFromBody(believed_body);
  // where the true floor's centre lands in the believed workspace frame
  const RigidTransform actual = toTransform(kinectOptical());
  RigidTransform actual_inverse;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      actual_inverse.r[i * 3 + j] = actual.r[j * 3 + i];
    actual_inverse.t[i] = -(actual.r[i] * actual.t[0] + actual.r[3 + i] * actual.t[1] + actual.r[6 + i] * actual.t[2]);
  }
  const double expected_offset = compose(toTransform(believed), actual_inverse).apply({ 1.25, 0.75, 0.0 })[2];

  ObstacleDetector fitted(ws, ObstacleDetectorSettings());
  const FrameResult r = run(fitted, scene, 10, 1100, {}, believed);
  EXPECT_EQ(hits(r), (std::set<std::pair<int, int>>{ { 2, 3 }, { 3, 2 }, { 4, 1 } }));
  ASSERT_TRUE(fitted.floor().valid) << fitted.floor().error;
  EXPECT_NEAR(fitted.floor().offset, expected_offset, 0.005);
  EXPECT_GT(std::fabs(expected_offset), 0.03);
  EXPECT_LT(fitted.floor().residual, 0.03);
  EXPECT_EQ(fitted.floor().fits, 1) << "a fixed camera pays one fit";

  ObstacleDetectorSettings no_fit;
  no_fit.fit_floor = false;
  ObstacleDetector trusting(ws, no_fit);
  const FrameResult wrong = run(trusting, scene, 1, 1100, {}, believed);
  EXPECT_NE(hits(wrong), hits(r)) << "without the fit the 4 cm error should show";

  // a new calibration (the camera moved): one more fit
  CameraPose moved = believed_body;
  moved.x += 0.05;
  run(fitted, scene, 3, 1200, {}, opticalFromBody(moved), opticalFromBody(moved));
  EXPECT_EQ(fitted.floor().fits, 2);
}

TEST(ObstacleDetector, AFloorThatDriftsIsRefitted)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  const SyntheticScene scene = sceneWith(ws, {});
  run(d, scene, 3, 1300);
  ASSERT_EQ(d.floor().fits, 1);
  // the camera sags 1 cm without anybody telling tf
  CameraPose sagged = kinectBody();
  sagged.z -= 0.012;
  run(d, scene, 8, 1310, {}, kinectOptical(), opticalFromBody(sagged));
  EXPECT_EQ(d.floor().fits, 2);
  EXPECT_NEAR(d.floor().offset, 0.012, 0.004) << "a camera lower than tf says sees the floor higher";
}

namespace
{
struct BadCloudCase
{
  const char* what;
  const char* expect;  // part of the error
};

void expectRejected(ObstacleDetector& d, const CloudView& v, const char* what, const char* expect,
                    const std::vector<Cell>& map_before)
{
  const FrameResult r = d.process(v, kinectOptical(), {}, kFrame);
  EXPECT_FALSE(r.ok) << what;
  EXPECT_NE(r.error.find(expect), std::string::npos) << what << ": " << r.error;
  EXPECT_EQ(cellSet(d.perceivedCells()), cellSet(map_before)) << what << ": the last good map must stay";
}
}  // namespace

namespace
{
// A floor of `side` m square in cells of `cell` m, no scenario obstacle, no robot.
TeamWorkspace squareFloor(double side, double cell)
{
  TeamWorkspace ws;
  ws.team = "team1";
  ws.geometry.width = int(std::lround(side / cell));
  ws.geometry.height = ws.geometry.width;
  ws.geometry.cell_size = cell;
  return ws;
}

// The Kinect straight above (x, y) at `height` m, looking down.
CameraPose straightDown(double x, double y, double height)
{
  return opticalFromBody(CameraPose{ x, y, height, 0.0, M_PI / 2, M_PI / 2 });
}

CellState afterFrames(ObstacleDetector& d, const SyntheticScene& scene, const CameraPose& pose, Cell c,
                      std::uint32_t seed)
{
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(d.process(render(scene, seed + i, pose).view(), pose, {}, kFrame).ok);
  return d.state(c);
}

const char* name(CellState s)
{
  return s == CellState::Occupied ? "occupied" : s == CellState::Free ? "free" : "unknown";
}
}  // namespace

TEST(ObstacleDetector, SmallCellsSeeSmallObjects)
{
  // 5 cm cells (a LEGO factory on a table): one 5 cm column a cell and two needed made every
  // such cell free whatever stood in it. A 3 cm cube 1.5 m below the camera is occupied.
  const TeamWorkspace ws = squareFloor(0.5, 0.05);
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  EXPECT_LE(d.columnSize(), 0.0125 + 1e-9);
  const CameraPose pose = straightDown(0.25, 0.25, 1.5);
  const SyntheticScene scene = sceneWith(ws, { boxInCell(ws, Cell{ 4, 6 }, 0.03, 0.03) });
  EXPECT_EQ(afterFrames(d, scene, pose, Cell{ 4, 6 }, 500), CellState::Occupied);
  EXPECT_EQ(cellSet(d.perceivedCells()), (std::set<std::pair<int, int>>{ { 4, 6 } }));
}

TEST(ObstacleDetector, BareFloorFarAwayIsNeverAnObstacle)
{
  // The mock mounts the Kinect straight above a large floor, 4 m up: the corners are 4.6 m
  // away, where the depth noise (sigma 6 cm along the ray) is four times the fixed 1.5 cm.
  // Library defaults (1.5 cm columns, ~5 pixels each there) cannot see min_obstacle_height:
  // unknown, never free; the node's 5 cm columns (min_obstacle_area 0.01) can: free.
  const TeamWorkspace ws = squareFloor(4.0, 0.5);
  for (double area : { ObstacleDetectorSettings().min_obstacle_area, 0.01 })
  {
    ObstacleDetectorSettings s;
    s.min_obstacle_area = area;
    ObstacleDetector d(ws, s);
    const CameraPose pose = straightDown(2.0, 2.0, 4.0);
    for (int i = 0; i < 8; ++i)
      ASSERT_TRUE(d.process(render(sceneWith(ws, {}), 900 + i, pose).view(), pose, {}, kFrame).ok);
    EXPECT_EQ(d.perceivedCells(), std::vector<Cell>()) << area;
    EXPECT_GT(d.maxHeightThreshold(), d.settings().min_height);
    int free_cells = 0, unknown_cells = 0;
    for (CellState st : d.states())
      (st == CellState::Free ? free_cells : unknown_cells) += 1;
    EXPECT_EQ(std::size_t(unknown_cells), d.unresolvedCells().size()) << area;
    if (area >= 0.01)
      EXPECT_EQ(free_cells, 8 * 8);
    else
      EXPECT_EQ(free_cells, 0);
  }
}

TEST(ObstacleDetector, BareFloorUnderAnOverheadKinectIsFreeThroughItsDepthTerraces)
{
  // The mock mounts the Kinect straight above floors it cannot see from the side, 3.2..4 m up
  // (generated soak factories). Its depth comes in disparity terraces as tall as the noise;
  // a floor fit on a 4 cm slice of them sat 2 cm off, and a column's median sits on a
  // terrace: 22 of 30 bare cells of `cogfactory generate --seed 2 --perception` occupied.
  struct Case
  {
    double width, height, cell, camera_height;
  };
  for (const Case& c : { Case{ 3.6, 3.0, 0.6, 3.4 }, Case{ 2.25, 3.0, 0.75, 3.4 }, Case{ 3.0, 3.0, 0.5, 3.2 },
                         Case{ 4.0, 3.0, 0.5, 3.6 }, Case{ 4.0, 4.0, 1.0, 4.0 } })
    for (double area : { ObstacleDetectorSettings().min_obstacle_area, 0.01 })  // default, the node's
    {
      TeamWorkspace ws;
      ws.team = "team1";
      ws.geometry.width = int(std::lround(c.width / c.cell));
      ws.geometry.height = int(std::lround(c.height / c.cell));
      ws.geometry.cell_size = c.cell;
      ObstacleDetectorSettings s;
      s.min_obstacle_area = area;
      ObstacleDetector d(ws, s);
      const CameraPose pose = straightDown(c.width / 2, c.height / 2, c.camera_height);
      for (int i = 0; i < 6; ++i)
        ASSERT_TRUE(d.process(render(sceneWith(ws, {}), 1500 + i, pose).view(), pose, {}, kFrame).ok);
      EXPECT_EQ(d.perceivedCells(), std::vector<Cell>())
          << c.width << " x " << c.height << " m, " << c.camera_height << " m up, area " << area << ": "
          << d.perceivedCells().size() << " cells";
      EXPECT_TRUE(d.floor().valid) << d.floor().error;
      EXPECT_LT(std::fabs(d.floor().offset), 0.01) << c.width << " x " << c.height << " m";
    }
}

TEST(ObstacleDetector, AFloorPlaneAtTheEdgeOfItsBandIsRefused)
{
  // The calibrated height 12 cm off: the real floor is outside the +-10 cm fit band, and
  // the best plane in it is noise and edges. Before, such a plane (+9.7 cm, 880 inliers
  // where the floor gives 43 000) was the floor and every cell turned occupied.
  const TeamWorkspace ws = toyTeam();
  CameraPose believed_body = kinectBody();
  believed_body.z += 0.12;
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  const FrameResult r = run(d, sceneWith(ws, {}), 1, 1300, {}, opticalFromBody(believed_body));
  EXPECT_TRUE(r.refitted);
  EXPECT_FALSE(d.floor().valid);
  EXPECT_TRUE(d.floor().error.find("edge of the fit band") != std::string::npos ||
              d.floor().error.find("where the floor in view gives") != std::string::npos ||
              d.floor().error.find("floor samples") != std::string::npos)
      << d.floor().error;
}

TEST(ObstacleDetector, CellsTooFarToResolveAreUnknownNeverFree)
{
  // 5 cm cells seen from 4 m: 1.25 cm columns get about 3 pixels each; a sensor that needs 8
  // a column cannot resolve them, so nothing can be said about any cell.
  const TeamWorkspace ws = squareFloor(1.0, 0.05);
  ObstacleDetectorSettings s;
  s.min_column_points = 8;
  ObstacleDetector d(ws, s);
  const CameraPose pose = straightDown(0.5, 0.5, 4.0);
  afterFrames(d, sceneWith(ws, {}), pose, Cell{ 1, 1 }, 700);
  EXPECT_EQ(d.unresolvedCells().size(), std::size_t(20 * 20));
  for (CellState st : d.states())
    EXPECT_EQ(st, CellState::Unknown);
}

TEST(ObstacleDetector, ResolutionTable)
{
  // The table: cells of 5, 10, 50 cm x cubes of 3, 8, 20 cm at 1..4 m below the camera.
  for (double cell : { 0.05, 0.10, 0.50 })
    for (double size : { 0.03, 0.08, 0.20 })
    {
      std::string line;
      for (double height : { 1.0, 2.0, 3.0, 4.0 })
      {
        const TeamWorkspace ws = squareFloor(cell * 9, cell);
        ObstacleDetector d(ws, ObstacleDetectorSettings());
        const double centre = cell * 4.5;
        const SceneBox cube{ centre - size / 2, centre - size / 2, 0.0, centre + size / 2, centre + size / 2, size };
        const CellState st = afterFrames(d, sceneWith(ws, { cube }), straightDown(centre, centre, height), Cell{ 5, 5 },
                                         300);
        line += std::string(" ") + name(st);
        if (size >= 0.08 && height <= 2.0)
          EXPECT_EQ(st, CellState::Occupied) << cell << " " << size << " " << height;
        if (cell <= 0.10 && height <= 1.5)  // the 3 cm at 1.5 m, in small cells
          EXPECT_EQ(st, CellState::Occupied) << cell << " " << size << " " << height;
        // an object of min_obstacle_height or more is never reported free: occupied, or unknown
        // where the camera cannot see it; in 50 cm cells min_evidence may hide a 3 cm one
        if (size >= ObstacleDetectorSettings().min_obstacle_height && (cell <= 0.10 || size >= 0.08))
          EXPECT_NE(st, CellState::Free) << cell << " " << size << " " << height;
      }
      std::printf("resolution: cell %.2f m, cube %.2f m, at 1 2 3 4 m:%s\n", cell, size, line.c_str());
    }
}

TEST(ObstacleDetector, BadCloudsGiveAnErrorAndKeepTheLastMap)
{
  const TeamWorkspace ws = toyTeam();
  ObstacleDetector d(ws, ObstacleDetectorSettings());
  run(d, sceneWith(ws, { boxInCell(ws, Cell{ 4, 3 }, 0.2, 0.1) }), 3, 1400);
  const std::vector<Cell> map = d.perceivedCells();
  ASSERT_EQ(map.size(), 1u);
  const float nan = std::numeric_limits<float>::quiet_NaN();

  XyzCloud nan_only;
  nan_only.width = 640;
  nan_only.height = 480;
  nan_only.xyz.assign(640 * 480 * 3, nan);
  nan_only.frame_id = kFrame;
  expectRejected(d, nan_only.view(), "NaN-only", "no usable depth", map);

  XyzCloud empty;
  empty.frame_id = kFrame;
  expectRejected(d, empty.view(), "empty", "empty cloud", map);

  XyzCloud flat = render(sceneWith(ws, {}), 1);
  flat.width = 640 * 480;
  flat.height = 1;
  expectRejected(d, flat.view(), "unorganised", "unorganised", map);

  XyzCloud small;
  small.width = 320;
  small.height = 240;
  small.xyz.assign(320 * 240 * 3, 1.0f);
  small.frame_id = kFrame;
  expectRejected(d, small.view(), "wrong size", "320x240", map);

  XyzCloud other = render(sceneWith(ws, {}), 2);
  other.frame_id = "team2/kinect_optical_frame";
  expectRejected(d, other.view(), "wrong camera", "team2/kinect_optical_frame", map);

  const XyzCloud good = render(sceneWith(ws, {}), 3);
  CloudView truncated = good.view();
  truncated.size /= 2;
  expectRejected(d, truncated, "truncated", "truncated", map);

  CloudView no_z = good.view();
  no_z.fields.pop_back();
  expectRejected(d, no_z, "no z", "no field 'z'", map);

  CloudView doubles = good.view();
  doubles.fields[0].datatype = 8;  // FLOAT64
  expectRejected(d, doubles, "float64 x", "datatype 8", map);

  CloudView step = good.view();
  step.point_step = 8;
  step.row_step = 8 * 640;
  expectRejected(d, step, "short point step", "outside the point step", map);

  CloudView wrapping = good.view();  // offset + 4 wraps to 2 in 32 bits: read far past the data
  wrapping.fields[2].offset = 0xFFFFFFFEu;
  expectRejected(d, wrapping, "offset near 2^32", "outside the point step", map);

  CloudView control = other.view();  // a hostile frame name stays on one line
  control.frame_id = "cam\nera";
  expectRejected(d, control, "control characters", "cloud frame 'cam\\x0Aera'", map);

  // the detector still works afterwards
  EXPECT_TRUE(d.process(good.view(), kinectOptical(), {}, kFrame).ok);
}

TEST(ObstacleDetector, XyzrgbCloudsAreReadThroughTheirOffsets)
{
  const TeamWorkspace ws = toyTeam();
  const XyzCloud xyz = render(sceneWith(ws, { boxInCell(ws, Cell{ 1, 1 }, 0.2, 0.1) }), 5);
  // PointXYZRGB's layout: x y z pad rgb pad..., 32 bytes
  std::vector<std::uint8_t> bytes(std::size_t(640) * 480 * 32, 0);
  for (std::size_t i = 0; i < std::size_t(640) * 480; ++i)
    std::memcpy(&bytes[i * 32], &xyz.xyz[i * 3], 12);
  CloudView v;
  v.data = bytes.data();
  v.size = bytes.size();
  v.width = 640;
  v.height = 480;
  v.point_step = 32;
  v.row_step = 32 * 640;
  v.fields = { { "x", 0, 7, 1 }, { "y", 4, 7, 1 }, { "z", 8, 7, 1 }, { "rgb", 16, 7, 1 } };
  v.frame_id = kFrame;
  ObstacleDetectorSettings s;
  s.frames_to_occupy = 1;
  ObstacleDetector d(ws, s);
  const FrameResult r = d.process(v, kinectOptical(), {}, kFrame);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(hits(r), (std::set<std::pair<int, int>>{ { 1, 1 }, { 3, 2 } }));
}

TEST(ObstacleDetector, BadSettingsAreNamed)
{
  ObstacleDetectorSettings s;
  EXPECT_EQ(checkSettings(s), "");
  s.min_height = 0.0;
  EXPECT_NE(checkSettings(s).find("min_height"), std::string::npos);
  s = ObstacleDetectorSettings();
  s.max_height = 0.01;
  EXPECT_NE(checkSettings(s).find("max_height"), std::string::npos);
  s = ObstacleDetectorSettings();
  s.frames_to_free = 0;
  EXPECT_NE(checkSettings(s).find("frames_to_free"), std::string::npos);
  EXPECT_THROW(ObstacleDetector(toyTeam(), s), std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
