#include "common/env/env.h"

#include "common/env/placement.h"
#include "common/env/view.h"

namespace irvic::env {

Env::Env(EnvSpec spec, uint64_t episode_seed)
    : spec_(std::move(spec)), episode_rng_(episode_seed) {
  spec_.validate();
  generator_ = make_generator(spec_);
  max_steps_ = episode_max_steps(spec_, *generator_);
}

void Env::reset(uint64_t layout_seed) {
  layout_rng_.seed_with(layout_seed);
  reset();
}

void Env::reset() {
  layout_ = generator_->generate(layout_rng_);
  world_.load(layout_, max_steps_);
  apply_episode_variants(spec_, layout_, world_, episode_rng_);
}

void Env::reset(const Layout& layout) {
  if (&layout != &layout_) layout_ = layout;
  world_.load(layout_, max_steps_);
  apply_episode_variants(spec_, layout_, world_, episode_rng_);
}

StepOutcome Env::step(Action action) {
  StepOutcome out = world_.step(action);
  if (spec_.random_cutoff_prob > 0.0 && !out.terminated && !out.truncated &&
      episode_rng_.uniform01() < spec_.random_cutoff_prob) {
    out.truncated = true;
  }
  return out;
}

void Env::observe(Cell* image) const {
  observe_view(world_.grid(), world_.agent_pos(), world_.agent_dir(), spec_.view_size, image);
}

void apply_episode_variants(const EnvSpec& spec, const Layout& layout, GridWorld& world, Rng& rng) {
  Grid& grid = world.mutable_grid();
  if (spec.doors_open) grid.open_all_doors();
  if (!spec.goal && layout.has_goal()) {
    grid.set(layout.goal_pos, kEmptyCell);
    world.clear_goal();
  }

  Vec2 top{0, 0};
  Vec2 size{grid.width(), grid.height()};
  switch (spec.spawn) {
    case Spawn::Layout:
      break;
    case Spawn::FirstRoom:
      top = layout.rooms.front().top;
      size = layout.rooms.front().size;
      [[fallthrough]];
    case Spawn::Anywhere: {
      const Vec2 pos = sample_free_cell(grid, top, size, kNoPosition, rng);
      world.set_agent(pos, rng.uniform_int(0, kNumDirections, DrawSite::Direction));
      break;
    }
  }
  if (spec.start_direction >= 0) world.set_agent(world.agent_pos(), spec.start_direction);
}

}  // namespace irvic::env
