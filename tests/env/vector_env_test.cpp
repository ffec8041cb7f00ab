#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "common/env/vector_env.h"

using namespace irvic::env;

// Counts heap allocations while `g_counting` is set (for the no-allocation test).
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace {

VectorEnvOptions options(const char* env, int m, uint64_t seed) {
  VectorEnvOptions o;
  o.spec = env_spec_from_name(env);
  o.num_envs = m;
  o.seed = seed;
  o.layouts.train_size = 64;
  return o;
}

}  // namespace

TEST(VectorEnvTest, StepWritesConsistentOutputsAndAutoResets) {
  VectorEnv venv(options("MultiRoom-N2-S4-V3", 16, 1));
  venv.reset_all();
  const int m = venv.num_envs();
  const int size = venv.observation_size();
  ObservationEncoder encoder(3);
  std::vector<float> expected(size);
  std::vector<float> returns(m, 0.0f);
  std::vector<int> lengths(m, 0);
  std::vector<int32_t> actions(m);
  Rng rng(2);
  int finished = 0, successes = 0;
  for (int t = 0; t < 3000; ++t) {
    for (auto& a : actions) a = static_cast<int32_t>(rng.below(kNumActions));
    venv.step(actions.data());
    for (int i = 0; i < m; ++i) {
      returns[i] += venv.rewards()[i];
      ++lengths[i];
      ASSERT_EQ(venv.done()[i], venv.terminated()[i] || venv.truncated()[i]);
      if (venv.done()[i]) {
        ASSERT_FLOAT_EQ(venv.episode_returns()[i], returns[i]);
        ASSERT_EQ(venv.episode_lengths()[i], lengths[i]);
        ASSERT_EQ(venv.env(i).world().step_count(), 0) << "the env was not reset";
        finished++;
        successes += venv.terminated()[i];
        returns[i] = 0.0f;
        lengths[i] = 0;
      } else {
        ASSERT_EQ(venv.step_end_positions()[2 * i], venv.positions()[2 * i]);
      }
      const GridWorld& w = venv.env(i).world();
      ASSERT_EQ(venv.positions()[2 * i], w.agent_pos().x);
      ASSERT_EQ(venv.positions()[2 * i + 1], w.agent_pos().y);
      encoder.encode(w, expected.data());
      for (int k = 0; k < size; ++k) ASSERT_EQ(venv.observations()[i * size + k], expected[k]) << k;
    }
  }
  EXPECT_GT(finished, 500);
  EXPECT_GT(successes, 10);  // a random agent sometimes finds the goal on N2S4
}

TEST(VectorEnvTest, TheSeedAloneDecidesTheStreamOverManyEpisodes) {
  VectorEnv a(options("MultiRoom-N3-S4", 8, 5)), b(options("MultiRoom-N3-S4", 8, 5)), c(options("MultiRoom-N3-S4", 8, 6));
  a.reset_all();
  b.reset_all();
  c.reset_all();
  std::vector<int32_t> actions(8);
  Rng rng(3);
  int episodes_ended = 0;
  long observations_differing_from_another_seed = 0;
  for (int t = 0; t < 500; ++t) {
    for (auto& x : actions) x = static_cast<int32_t>(rng.below(kNumActions));
    a.step(actions.data());
    b.step(actions.data());
    c.step(actions.data());
    for (int i = 0; i < 8; ++i) episodes_ended += a.done()[i];
    for (int k = 0; k < 8 * a.observation_size(); ++k) {
      ASSERT_EQ(a.observations()[k], b.observations()[k]) << "step " << t;
      observations_differing_from_another_seed += a.observations()[k] != c.observations()[k];
    }
  }
  EXPECT_GT(episodes_ended, 40) << "the streams cross many resets (fresh layouts and spawns)";
  EXPECT_GT(observations_differing_from_another_seed, 1000) << "another seed gives other layouts and spawns";
}

TEST(VectorEnvTest, SteppingAllocatesNothingOnceLayoutsAreCached) {
  VectorEnv venv(options("MultiRoom-N6-S25-V3", 64, 4));
  for (uint64_t i = 0; i < 64; ++i) venv.layouts().layout(layout_seed(LayoutSplit::Train, i));
  venv.reset_all();
  std::vector<int32_t> actions(64);
  Rng rng(8);
  for (int t = 0; t < 200; ++t) {  // warm: every env has been reset at least once
    for (auto& x : actions) x = static_cast<int32_t>(rng.below(kNumActions));
    venv.step(actions.data());
  }
  g_allocations = 0;
  g_counting = true;
  for (int t = 0; t < 2000; ++t) {
    for (auto& x : actions) x = static_cast<int32_t>(rng.below(kNumActions));
    venv.step(actions.data());
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(VectorEnvTest, RejectsNonPositiveEnvCounts) {
  EXPECT_THROW(VectorEnv(options("FourRooms", 0, 0)), std::invalid_argument);
}
