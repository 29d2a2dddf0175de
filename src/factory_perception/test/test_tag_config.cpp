// The tag list, a team's share and the calibration tags: good files parse, bad ones name the
// file, the YAML path and the rule.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "factory_perception/tag_config.h"
#include "factory_perception/team_workspace.h"

using namespace factory_perception;

namespace
{
std::string error(const std::string& yaml)
{
  try
  {
    parseTagList(yaml, "tags.yaml");
  }
  catch (const TagError& e)
  {
    return e.what();
  }
  return "";
}

const char* kShare = R"(factory: {name: toy_factory, max_makespan: 28}
robot_types:
  wet_worker: {exchangeable: true, can: [paint_black, paint_color, stamp]}
  charger: {exchangeable: false, can: [charge]}
teams:
- name: team2
  stages: [paint_black, paint_color, stamp]
  workspace: {size: [5, 3], pit_stop: [1, 1], obstacles: [[4, 2]], cell_size: 0.5, origin: [4.0, 0.0, 0.0]}
  toys: [{id: s1, slot: 2}]
  robots:
  - {name: w2, type: wet_worker, start: [1, 2], tool: none, battery: 12, hardware: youbot, tag: 3}
  - {name: c2, type: charger, start: [5, 1], hardware: nxt, tag: 6}
)";
}  // namespace

TEST(TagList, ParsesTheApriltagRosStyle)
{
  const TagList l = parseTagList("standalone_tags:\n"
                                 "  - {id: 0, size: 0.12, name: w1, offset: [0.05, 0.0, 0.12, 1.5708]}\n"
                                 "  - {id: 7, size: 0.08, offset: [0, 0, 0.1, 0]}\n",
                                 "tags.yaml");
  ASSERT_EQ(l.tags.size(), 2u);
  ASSERT_NE(l.find(0), nullptr);
  EXPECT_EQ(l.find(0)->name, "w1");
  EXPECT_DOUBLE_EQ(l.find(0)->x, 0.05);
  EXPECT_DOUBLE_EQ(l.find(0)->yaw, 1.5708);
  EXPECT_DOUBLE_EQ(l.find(7)->size, 0.08);
  EXPECT_EQ(l.find(3), nullptr);
}

TEST(TagList, BadEntriesAreNamed)
{
  EXPECT_EQ(error("tags: []"),
            "tags.yaml: needs `standalone_tags:`, a list of {id, size, name, offset: [x, y, z, yaw]}");
  EXPECT_NE(error("standalone_tags:\n  - {id: 0, offset: [0, 0, 0.1, 0]}")
                .find("standalone_tags[0].size: expected a number, found nothing"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags:\n  - {id: 0, size: -1, offset: [0, 0, 0.1, 0]}").find("0 < size < 2"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags:\n  - {id: 0, size: 0.1, offset: [0, 0.1, 0]}")
                .find("standalone_tags[0].offset: expected [x, y, z, yaw]"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags:\n  - {id: 0, size: 0.1, offset: [0, 0, 0.1, 0]}\n"
                  "  - {id: 0, size: 0.1, offset: [0, 0, 0.1, 0]}")
                .find("standalone_tags[1].id: tag 0 is listed twice"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags:\n  - {id: 1.5, size: 0.1, offset: [0, 0, 0.1, 0]}").find("whole number"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags:\n  - {id: 1, size: 0.1, offset: [0, 0, 0.1, 0], colour: red}")
                .find("standalone_tags[0].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error("standalone_tags: [\n").find("not valid YAML"), std::string::npos);
  EXPECT_THROW(loadTagList("/nonexistent/tags.yaml"), TagError);
}

TEST(TeamWorkspace, ReadsWhatLocalisationNeeds)
{
  const TeamWorkspace s = parseTeamWorkspace(kShare, "share", "");
  EXPECT_EQ(s.team, "team2");
  EXPECT_EQ(s.pit_stop.x, 1);
  EXPECT_EQ(s.geometry.width, 5);
  EXPECT_DOUBLE_EQ(s.geometry.origin_x, 4.0);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].x, 4);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].tag, 3);
  EXPECT_EQ(s.robots[0].battery, 12);
  EXPECT_EQ(s.robots[1].battery, -1);
  EXPECT_EQ(s.robots[1].tool, "none");
  EXPECT_EQ(s.toys[0].slot, 2);
  EXPECT_EQ(s.stages.size(), 3u);
  try
  {
    parseTeamWorkspace(kShare, "toy.yaml", "team9");
    FAIL();
  }
  catch (const WorkspaceError& e)
  {
    EXPECT_STREQ(e.what(), "toy.yaml: teams: no team 'team9'; the teams are: team2");
  }
}

