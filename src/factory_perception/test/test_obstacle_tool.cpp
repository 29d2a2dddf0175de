// detect_obstacles on PCD files written by PCL's own writers: ascii, binary and
// binary_compressed; XYZ, XYZRGB and XYZRGBA; NaN holes; a camera pose a few cm off.
#include "obstacle_scene.h"

#include <factory_perception/detect_obstacles_tool.h>
#include <factory_perception/pcd_cloud.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace factory_perception;
using namespace factory_perception::test;

namespace
{
class DetectObstaclesTool : public testing::Test
{
protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/detect_obstacles_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    scenario_ = dir_ + "/scenario.yaml";
    std::ofstream(scenario_) << "factory: {name: t, max_makespan: 10}\n"
                                "robot_types: {w: {exchangeable: true, can: [cut]}}\n"
                                "teams:\n"
                                "- name: team1\n"
                                "  stages: [cut]\n"
                                "  workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[3, 2]], cell_size: 0.5,"
                                " origin: [0.0, 0.0, 0.0]}\n"
                                "  robots: [{name: w1, type: w, start: [1, 2]}]\n";
    const TeamWorkspace ws = toyTeam();
    scene_ = render(sceneWith(ws, { boxInCell(ws, Cell{ 2, 3 }, 0.15, 0.03), boxInCell(ws, Cell{ 4, 1 }, 0.2, 0.1) }),
                    7);
    // a real recording's holes: a band of NaN rows and a NaN block
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::uint32_t v = 0; v < 480; ++v)
      for (std::uint32_t u = 0; u < 640; ++u)
        if (u < 8 || (v > 200 && v < 230 && u > 300 && u < 360))
          for (int i = 0; i < 3; ++i)
            scene_.xyz[(v * 640 + u) * 3 + i] = nan;
  }

  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  template <typename Point>
  std::string write(const std::string& name, int mode)
  {
    pcl::PointCloud<Point> cloud(640, 480);
    for (std::size_t i = 0; i < cloud.size(); ++i)
    {
      cloud[i].x = scene_.xyz[i * 3];
      cloud[i].y = scene_.xyz[i * 3 + 1];
      cloud[i].z = scene_.xyz[i * 3 + 2];
    }
    cloud.is_dense = false;
    const std::string path = dir_ + "/" + name + ".pcd";
    pcl::PCDWriter writer;
    int status = -1;
    if (mode == 0)
      status = writer.writeASCII(path, cloud);
    else if (mode == 1)
      status = writer.writeBinary(path, cloud);
    else
      status = writer.writeBinaryCompressed(path, cloud);
    EXPECT_EQ(status, 0) << path;
    return path;
  }

  int run(std::vector<std::string> args, std::string* out, std::string* err)
  {
    std::ostringstream o, e;
    const int code = runDetectObstacles(args, o, e);
    *out = o.str();
    *err = e.str();
    return code;
  }

  std::vector<std::string> args(const std::string& cloud, const CameraPose& pose)
  {
    std::vector<std::string> a = { cloud, "--workspace", scenario_, "team1", "--camera-pose" };
    for (double v : { pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw })
      a.push_back(std::to_string(v));
    return a;
  }

  std::string dir_, scenario_;
  XyzCloud scene_;
};

const char* kExpected = "2 3\n3 2\n4 1\n";
}  // namespace

TEST_F(DetectObstaclesTool, EveryPcdFormatAndPointType)
{
  const char* modes[3] = { "ascii", "binary", "binary_compressed" };
  for (int mode = 0; mode < 3; ++mode)
  {
    const std::vector<std::string> files = { write<pcl::PointXYZ>(std::string("xyz_") + modes[mode], mode),
                                             write<pcl::PointXYZRGB>(std::string("xyzrgb_") + modes[mode], mode),
                                             write<pcl::PointXYZRGBA>(std::string("xyzrgba_") + modes[mode], mode) };
    for (const std::string& file : files)
    {
      std::string out, err;
      EXPECT_EQ(run(args(file, kinectOptical()), &out, &err), 0) << file << ": " << err;
      EXPECT_EQ(out, kExpected) << file << ": " << err;
      EXPECT_NE(err.find("floor fit: tilt"), std::string::npos) << err;
    }
  }
}

TEST_F(DetectObstaclesTool, APoseAFewCentimetresOffIsCorrectedByTheFloorFit)
{
  const std::string file = write<pcl::PointXYZRGB>("off", 2);
  CameraPose body = kinectBody();
  body.z -= 0.035;
  body.pitch += 0.012;
  std::string out, err;
  ASSERT_EQ(run(args(file, opticalFromBody(body)), &out, &err), 0) << err;
  EXPECT_EQ(out, kExpected) << err;
  EXPECT_NE(err.find("offset -"), std::string::npos) << "the summary should show the floor's offset: " << err;
  // without the fit, the error shows
  std::vector<std::string> a = args(file, opticalFromBody(body));
  a.push_back("--no-floor-fit");
  ASSERT_EQ(run(a, &out, &err), 0) << err;
  EXPECT_NE(out, kExpected);
}

