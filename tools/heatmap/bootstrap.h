#pragma once
// Bootstrap intervals for the heatmap tool's statistics: resample the
// episodes that built a map, rebuild the map, recompute the statistic. No torch.
#include <cstdint>
#include <functional>
#include <vector>

#include "tools/heatmap/cell_map.h"

namespace irvic::heatmap {

// Per option, the information and visit sums per cell of each block of
// episodes. Episodes are drawn i.i.d., so blocks of them are i.i.d. too and
// resampling blocks resamples episodes, in groups of episodes_per_block;
// that keeps a resample one matrix product for the 262,144 episodes of a map.
class EpisodeBlocks {
 public:
  EpisodeBlocks(int options, int width, int height, int episodes_per_block);
  int episodes_per_block() const { return episodes_per_block_; }
  int blocks() const { return blocks_; }
  void start_block();  // the following add()s go to a new block
  void add(int option, env::Vec2 cell, double information);

  // The per-option mean map (per_option_mean) of the blocks weighted by `weights` (one per block).
  CellMap map(const std::vector<double>& weights) const;
  // The 2.5% and 97.5% quantiles of `statistic` of the map over `resamples`
  // draws of blocks() blocks with replacement (NaNs of the statistic left out).
  struct Interval {
    double low, high;
  };
  Interval interval(const std::function<double(const CellMap&)>& statistic, int resamples, uint64_t seed) const;

 private:
  int options_, width_, height_, episodes_per_block_;
  int blocks_ = 0;
  // [block][option][cell]: information sums, then visits
  std::vector<float> information_, visits_;
};

}  // namespace irvic::heatmap