// A node that deletes its ~scenario_yaml once read keeps it for its restart (launch respawn sets
// no parameter again): the restarted process gets it back from the run store of this run only.
TEST(TeamWorkspace, TheShareIsKeptForARestartInThisRunOnly)
{
  char tmpl[] = "/tmp/keep_share_test.XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string root = std::string(tmpl) + "/run_state";
  const factory_geometry::RunStore first(root, "run-1", "/team1/obstacle_detector");
  const std::string given = kShare;
  const KeptShare kept = keepShare(&given, &first, "~scenario_yaml");
  EXPECT_EQ(kept.text, kShare);
  EXPECT_FALSE(kept.from_store);
  EXPECT_TRUE(kept.warning.empty()) << kept.warning;
  // the restarted process: no parameter, the same run
  const factory_geometry::RunStore again(root, "run-1", "/team1/obstacle_detector");
  const KeptShare back = keepShare(nullptr, &again, "~scenario_yaml");
  EXPECT_TRUE(back.from_store);
  EXPECT_EQ(parseTeamWorkspace(back.text, "share", "").team, parseTeamWorkspace(kShare, "share", "").team);
  // a later run never gets it
  const factory_geometry::RunStore later(root, "run-2", "/team1/obstacle_detector");
  try
  {
    keepShare(nullptr, &later, "/team1/obstacle_detector/scenario_yaml");
    FAIL() << "a share of another run was used";
  }
  catch (const WorkspaceError& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("/team1/obstacle_detector/scenario_yaml is not set and no share is kept in"), std::string::npos)
        << what;
    EXPECT_NE(what.find("run-2"), std::string::npos) << what;
  }
  EXPECT_EQ(std::system(("rm -rf '" + std::string(tmpl) + "'").c_str()), 0);
}

TEST(CalibrationTags, CellsAndPositionsInTheWorkspaceFrame)
{
  char path[] = "/tmp/test_tag_config_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    std::ofstream f(path);
    f << "calibration_tags:\n  - {id: 1, size: 0.16, cell: [2, 1]}\n"
         "  - {id: 2, size: 0.16, position: [1.0, 0.5], yaw: 0.5}\n";
  }
  factory_geometry::WorkspaceGeometry ws;
  ws.cell_size = 0.5;
  ws.origin_x = 4.0;
  ws.origin_yaw = M_PI / 2;
  ws.width = 5;
  ws.height = 3;
  const auto tags = loadCalibrationTags(path, ws);
  ASSERT_EQ(tags.size(), 2u);
  // Cell (2, 1) centre is (0.75, 0.25) in the workspace, turned a quarter and moved to x = 4.
  EXPECT_NEAR(tags[0].tag_in_map.translation()[0], 4.0 - 0.25, 1e-9);
  EXPECT_NEAR(tags[0].tag_in_map.translation()[1], 0.75, 1e-9);
  EXPECT_NEAR(planarYaw(tags[1].tag_in_map), M_PI / 2 + 0.5, 1e-9);
  {
    std::ofstream f(path);
    f << "calibration_tags:\n  - {id: 1, size: 0.16, cell: [2, 1], position: [0, 0]}\n";
  }
  try
  {
    loadCalibrationTags(path, ws);
    FAIL();
  }
  catch (const TagError& e)
  {
    EXPECT_NE(std::string(e.what()).find("calibration_tags[0]: give cell or position, not both"), std::string::npos);
  }
  std::remove(path);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
