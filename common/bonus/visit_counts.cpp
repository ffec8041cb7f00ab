#include "common/bonus/visit_counts.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace irvic::bonus {

EpisodeVisitCounts::EpisodeVisitCounts(int num_envs, int width, int height)
    : width_(width), height_(height), counts_(static_cast<size_t>(num_envs) * width * height, 1) {
  if (num_envs < 1 || width < 1 || height < 1) throw std::invalid_argument("visit counts need a positive size");
}

size_t EpisodeVisitCounts::offset(int env, int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    throw std::out_of_range("cell (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                            std::to_string(width_) + "x" + std::to_string(height_) + " grid");
  }
  return (static_cast<size_t>(env) * height_ + y) * width_ + x;
}

int EpisodeVisitCounts::visit(int env, int x, int y) {
  uint16_t& c = counts_[offset(env, x, y)];
  if (c < UINT16_MAX) ++c;
  return c;
}

void EpisodeVisitCounts::reset(int env) {
  const auto begin = counts_.begin() + static_cast<std::ptrdiff_t>(env) * width_ * height_;
  std::fill(begin, begin + static_cast<std::ptrdiff_t>(width_) * height_, uint16_t{1});
}

}  // namespace irvic::bonus
