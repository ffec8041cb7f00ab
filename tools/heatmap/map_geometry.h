#pragma once
// Where the heatmap tool measures: one layout of the run's env and the cells
// an agent can reach in it from the layout's start.
#include <cstdint>
#include <vector>

#include "common/env/env_spec.h"
#include "common/env/layout.h"
#include "common/env/random.h"
#include "irvic/config.pb.h"

namespace irvic::heatmap {

struct MapGeometry {
  env::EnvSpec spec;  // the run's env with uniformly random spawns
  env::Layout layout;
  int width = 0, height = 0;
  std::vector<uint8_t> reachable;  // [height][width]
  float position_scale = 1.0f;     // of q's (x, y) input, as the run trained it

  bool is_reachable(env::Vec2 p) const { return reachable[static_cast<size_t>(p.y) * width + p.x] != 0; }
};

// The first layout the run's layout choice gives `rng`. Doors count as
// passable: MultiRoom's grid has free cells outside its rooms that no episode
// can visit, so spawns and the exact map keep to the reachable ones.
MapGeometry map_geometry(const proto::RunConfig& config, env::Rng& rng);

}  // namespace irvic::heatmap
