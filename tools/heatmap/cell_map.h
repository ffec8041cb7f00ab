#pragma once
// A value per grid cell (NaN: no value), the averages the heatmap tool takes
// over options, and its FourRooms doorway statistics. No torch.
#include <nlohmann/json.hpp>

#include <vector>

#include "common/env/geometry.h"

namespace irvic::heatmap {

struct CellMap {
  int width, height;
  std::vector<double> values;
  CellMap(int w, int h, double fill = 0.0) : width(w), height(h), values(static_cast<size_t>(w) * h, fill) {}
  double& at(env::Vec2 p) { return values[static_cast<size_t>(p.y) * width + p.x]; }
  double at(env::Vec2 p) const { return values[static_cast<size_t>(p.y) * width + p.x]; }
  // Rows of values, null where a cell has none.
  nlohmann::json rows() const;
};

// Mean over options of (sum / visits) per cell, over the options that visited
// it; NaN where none did.
CellMap per_option_mean(const std::vector<CellMap>& sums, const std::vector<CellMap>& visits);

// Scales the finite values to [0, 1] (all 0 when they are equal).
void normalize(CellMap& map);

// FourRooms' doorways are the gaps in its internal walls (the middle column
// and row). Mean over the doorway cells / mean over every valued cell.
double doorway_ratio(const CellMap& map);
// Mean over doorway cells of the fraction of valued cells below them (ties
// count half): 0.5 where doorways are typical cells, 1 where they are the
// map's brightest. Unlike the ratio it does not rest on the minimum cell.
double doorway_percentile(const CellMap& map);
// The doorway AUC (shared/design/option_robustness.md): with D the doorway
// cells and B the valued cells that are neither doorways nor 4-neighbours of
// one, P(v_d > v_b) + 0.5 P(v_d = v_b) for d uniform in D, b uniform in B:
// 1 where every doorway outshines every cell inside the rooms, 0.5 where
// they are alike. NaN without valued cells in D or B.
double doorway_auc(const CellMap& map);

}  // namespace irvic::heatmap
