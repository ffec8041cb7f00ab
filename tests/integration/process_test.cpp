// The integration tests' child-process handle: what it leaves behind.
#include "tests/integration/process.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using irvic::testing::descendants;
using irvic::testing::Process;

namespace {
bool alive(pid_t pid) {
  // A zombie still answers kill(0): read its state instead.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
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
