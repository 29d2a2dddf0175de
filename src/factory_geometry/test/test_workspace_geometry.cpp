#include <cmath>

#include <gtest/gtest.h>

#include "factory_geometry/workspace_geometry.h"

using namespace factory_geometry;

namespace
{
WorkspaceGeometry rotated()
{
  WorkspaceGeometry ws;
  ws.cell_size = 0.5;
  ws.origin_x = 3.0;
  ws.origin_y = -1.0;
  ws.origin_yaw = M_PI / 2;
  ws.width = 5;
  ws.height = 3;
  return ws;
}

Cell cell(int x, int y)
{
  Cell c;
  c.x = x;
  c.y = y;
  return c;
}
}  // namespace

TEST(WorkspaceGeometry, CellCentreFollowsTheOrigin)
{
  // Cell (1,1) is 0.25 m along both workspace axes; with yaw 90° the workspace x axis is map y.
  const Pose2D p = rotated().cellCentre(cell(1, 1));
  EXPECT_NEAR(p.x, 3.0 - 0.25, 1e-12);
  EXPECT_NEAR(p.y, -1.0 + 0.25, 1e-12);
  EXPECT_NEAR(p.yaw, M_PI / 2, 1e-12);
  const Pose2D q = rotated().cellCentre(cell(4, 2));
  EXPECT_NEAR(q.x, 3.0 - 0.75, 1e-12);
  EXPECT_NEAR(q.y, -1.0 + 1.75, 1e-12);
}

TEST(WorkspaceGeometry, CellAtInvertsCellCentre)
{
  const WorkspaceGeometry ws = rotated();
  for (int x = 1; x <= ws.width; ++x)
    for (int y = 1; y <= ws.height; ++y)
    {
      const Pose2D p = ws.cellCentre(cell(x, y));
      EXPECT_EQ(ws.cellAt(p.x, p.y), cell(x, y));
    }
}

// The drivers' cell centres (move goals) before they used this library.
TEST(WorkspaceGeometry, CellCentreOnTheIdentityAndARotatedOrigin)
{
  WorkspaceGeometry ws;
  ws.cell_size = 0.5;
  Pose2D c = ws.cellCentre(cell(1, 1));
  EXPECT_DOUBLE_EQ(c.x, 0.25);
  EXPECT_DOUBLE_EQ(c.y, 0.25);
  c = ws.cellCentre(cell(5, 3));
  EXPECT_DOUBLE_EQ(c.x, 2.25);
  EXPECT_DOUBLE_EQ(c.y, 1.25);
  ws.origin_x = 4.0;
  ws.origin_y = 1.0;
  ws.origin_yaw = M_PI / 2;
  c = ws.cellCentre(cell(2, 1));  // local (0.75, 0.25) rotated by 90 deg
  EXPECT_NEAR(c.x, 4.0 - 0.25, 1e-12);
  EXPECT_NEAR(c.y, 1.0 + 0.75, 1e-12);
  EXPECT_EQ(ws.cellAt(c.x, c.y), cell(2, 1));
}

TEST(WorkspaceGeometry, CellBoundsAreHalfOpen)
{
  WorkspaceGeometry ws;  // identity origin, 0.5 m cells
  EXPECT_EQ(ws.cellAtLocal(0.0, 0.0), cell(1, 1));
  EXPECT_EQ(ws.cellAtLocal(0.5, 0.4999), cell(2, 1));
  EXPECT_EQ(ws.cellAtLocal(-0.01, 1.0), cell(0, 3));
}

TEST(WorkspaceGeometry, ContainsChecksTheGridOnlyWhenItsSizeIsKnown)
{
  const WorkspaceGeometry ws = rotated();
  EXPECT_TRUE(ws.contains(cell(5, 3)));
  EXPECT_FALSE(ws.contains(cell(6, 3)));
  EXPECT_FALSE(ws.contains(cell(0, 1)));
  WorkspaceGeometry unknown;
  EXPECT_TRUE(unknown.contains(cell(100, -4)));
}

TEST(WorkspaceGeometry, LocalAndMapRoundTrip)
{
  const WorkspaceGeometry ws = rotated();
  Point2D l;
  l.x = 1.3;
  l.y = -0.7;
  const Point2D back = ws.toLocal(ws.toMap(l));
  EXPECT_NEAR(back.x, l.x, 1e-12);
  EXPECT_NEAR(back.y, l.y, 1e-12);
}

TEST(Pose2D, ComposeWithInverseIsIdentity)
{
  Pose2D a;
  a.x = 1.0;
  a.y = 2.0;
  a.yaw = 2.5;
  const Pose2D id = compose(a, inverse(a));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.yaw, 0.0, 1e-12);
}

TEST(Pose2D, ComposeWithInverseIsIdentityForAnyPose)
{
  const Pose2D a{ 1.0, -2.0, 0.7 };
  const Pose2D i = compose(a, inverse(a));
  EXPECT_NEAR(i.x, 0.0, 1e-12);
  EXPECT_NEAR(i.y, 0.0, 1e-12);
  EXPECT_NEAR(i.yaw, 0.0, 1e-12);
}

TEST(Pose2D, NormalizeAngleWrapsIntoHalfOpenRange)
{
  EXPECT_NEAR(normalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(normalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-0.5), -0.5, 1e-12);
}

TEST(Cell, FormatsAsInPlans)
{
  EXPECT_EQ(formatCell(cell(3, 2)), "(3,2)");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
