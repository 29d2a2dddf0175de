// Unit tests of the exact geometry primitives (no ROS, no OMPL).
#include <cmath>

#include <gtest/gtest.h>

#include "factory_feasibility/geometry.h"

using factory_feasibility::Box;
using factory_feasibility::minDistanceLinearMotion;
using factory_feasibility::pointBoxDistance;
using factory_feasibility::segmentBoxDistance;
using factory_feasibility::trapezoidTime;
using factory_geometry::Point2D;

TEST(Geometry, PointBoxDistance)
{
  const Box box{ 1.0, 0.0, 2.0, 1.0 };
  EXPECT_DOUBLE_EQ(pointBoxDistance({ 1.5, 0.5 }, box), 0.0);
  EXPECT_DOUBLE_EQ(pointBoxDistance({ 0.5, 0.5 }, box), 0.5);
  EXPECT_NEAR(pointBoxDistance({ 0.0, 2.0 }, box), std::sqrt(2.0), 1e-12);
}

TEST(Geometry, SegmentThroughCornerTouchesBox)
{
  // Diagonal from cell (1,1) to (2,2) with cell (2,1) occupied passes exactly over its corner.
  const Box box{ 1.0, 0.0, 2.0, 1.0 };
  EXPECT_DOUBLE_EQ(segmentBoxDistance({ 0.5, 0.5 }, { 1.5, 1.5 }, box), 0.0);
}

TEST(Geometry, SegmentBoxDistanceReachedAtCorner)
{
  // Line y = x + 1 passes the corner (2, 1) of the box at distance 2 / sqrt(2).
  const Box box{ 1.0, 0.0, 2.0, 1.0 };
  EXPECT_NEAR(segmentBoxDistance({ 0.0, 1.0 }, { 2.0, 3.0 }, box), std::sqrt(2.0) / 2.0, 1e-12);
}

TEST(Geometry, SegmentBoxDistanceParallelAndCrossing)
{
  const Box box{ 1.0, 1.0, 2.0, 2.0 };
  EXPECT_NEAR(segmentBoxDistance({ 0.0, 0.7 }, { 3.0, 0.7 }, box), 0.3, 1e-12);             // passes below
  EXPECT_DOUBLE_EQ(segmentBoxDistance({ 0.0, 1.5 }, { 3.0, 1.5 }, box), 0.0);               // crosses
  EXPECT_NEAR(segmentBoxDistance({ 3.0, 3.0 }, { 4.0, 5.0 }, box), std::sqrt(2.0), 1e-12);  // endpoint closest
}

TEST(Geometry, LinearMotionCrossingDiagonalsMeet)
{
  double t = -1.0;
  EXPECT_NEAR(minDistanceLinearMotion({ 0, 0 }, { 1, 1 }, { 1, 0 }, { 0, 1 }, &t), 0.0, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
}

TEST(Geometry, LinearMotionParallelKeepsDistance)
{
  EXPECT_NEAR(minDistanceLinearMotion({ 0, 0 }, { 1, 0 }, { 0, 1 }, { 1, 1 }), 1.0, 1e-12);
}

TEST(Geometry, LinearMotionPassingStationaryRobot)
{
  double t = -1.0;
  EXPECT_NEAR(minDistanceLinearMotion({ 0, 0 }, { 2, 0 }, { 1, 0.4 }, { 1, 0.4 }, &t), 0.4, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  // Closest approach after the step ends: clamp to t = 1.
  EXPECT_NEAR(minDistanceLinearMotion({ 0, 0 }, { 1, 0 }, { 3, 0 }, { 3, 0 }, &t), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(t, 1.0);
}

TEST(Geometry, TrapezoidTime)
{
  // Cruise reached: L / v + v / a.
  EXPECT_NEAR(trapezoidTime(1.0, 0.5, 0.5), 3.0, 1e-12);
  // Triangle (speed limit never reached): 2 sqrt(L / a).
  EXPECT_NEAR(trapezoidTime(0.25, 0.5, 0.5), 2.0 * std::sqrt(0.5), 1e-12);
  // Both branches agree at L = v^2 / a.
  EXPECT_NEAR(trapezoidTime(0.5, 0.5, 0.5), 2.0, 1e-12);
  EXPECT_NEAR(trapezoidTime(0.5 - 1e-9, 0.5, 0.5), 2.0, 1e-6);
  EXPECT_DOUBLE_EQ(trapezoidTime(0.0, 0.5, 0.5), 0.0);
  EXPECT_THROW(trapezoidTime(1.0, 0.0, 0.5), std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
