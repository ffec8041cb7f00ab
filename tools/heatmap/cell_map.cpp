#include "tools/heatmap/cell_map.h"

#include <algorithm>
#include <cmath>

namespace irvic::heatmap {
namespace {

bool is_doorway(const CellMap& map, int x, int y) { return x == map.width / 2 || y == map.width / 2; }

bool valued(const CellMap& map, int x, int y) {
  return x >= 0 && y >= 0 && x < map.width && y < map.height && std::isfinite(map.at({x, y}));
}

// A valued doorway cell among the 4-neighbours of (x, y).
bool next_to_doorway(const CellMap& map, int x, int y) {
  const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int nx = x + dx[k], ny = y + dy[k];
    if (valued(map, nx, ny) && is_doorway(map, nx, ny)) return true;
  }
  return false;
}

}  // namespace

nlohmann::json CellMap::rows() const {
  nlohmann::json j = nlohmann::json::array();
  for (int y = 0; y < height; ++y) {
    nlohmann::json row = nlohmann::json::array();
    for (int x = 0; x < width; ++x) {
      const double v = at({x, y});
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
    }
    j.push_back(row);
  }
  return j;
}

CellMap per_option_mean(const std::vector<CellMap>& sums, const std::vector<CellMap>& visits) {
  CellMap out(sums[0].width, sums[0].height);
  for (size_t c = 0; c < out.values.size(); ++c) {
    double total = 0.0;
    int options = 0;
    for (size_t k = 0; k < sums.size(); ++k) {
      if (visits[k].values[c] > 0) {
        total += sums[k].values[c] / visits[k].values[c];
        ++options;
      }
    }
    out.values[c] = options > 0 ? total / options : NAN;
  }
  return out;
}

void normalize(CellMap& map) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : map.values) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  for (double& x : map.values) {
    if (std::isfinite(x)) x = hi > lo ? (x - lo) / (hi - lo) : 0.0;
  }
}

double doorway_ratio(const CellMap& map) {
  double door_sum = 0.0, all_sum = 0.0;
  int doors = 0, cells = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const double v = map.at({x, y});
      if (!std::isfinite(v)) continue;
      all_sum += v;
      ++cells;
      if (is_doorway(map, x, y)) {
        door_sum += v;
        ++doors;
      }
    }
  }
  return doors > 0 && all_sum > 0 ? (door_sum / doors) / (all_sum / cells) : static_cast<double>(NAN);
}

double doorway_percentile(const CellMap& map) {
  std::vector<double> values, doors;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const double v = map.at({x, y});
      if (!std::isfinite(v)) continue;
      values.push_back(v);
      if (is_doorway(map, x, y)) doors.push_back(v);
    }
  }
  if (doors.empty()) return NAN;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double d : doors) {
    const auto below = std::lower_bound(values.begin(), values.end(), d) - values.begin();
    const auto not_above = std::upper_bound(values.begin(), values.end(), d) - values.begin();
    sum += (static_cast<double>(below) + 0.5 * static_cast<double>(not_above - below - 1)) /
           static_cast<double>(values.size() - 1 > 0 ? values.size() - 1 : 1);
  }
  return sum / static_cast<double>(doors.size());
}

double doorway_auc(const CellMap& map) {
  std::vector<double> doors, inside;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (!valued(map, x, y)) continue;
      if (is_doorway(map, x, y)) {
        doors.push_back(map.at({x, y}));
      } else if (!next_to_doorway(map, x, y)) {
        inside.push_back(map.at({x, y}));
      }
    }
  }
  if (doors.empty() || inside.empty()) return NAN;
  std::sort(inside.begin(), inside.end());
  double wins = 0.0;
  for (const double d : doors) {
    const auto below = std::lower_bound(inside.begin(), inside.end(), d) - inside.begin();
    const auto not_above = std::upper_bound(inside.begin(), inside.end(), d) - inside.begin();
    wins += static_cast<double>(below) + 0.5 * static_cast<double>(not_above - below);
  }
  return wins / (static_cast<double>(doors.size()) * static_cast<double>(inside.size()));
}

}  // namespace irvic::heatmap
