// Unit tests of RunStore (the C++ run store): a private folder per run, atomic writes, a
// missing file is no state, another run's folder is never read, oversized files are refused.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "factory_geometry/run_store.h"

using factory_geometry::RunStore;
using factory_geometry::RunStoreError;

namespace
{
class RunStoreTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char tmpl[] = "/tmp/run_store_test.XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    base = tmpl;
    root = base + "/run_state";
  }
  void TearDown() override { ASSERT_EQ(std::system(("rm -rf '" + base + "'").c_str()), 0); }

  static int mode(const std::string& path)
  {
    struct stat st;
    EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
    return st.st_mode & 0777;
  }
  std::string base, root;
};
}  // namespace

TEST_F(RunStoreTest, SavesPrivatelyAndLoadsBack)
{
  RunStore store(root, "run-1", "/team1/executor");
  EXPECT_EQ(store.path(), root + "/run-1/team1_executor.yaml");
  std::string text;
  EXPECT_FALSE(store.load(text)) << "a fresh run has no state";
  store.save("step: 3\n");
  ASSERT_TRUE(store.load(text));
  EXPECT_EQ(text, "step: 3\n");
  store.save("step: 4\n");  // replaced, not appended
  ASSERT_TRUE(store.load(text));
  EXPECT_EQ(text, "step: 4\n");
  EXPECT_EQ(mode(store.folder()), 0700);
  EXPECT_EQ(mode(store.path()), 0600);
  store.clear();
  EXPECT_FALSE(store.load(text));
}

TEST_F(RunStoreTest, AnotherRunNeverSeesTheState)
{
  RunStore(root, "run-1", "/team1/executor").save("step: 3\n");
  RunStore later(root, "run-2", "/team1/executor");
  std::string text;
  EXPECT_FALSE(later.load(text));
  EXPECT_NE(later.folder(), RunStore(root, "run-1", "/team1/executor").folder());
}

TEST_F(RunStoreTest, NamesAreMadeSafe)
{
  RunStore store(root, "../../etc", "/team1/obstacle detector");
  EXPECT_EQ(store.folder(), root + "/.._.._etc");
  EXPECT_EQ(store.path(), root + "/.._.._etc/team1_obstacle_detector.yaml");
}

TEST_F(RunStoreTest, RefusesWithoutARunId)
{
  try
  {
    RunStore store(root, "", "/team1/executor");
    FAIL() << "no error";
  }
  catch (const RunStoreError& e)
  {
    EXPECT_NE(std::string(e.what()).find("/run_id"), std::string::npos) << e.what();
  }
}

TEST_F(RunStoreTest, AnOversizedFileIsNotRead)
{
  RunStore store(root, "run-1", "/team1/executor");
  {
    std::ofstream big(store.path());
    big << std::string(RunStore::kMaxBytes + 1, 'x');
  }
  std::string text;
  try
  {
    store.load(text);
    FAIL() << "no error";
  }
  catch (const RunStoreError& e)
  {
    EXPECT_NE(std::string(e.what()).find("larger than"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(store.path()), std::string::npos) << e.what();
  }
}

TEST_F(RunStoreTest, AFailedWriteThrowsNamingTheFileAndLeavesNoTempFile)
{
  RunStore store(root, "run-1", "/team1/executor");
  // a folder where the file belongs: the rename fails, also for root
  ASSERT_EQ(::mkdir(store.path().c_str(), 0700), 0);
  ASSERT_EQ(::mkdir((store.path() + "/x").c_str(), 0700), 0);
  try
  {
    store.save("step: 2\n");
    FAIL() << "no error";
  }
  catch (const RunStoreError& e)
  {
    EXPECT_NE(std::string(e.what()).find(store.path() + ": cannot write the node's state"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(std::system(("ls -A '" + store.folder() + "' | grep -q '^.state-' && exit 1 || exit 0").c_str()), 0)
      << "a temp file was left behind";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