TEST_F(DetectObstaclesTool, BadInputIsOneLineAndExitTwo)
{
  const std::string good = write<pcl::PointXYZ>("good", 1);
  const std::string garbage = dir_ + "/garbage.pcd";
  std::ofstream(garbage) << "this is not a point cloud\n";
  struct Case
  {
    std::vector<std::string> args;
    const char* expect;
  };
  std::vector<std::string> bad_team = args(good, kinectOptical());
  bad_team[3] = "team7";
  std::vector<std::string> bad_pose = args(good, kinectOptical());
  bad_pose[7] = "high";
  std::vector<std::string> far_pose = args(good, CameraPose{ 50, 50, 2, 0, 0, 0 });
  std::vector<std::string> bad_height = args(good, kinectOptical());
  bad_height.insert(bad_height.end(), { "--min-height", "0.5", "--max-height", "0.2" });
  const std::vector<Case> cases = {
    { args(dir_ + "/missing.pcd", kinectOptical()), "missing.pcd: cannot read" },
    { args(garbage, kinectOptical()), "garbage.pcd: not a readable PCD file" },
    { bad_team, "no team 'team7'; the teams are: team1" },
    { { good, "--workspace", dir_ + "/none.yaml", "team1", "--camera-pose", "0", "0", "0", "0", "0", "0" },
      "none.yaml: cannot read" },
    { bad_pose, "--camera-pose Z: 'high' is not a number" },
    { { good, "--workspace", scenario_, "team1" }, "--camera-pose X Y Z ROLL PITCH YAW is required" },
    { { good, "--workspace", scenario_, "team1", "--camera-pose", "1", "2" }, "--camera-pose needs 6 numbers" },
    { far_pose, "lies in team team1's workspace" },
    { bad_height, "max_height" },
    { { good, "--frobnicate" }, "unknown option '--frobnicate'" },
  };
  for (const Case& c : cases)
  {
    std::string out, err;
    EXPECT_EQ(run(c.args, &out, &err), 2) << c.expect;
    EXPECT_EQ(out, "");
    EXPECT_NE(err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

namespace
{
// Peak resident memory of this process so far [kB].
long peakRssKb()
{
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

std::string pcdHeader(const std::string& points, const std::string& width, const std::string& data)
{
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + width +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data + "\n";
}
}  // namespace

TEST_F(DetectObstaclesTool, DeclaredSizesTheFileCannotHoldAreRefusedBeforeAllocating)
{
  // Before the header was checked against the file's size, each of these took 2..12 GB.
  const std::string n = "1000000000";
  const std::string lzf_sizes("\x14\x00\x00\x00\x00\x5e\xd0\xb2", 8);  // 20 B -> 3e9 B
  struct Case
  {
    std::string name, bytes, expect;
  };
  const std::vector<Case> cases = {
    { "ascii", pcdHeader(n, n, "ascii") + "0 0 0\n", "hold at most 3 values" },
    { "binary", pcdHeader("2000000000", "2000000000", "binary") + std::string(12000, '\0'),
      "24000000000 bytes of binary data, but the file holds 12000" },
    { "compressed", pcdHeader("250000000", "250000000", "binary_compressed") + lzf_sizes + std::string(20, '\0'),
      "20 bytes of LZF data unpack to at most 1760" },
    { "compressed_short", pcdHeader("4", "4", "binary_compressed") + std::string("\xff\x00\x00\x00\x30\x00\x00\x00", 8),
      "its compressed data declares 255 bytes, but the file holds 0" },
    { "mismatch", pcdHeader("7", "8", "ascii"), "POINTS must be WIDTH x HEIGHT" },
    { "overflow", pcdHeader("18446744073709551615", "18446744073709551615", "binary"), "not a whole number" },
    { "control", pcdHeader("4", "4", "bin\x1b[31mary"), "DATA line is 'DATA bin\\x1B[31mary'" },
  };
  for (const Case& c : cases)
  {
    const std::string path = dir_ + "/" + c.name + ".pcd";
    std::ofstream(path, std::ios::binary) << c.bytes;
    std::string out, err;
    EXPECT_EQ(run(args(path, kinectOptical()), &out, &err), 2) << c.name;
    EXPECT_NE(err.find(c.name + ".pcd: not a readable PCD file: "), std::string::npos) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  EXPECT_LT(peakRssKb(), 200 * 1024);
}

TEST_F(DetectObstaclesTool, WrittenCloudsReadBackTheSame)
{
  const std::string path = dir_ + "/written.pcd";
  std::string error;
  ASSERT_TRUE(writePcd(path, scene_.view(), &error)) << error;
  OwnedCloud back;
  ASSERT_TRUE(readPcd(path, &back, &error)) << error;
  const CloudView v = back.view();
  EXPECT_EQ(v.width, 640u);
  EXPECT_EQ(v.height, 480u);
  ASSERT_EQ(v.size, scene_.xyz.size() * sizeof(float));
  const float* f = reinterpret_cast<const float*>(v.data);
  for (std::size_t i = 0; i < scene_.xyz.size(); i += 997)
    ASSERT_TRUE((std::isnan(f[i]) && std::isnan(scene_.xyz[i])) || f[i] == scene_.xyz[i]) << i;
  std::string out, err;
  EXPECT_EQ(run(args(path, kinectOptical()), &out, &err), 0) << err;
  EXPECT_EQ(out, kExpected);
  EXPECT_FALSE(writePcd("/nonexistent/dir/x.pcd", scene_.view(), &error));
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
