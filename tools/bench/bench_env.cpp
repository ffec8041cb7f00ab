// irvic-bench-env [--json]: one-core random-action steps/s of the env core.
// Cases: MultiRoom-N6-S25 and FourRooms, views 3 and 7, with and without the
// network encoding, on a cached train set of layouts; N6S25 with a fresh layout
// every episode (bound by generation); VectorEnv with M = 64; and layout
// generation rates.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "common/env/env.h"
#include "common/env/layout_sets.h"
#include "common/env/vector_env.h"

using namespace irvic::env;
using Clock = std::chrono::steady_clock;

namespace {

struct Result {
  std::string name;
  std::string env;
  int view;
  bool encode;
  int num_envs;
  double steps_per_s;
  double episodes_per_s;
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

float g_sink = 0.0f;  // keeps the optimizer from dropping the work

// Layouts come from a train set of `train_layouts`, all generated before the
// timing starts (cached), or from a fresh seed every episode (train_layouts 0).
Result bench_single(const std::string& env_name, int view, bool encode, uint64_t train_layouts, double seconds) {
  EnvSpec spec = env_spec_from_name(env_name);
  spec.view_size = view;
  LayoutChoice choice;
  choice.train_size = train_layouts > 0 ? train_layouts : uint64_t{1} << 32;
  LayoutPool pool(spec, choice, train_layouts > 0 ? train_layouts : 1);
  for (uint64_t i = 0; i < train_layouts; ++i) pool.layout(layout_seed(LayoutSplit::Train, i));
  Env env(spec, 1);
  Rng rng(7);
  ObservationEncoder encoder(view);
  std::vector<float> obs(encoder.size());
  auto new_episode = [&] { env.reset(pool.layout(pool.next_seed(rng))); };
  new_episode();

  // Warm the layout cache so the timing measures stepping, not generation.
  for (int i = 0; i < 200000; ++i) {
    const StepOutcome o = env.step(static_cast<Action>(rng.below(kNumActions)));
    if (o.terminated || o.truncated) new_episode();
  }
  uint64_t steps = 0, episodes = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    for (int i = 0; i < 100000; ++i) {
      const StepOutcome o = env.step(static_cast<Action>(rng.below(kNumActions)));
      if (o.terminated || o.truncated) {
        new_episode();
        ++episodes;
      }
      if (encode) {
        encoder.encode(env.world(), obs.data());
        g_sink += obs[encoder.layout().direction_offset];
      }
    }
    steps += 100000;
    elapsed = seconds_since(t0);
  } while (elapsed < seconds);
  std::string name = encode ? "step+encode" : "step";
  if (train_layouts == 0) name += ",fresh";
  return {name, env_name, view, encode, 1, steps / elapsed, episodes / elapsed};
}

Result bench_vector(const std::string& env_name, int view, int num_envs, uint64_t train_layouts, double seconds) {
  VectorEnvOptions opt;
  opt.spec = env_spec_from_name(env_name);
  opt.spec.view_size = view;
  opt.num_envs = num_envs;
  opt.seed = 3;
  opt.layouts.train_size = train_layouts;
  VectorEnv venv(opt);
  for (uint64_t i = 0; i < train_layouts; ++i) venv.layouts().layout(layout_seed(LayoutSplit::Train, i));
  venv.reset_all();
  Rng rng(11);
  std::vector<int32_t> actions(num_envs);
  auto batch = [&] {
    for (auto& a : actions) a = static_cast<int32_t>(rng.below(kNumActions));
    venv.step(actions.data());
    uint64_t done = 0;
    for (int i = 0; i < num_envs; ++i) done += venv.done()[i];
    return done;
  };
  for (int i = 0; i < 4000; ++i) batch();
  uint64_t steps = 0, episodes = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    for (int i = 0; i < 1000; ++i) episodes += batch();
    steps += 1000ull * num_envs;
    elapsed = seconds_since(t0);
  } while (elapsed < seconds);
  g_sink += venv.observations()[0];
  return {"vector_env", env_name, view, true, num_envs, steps / elapsed, episodes / elapsed};
}

struct GenerationResult {
  std::string env;
  double layouts_per_s;
  double draws_per_layout;
};

GenerationResult bench_generation(const std::string& env_name, double seconds) {
  const EnvSpec spec = env_spec_from_name(env_name);
  const auto gen = make_generator(spec);
  uint64_t layouts = 0, draws = 0, seed = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    Rng rng(seed++);
    CountingRandom counting(rng);
    const Layout l = gen->generate(counting);
    g_sink += static_cast<float>(l.agent_pos.x);
    draws += counting.count();
    ++layouts;
    elapsed = seconds_since(t0);
  } while (elapsed < seconds);
  return {env_name, layouts / elapsed, static_cast<double>(draws) / layouts};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One-core random-action throughput of the env core"};
  bool json = false;
  double seconds = 1.0;
  app.add_flag("--json", json, "print one JSON document instead of a table");
  uint64_t train_layouts = 1024;
  app.add_option("--seconds", seconds, "time per case")->check(CLI::PositiveNumber);
  app.add_option("--train-layouts", train_layouts, "size of the cached train layout set")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  std::vector<Result> results;
  for (const char* env : {"MultiRoom-N6-S25", "FourRooms"}) {
    for (int view : {3, 7}) {
      for (bool encode : {false, true}) results.push_back(bench_single(env, view, encode, train_layouts, seconds));
    }
  }
  results.push_back(bench_single("MultiRoom-N6-S25", 3, true, 0, seconds));
  for (int view : {3, 7}) results.push_back(bench_vector("MultiRoom-N6-S25", view, 64, train_layouts, seconds));
  std::vector<GenerationResult> generation;
  for (const char* env : {"MultiRoom-N3-S4", "MultiRoom-N5-S4", "MultiRoom-N6-S25", "FourRooms"}) {
    generation.push_back(bench_generation(env, seconds));
  }

  if (json) {
    nlohmann::ordered_json out{{"cases", nlohmann::ordered_json::array()},
                               {"layout_generation", nlohmann::ordered_json::array()}};
    for (const Result& r : results) {
      out["cases"].push_back({{"case", r.name},
                              {"env", r.env},
                              {"view", r.view},
                              {"encode", r.encode},
                              {"num_envs", r.num_envs},
                              {"steps_per_s", std::llround(r.steps_per_s)},
                              {"episodes_per_s", std::llround(r.episodes_per_s)}});
    }
    for (const GenerationResult& g : generation) {
      out["layout_generation"].push_back({{"env", g.env},
                                          {"layouts_per_s", std::round(g.layouts_per_s * 10) / 10},
                                          {"draws_per_layout", std::llround(g.draws_per_layout)}});
    }
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%-18s %-18s %5s %5s %14s\n", "case", "env", "view", "envs", "steps/s");
    for (const Result& r : results) {
      std::printf("%-18s %-18s %5d %5d %14.0f\n", r.name.c_str(), r.env.c_str(), r.view, r.num_envs, r.steps_per_s);
    }
    std::printf("\n%-18s %14s %16s\n", "layout generation", "layouts/s", "draws/layout");
    for (const GenerationResult& g : generation) {
      std::printf("%-18s %14.1f %16.0f\n", g.env.c_str(), g.layouts_per_s, g.draws_per_layout);
    }
  }
  return g_sink == -1.0f ? 2 : 0;
}
