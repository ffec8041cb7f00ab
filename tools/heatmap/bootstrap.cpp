#include "tools/heatmap/bootstrap.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/env/random.h"

namespace irvic::heatmap {

EpisodeBlocks::EpisodeBlocks(int options, int width, int height, int episodes_per_block)
    : options_(options), width_(width), height_(height), episodes_per_block_(episodes_per_block) {
  if (options <= 0 || width <= 0 || height <= 0 || episodes_per_block <= 0) {
    throw std::invalid_argument("EpisodeBlocks: options, map size and episodes per block must be positive");
  }
}

void EpisodeBlocks::start_block() {
  const size_t per_block = static_cast<size_t>(options_) * width_ * height_;
  information_.resize(information_.size() + per_block, 0.0f);
  visits_.resize(visits_.size() + per_block, 0.0f);
  ++blocks_;
}

void EpisodeBlocks::add(int option, env::Vec2 cell, double information) {
  if (blocks_ == 0) throw std::logic_error("EpisodeBlocks::add before start_block");
  const size_t cells = static_cast<size_t>(width_) * height_;
  const size_t at = (static_cast<size_t>(blocks_ - 1) * options_ + option) * cells +
                    static_cast<size_t>(cell.y) * width_ + cell.x;
  information_[at] += static_cast<float>(information);
  visits_[at] += 1.0f;
}

namespace {

// per_option_mean of `options` maps of `cells` cells, from one row of
// information sums and one of visits ([option][cell] each).
CellMap mean_map(int options, int width, int height, const float* information, const float* visits) {
  const size_t cells = static_cast<size_t>(width) * height;
  std::vector<CellMap> info(options, CellMap(width, height)), seen(options, CellMap(width, height));
  for (int k = 0; k < options; ++k) {
    for (size_t c = 0; c < cells; ++c) {
      info[k].values[c] = information[k * cells + c];
      seen[k].values[c] = visits[k * cells + c];
    }
  }
  return per_option_mean(info, seen);
}

}  // namespace

CellMap EpisodeBlocks::map(const std::vector<double>& weights) const {
  if (static_cast<int>(weights.size()) != blocks_) throw std::invalid_argument("EpisodeBlocks::map: one weight a block");
  const size_t per_block = static_cast<size_t>(options_) * width_ * height_;
  std::vector<float> info(per_block, 0.0f), visits(per_block, 0.0f);
  for (int b = 0; b < blocks_; ++b) {
    for (size_t i = 0; i < per_block; ++i) {
      info[i] += static_cast<float>(weights[b]) * information_[b * per_block + i];
      visits[i] += static_cast<float>(weights[b]) * visits_[b * per_block + i];
    }
  }
  return mean_map(options_, width_, height_, info.data(), visits.data());
}

EpisodeBlocks::Interval EpisodeBlocks::interval(const std::function<double(const CellMap&)>& statistic, int resamples,
                                                uint64_t seed) const {
  if (blocks_ < 2) throw std::invalid_argument("a bootstrap interval needs at least 2 blocks of episodes");
  const int64_t per_block = static_cast<int64_t>(options_) * width_ * height_;
  // Both sums of every block as one row: a batch of resamples is one product.
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor sums(blocks_, 2 * per_block);
  for (int b = 0; b < blocks_; ++b) {
    std::copy_n(information_.data() + b * per_block, per_block, sums.row(b).data());
    std::copy_n(visits_.data() + b * per_block, per_block, sums.row(b).data() + per_block);
  }
  env::Rng rng(seed);
  std::vector<double> stats;
  constexpr int kBatch = 64;
  for (int first = 0; first < resamples; first += kBatch) {
    const int n = std::min(kBatch, resamples - first);
    RowMajor counts = RowMajor::Zero(n, blocks_);
    for (int r = 0; r < n; ++r) {
      for (int i = 0; i < blocks_; ++i) counts(r, rng.below(static_cast<uint32_t>(blocks_))) += 1.0f;
    }
    const RowMajor resampled = counts * sums;  // [n, 2 * per_block]
    for (int r = 0; r < n; ++r) {
      const float* row = resampled.row(r).data();
      const double s = statistic(mean_map(options_, width_, height_, row, row + per_block));
      if (std::isfinite(s)) stats.push_back(s);
    }
  }
  if (stats.empty()) return {NAN, NAN};
  std::sort(stats.begin(), stats.end());
  // Linear interpolation between order statistics.
  auto quantile = [&](double p) {
    const double at = p * static_cast<double>(stats.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(at));
    const size_t hi = std::min(lo + 1, stats.size() - 1);
    return stats[lo] + (at - static_cast<double>(lo)) * (stats[hi] - stats[lo]);
  };
  return {quantile(0.025), quantile(0.975)};
}

}  // namespace irvic::heatmap
