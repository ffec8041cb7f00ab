#pragma once
// Checks one MiniGrid conformance fixture file (shared/fixtures/minigrid/FORMAT.md)
// against our env core: generator replay from the recorded draws, then the
// recorded actions replayed step by step.
#include <string>

namespace irvic::tools {

struct FixtureReport {
  std::string path;
  bool passed = false;
  int episodes = 0;
  int steps = 0;
  int generator_replays = 0;
  int generator_unrecorded = 0;  // episodes whose draws were not stored (over 60 000)
  std::string failure;           // where and what, when !passed
};

// Never throws: a malformed file is a failed report naming the field.
FixtureReport check_fixture_file(const std::string& path);

}  // namespace irvic::tools
