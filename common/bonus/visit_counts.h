#pragma once
// Per-episode visit counts c(s) of the count-based bonus term 1 / sqrt(c(s)):
// every cell starts at 1 when an episode starts, and the cell the agent is in
// after each step gets +1 (turning in place counts; direction is ignored).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace irvic::bonus {

class EpisodeVisitCounts {
 public:
  EpisodeVisitCounts(int num_envs, int width, int height);
  // Env i is in cell (x, y) after a step: counts it and returns its count.
  int visit(int env, int x, int y);
  // Env i starts a new episode.
  void reset(int env);
  int count(int env, int x, int y) const { return counts_[offset(env, x, y)]; }

 private:
  size_t offset(int env, int x, int y) const;
  int width_, height_;
  std::vector<uint16_t> counts_;  // [env][y][x]
};

}  // namespace irvic::bonus
