// The integration tests' child-process handle: what it leaves behind.
#include "tests/integration/process.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using irvic::testing::descendants;
using irvic::testing::Process;

namespace {
// A zombie still answers kill(0): read its state instead.
bool alive(pid_t pid) {
  char state = 0;
  pid_t ppid = 0;
  return irvic::testing::read_proc_stat(pid, &state, &ppid) && state != 'Z';
}
}  // namespace

TEST(ProcessTest, DroppingAHandleKillsTheProcessAndEverythingItStarted) {
  const std::string log = ::testing::TempDir() + "/irvic_process_test.log";
  std::vector<pid_t> started;
  pid_t shell = -1;
  {
    // A shell with a child that has a child of its own, as launch.sh starts actors.
    Process p({"/bin/sh", "-c", "sh -c 'sleep 300 & wait' & sleep 300 & wait"}, log);
    shell = p.pid();
    for (int i = 0; i < 100 && started.size() < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      started = descendants(shell);
    }
    ASSERT_EQ(started.size(), 3u) << "two sleeps and the inner shell";
  }
  EXPECT_FALSE(alive(shell));
  for (int i = 0; i < 100; ++i) {
    bool any = false;
    for (const pid_t d : started) any = any || alive(d);
    if (!any) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const pid_t d : started) EXPECT_FALSE(alive(d)) << "descendant " << d << " outlived the handle";
}
