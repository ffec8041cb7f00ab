// irvic-envdemo: a random agent on a gridworld, drawn in ASCII, with steps/s.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "common/env/env.h"
#include "common/env/render.h"

using namespace irvic::env;

int main(int argc, char** argv) {
  CLI::App app{"Random agent on an irvic gridworld"};
  std::string env_name = "MultiRoom-N6-S25";
  uint64_t seed = 0;
  uint64_t steps = 2000000;
  int frames = 3;
  app.add_option("--env", env_name, "env name (MultiRoom-N<X>-S<Y>[-V<v>], FourRooms, Maze15, Map:<path>)");
  app.add_option("--seed", seed, "layout seed of the first episode");
  app.add_option("--steps", steps, "random steps to time");
  app.add_option("--frames", frames, "steps of the first episode to draw");
  CLI11_PARSE(app, argc, argv);

  try {
    Env env(env_spec_from_name(env_name), seed);
    env.reset(seed);
    Rng rng(seed + 1);
    std::printf("%s, layout seed %llu, max_steps %d\n%s\n", env.spec().name().c_str(),
                static_cast<unsigned long long>(seed), env.max_steps(), render_ascii(env.world()).c_str());
    static const char* kActionNames[kNumActions] = {"left", "right", "forward", "pickup", "drop", "toggle", "done"};
    for (int f = 0; f < frames; ++f) {
      const int a = static_cast<int>(rng.below(kNumActions));
      const StepOutcome o = env.step(static_cast<Action>(a));
      std::printf("\nstep %d: %s -> reward %g%s%s\n%s\n", env.world().step_count(), kActionNames[a], o.reward,
                  o.terminated ? " terminated" : "", o.truncated ? " truncated" : "",
                  render_ascii(env.world()).c_str());
    }

    uint64_t episodes = 0, successes = 0;
    env.reset();
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = 0; i < steps; ++i) {
      const StepOutcome o = env.step(static_cast<Action>(rng.below(kNumActions)));
      if (o.terminated || o.truncated) {
        ++episodes;
        successes += o.reward > 0.0;
        env.reset();
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("\nrandom agent: %llu steps in %.2f s = %.0f steps/s (one core, new layout every episode), "
                "%llu episodes, success rate %.3f\n",
                static_cast<unsigned long long>(steps), s, steps / s, static_cast<unsigned long long>(episodes),
                episodes ? static_cast<double>(successes) / episodes : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-envdemo: %s\n", e.what());
    return 1;
  }
  return 0;
}
