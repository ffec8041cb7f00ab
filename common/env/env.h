#pragma once
// One environment: a generator, the episode variants of its spec, and the
// world it steps. MiniGrid's reset semantics: reset(seed) reseeds the layout
// stream, reset() continues it.
#include <memory>

#include "common/env/env_spec.h"
#include "common/env/gridworld.h"
#include "common/env/random.h"

namespace irvic::env {

class Env {
 public:
  // `episode_seed` drives the spawn variants; layouts come from reset(seed).
  explicit Env(EnvSpec spec, uint64_t episode_seed = 0);

  void reset(uint64_t layout_seed);
  void reset();
  // Starts an episode on the given layout, applying the spec's variants.
  void reset(const Layout& layout);

  // The world's step, then the spec's random cut-off (drawn only when it is on).
  StepOutcome step(Action action);

  const EnvSpec& spec() const { return spec_; }
  const LayoutGenerator& generator() const { return *generator_; }
  const GridWorld& world() const { return world_; }
  int max_steps() const { return max_steps_; }
  // The layout of the current episode, as generated (before the variants).
  const Layout& layout() const { return layout_; }

  // MiniGrid's observation image (x-major, V*V cells).
  void observe(Cell* image) const;

 private:
  EnvSpec spec_;
  std::unique_ptr<LayoutGenerator> generator_;
  int max_steps_;
  Rng layout_rng_;
  Rng episode_rng_;
  Layout layout_;
  GridWorld world_;
};

// Puts a world into the episode variants of `spec`: opens doors, removes the
// goal, respawns the agent. Draws only for the spawn variants.
void apply_episode_variants(const EnvSpec& spec, const Layout& layout, GridWorld& world, Rng& rng);

}  // namespace irvic::env
