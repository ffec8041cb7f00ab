#include "tools/heatmap/map_geometry.h"

#include "common/config/run_config.h"
#include "common/env/cell.h"
#include "common/env/layout_sets.h"

namespace irvic::heatmap {

MapGeometry map_geometry(const proto::RunConfig& config, env::Rng& rng) {
  MapGeometry g;
  g.spec = config::env_spec(config);
  g.spec.spawn = env::Spawn::Anywhere;
  env::LayoutPool pool(config::env_spec(config), config::layout_choice(config), 4);
  g.layout = pool.layout(pool.next_seed(rng));
  g.width = g.layout.grid.width();
  g.height = g.layout.grid.height();
  g.position_scale = config.method().options().scale_inference_positions() ? 1.0f / static_cast<float>(g.width) : 1.0f;
  g.reachable.assign(static_cast<size_t>(g.width) * g.height, 0);
  std::vector<env::Vec2> frontier{g.layout.agent_pos};
  g.reachable[static_cast<size_t>(g.layout.agent_pos.y) * g.width + g.layout.agent_pos.x] = 1;
  while (!frontier.empty()) {
    const env::Vec2 p = frontier.back();
    frontier.pop_back();
    for (const env::Vec2 d : {env::Vec2{1, 0}, env::Vec2{-1, 0}, env::Vec2{0, 1}, env::Vec2{0, -1}}) {
      const env::Vec2 q{p.x + d.x, p.y + d.y};
      if (!g.layout.grid.contains(q) || g.is_reachable(q)) continue;
      const env::Cell c = g.layout.grid.at(q);
      if (!env::can_overlap(c) && c.type != env::ObjectType::Door) continue;
      g.reachable[static_cast<size_t>(q.y) * g.width + q.x] = 1;
      frontier.push_back(q);
    }
  }
  return g;
}

}  // namespace irvic::heatmap
