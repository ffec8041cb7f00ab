// Data-parallel learners over Gloo (learner/data_parallel/): two learners of
// 32 envs each make the update one learner of 64 envs makes, on the same
// rollouts (within float tolerance: the sum runs in another order), for the
// goal A2C with and without per-step advantage normalization (whose mean and
// std must span both ranks) and for InfoBot. The ranks run as two threads of
// this test, connected through a real TCPStore and Gloo over loopback.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/sampling/sampler.h"
#include "common/wire/rollout_codec.h"
#include "learner/batcher.h"
#include "learner/data_parallel/gloo_group.h"
#include "learner/data_parallel/rank_agreement.h"
#include "tests/integration/process.h"

using namespace irvic;

namespace {

constexpr int kEnvsPerRank = 32, kSteps = 5;

// Two ranks joined over loopback (the constructors block until both joined).
std::vector<std::unique_ptr<learner::GlooGroup>> two_ranks(double timeout_s = 60) {
  learner::GlooGroupOptions o;
  o.world_size = 2;
  o.store_port = irvic::testing::free_port_pair();
  o.timeout_s = timeout_s;
  std::vector<std::unique_ptr<learner::GlooGroup>> groups(2);
  std::thread other([&] {
    learner::GlooGroupOptions o1 = o;
    o1.rank = 1;
    groups[1] = std::make_unique<learner::GlooGroup>(o1);
  });
  groups[0] = std::make_unique<learner::GlooGroup>(o);
  other.join();
  return groups;
}

// Runs f(rank) on both ranks at once, as two learner processes would.
void on_both(const std::function<void(int)>& f) {
  std::thread other([&] { f(1); });
  f(0);
  other.join();
}

// One actor's rollouts, as the learner queues them.
class ActorRollouts {
 public:
  ActorRollouts(const proto::RunConfig& cfg, uint64_t seed) : sampler_(cfg, options(cfg, seed)) {}
  const std::vector<rollout::FieldSpec>& fields() const { return sampler_.fields(); }
  const learner::QueuedRollout& next(const methods::LearnerMethod& parameters, uint64_t version) {
    sampler_.policy().set_parameters(
        {version, parameters.parameters(), parameters.parameter_count(), parameters.actor_state()});
    const rollout::Rollout& r = sampler_.collect(version);
    queued_.message = std::make_unique<proto::Envelope>();
    wire::encode_rollout(r, queued_.message->mutable_rollout());
    queued_.view = wire::validate_rollout(queued_.message->rollout(), sampler_.fields(), kSteps, kEnvsPerRank);
    queued_.num_envs = kEnvsPerRank;
    queued_.param_version = version;
    return queued_;
  }

 private:
  static sampling::SamplerOptions options(const proto::RunConfig& cfg, uint64_t seed) {
    sampling::SamplerOptions so;
    so.num_envs = kEnvsPerRank;
    so.layouts = config::layout_choice(cfg);
    so.env_seed = seed;
    so.policy_seed = seed + 100;
    so.rollout_steps = kSteps;
    return so;
  }
  sampling::Sampler sampler_;
  learner::QueuedRollout queued_;
};

double max_abs_difference(const methods::LearnerMethod& a, const methods::LearnerMethod& b) {
  double worst = 0;
  for (int64_t i = 0; i < a.parameter_count(); ++i) {
    worst = std::max(worst, std::abs(double(a.parameters()[i]) - double(b.parameters()[i])));
  }
  return worst;
}

void expect_two_learners_update_as_one(const std::string& text) {
  auto cfg = config::parse_run_config(text, "test");
  config::validate(cfg);
  const int view = config::env_spec(cfg).view_size;
  auto groups = two_ranks();
  // Built one after another: each seeds torch's global generator, so all
  // three start from the same parameters (a real rank 1 gets rank 0's).
  auto one = methods::make_learner_method(cfg);
  std::vector<std::unique_ptr<methods::LearnerMethod>> ranks;
  for (auto& g : groups) ranks.push_back(methods::make_learner_method(cfg, g.get()));
  ASSERT_EQ(max_abs_difference(*one, *ranks[0]), 0.0);

  ActorRollouts actor_a(cfg, 11), actor_b(cfg, 12);
  auto fields = actor_a.fields();
  learner::Batcher batcher_one(fields, kSteps, view), batcher_0(fields, kSteps, view), batcher_1(fields, kSteps, view);
  for (uint64_t version = 0; version < 4; ++version) {
    // The same rollouts for both: sampled with the one learner's parameters.
    const learner::QueuedRollout& a = actor_a.next(*one, version);
    const learner::QueuedRollout& b = actor_b.next(*one, version);
    const methods::Metrics m_one = one->update(batcher_one.assemble({&a, &b}));
    std::vector<methods::Metrics> m_rank(2);
    // What the learner does around the update: the batch means span both
    // ranks' envs, and the metrics are averaged after it.
    methods::Batch& batch_0 = batcher_0.assemble({&a});
    methods::Batch& batch_1 = batcher_1.assemble({&b});
    batch_0.global_envs = batch_1.global_envs = 2 * kEnvsPerRank;
    learner::BatchSummary local;
    local.envs = kEnvsPerRank;
    learner::BatchAgreement agreed;
    agreed.envs = 2 * kEnvsPerRank;
    agreed.episodes_per_rank = {0, 0};
    on_both([&](int r) {
      m_rank[r] = ranks[r]->update(r == 0 ? batch_0 : batch_1);
      learner::combine_after_update(*groups[r], agreed, local, m_rank[r]);
    });
    // The ranks apply the same summed gradient: bit for bit the same.
    ASSERT_EQ(std::memcmp(ranks[0]->parameters(), ranks[1]->parameters(),
                          sizeof(float) * static_cast<size_t>(ranks[0]->parameter_count())),
              0)
        << "update " << version;
    EXPECT_LT(max_abs_difference(*one, *ranks[0]), 1e-5) << "update " << version;
    ASSERT_EQ(m_one.size(), m_rank[0].size());
    for (size_t i = 0; i < m_one.size(); ++i) {
      EXPECT_NEAR(m_one[i].second, m_rank[0][i].second, 1e-4 * (1 + std::abs(m_one[i].second)))
          << m_one[i].first << " at update " << version;
    }
  }
  // And the learners did move: the comparison is not of untouched parameters.
  auto fresh = methods::make_learner_method(cfg);
  EXPECT_GT(max_abs_difference(*fresh, *ranks[0]), 1e-3);
}

const char* kGoal =
    "env { name: 'MultiRoom-N2-S4-V3' } a2c { batch_envs: 64 rollout_steps: 5 } "
    "runtime { total_env_steps: 100000 }";

}  // namespace

TEST(DataParallelTest, TwoLearnersOf32EnvsMakeTheGoalUpdateOfOneLearnerOf64) {
  expect_two_learners_update_as_one(kGoal);
}

TEST(DataParallelTest, AdvantageNormalizationSpansBothRanks) {
  expect_two_learners_update_as_one(
      "env { name: 'MultiRoom-N2-S4-V3' } a2c { batch_envs: 64 rollout_steps: 5 normalize_advantages: true "
      "mask_first_step_loss: true linear_lr_decay: true } runtime { total_env_steps: 100000 }");
}

TEST(DataParallelTest, TwoInfoBotLearnersUpdateAsOne) {
  expect_two_learners_update_as_one(
      "env { name: 'MultiRoom-N2-S4-V3' } a2c { batch_envs: 64 rollout_steps: 5 } "
      "method { infobot { hidden: 16 z_dim: 4 beta_delay_env_steps: 320 beta_ramp_env_steps: 640 } }");
}

TEST(DataParallelTest, RanksAgreeOnStoppingAndOnEveryRanksEpisodesAndMetrics) {
  auto groups = two_ranks();
  std::vector<learner::BatchAgreement> agreed(2);
  std::vector<std::vector<rollout::EpisodeRecord>> episodes(2);
  std::vector<methods::Metrics> metrics(2);
  on_both([&](int r) {
    learner::BatchSummary local;
    local.envs = r == 0 ? 32 : 16;
    local.lag_sum = r;
    local.stop = r == 1;
    if (r == 0) local.episodes = {{1.5f, 7, true}};
    if (r == 1) local.episodes = {{0.0f, 40, false}, {0.25f, 3, true}};
    agreed[r] = learner::agree_on_batch(*groups[r], local);
    metrics[r] = {{"loss", r == 0 ? 3.0 : 6.0}};
    episodes[r] = learner::combine_after_update(*groups[r], agreed[r], local, metrics[r]);
  });
  for (int r = 0; r < 2; ++r) {
    EXPECT_TRUE(agreed[r].stop);
    EXPECT_EQ(agreed[r].envs, 48);
    EXPECT_EQ(agreed[r].lag_sum, 1);
    EXPECT_EQ(agreed[r].episodes_per_rank, (std::vector<size_t>{1, 2}));
    EXPECT_DOUBLE_EQ(metrics[r][0].second, 4.0) << "weighted by 32 and 16 envs";
    const auto& e = episodes[r];
    ASSERT_EQ(e.size(), 3u);
    EXPECT_EQ(e[0].length, 7);  // rank 0's first, then rank 1's in order
    EXPECT_EQ(e[1].length, 40);
    EXPECT_FALSE(e[1].success);
    EXPECT_FLOAT_EQ(e[2].episode_return, 0.25f);
  }
}

TEST(DataParallelTest, BroadcastCarriesRankZerosBytes) {
  auto groups = two_ranks();
  std::vector<std::string> bytes{std::string("state\0of rank 0", 15), "stale"};
  on_both([&](int r) { groups[r]->broadcast(bytes[r], 0); });
  EXPECT_EQ(bytes[1], bytes[0]);
  EXPECT_EQ(bytes[1].size(), 15u);
}

TEST(DataParallelTest, ARendezvousNobodyJoinsFailsWithTheAddressAfterTheTimeout) {
  learner::GlooGroupOptions o;
  o.world_size = 2;
  o.store_port = irvic::testing::free_port_pair();
  o.timeout_s = 1;
  try {
    learner::GlooGroup alone(o);
    FAIL() << "a group of 2 formed with one rank";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rendezvous at 127.0.0.1:" + std::to_string(o.store_port)),
              std::string::npos)
        << e.what();
  }
}

TEST(DataParallelTest, ConfigsThatDifferOutsideTheRuntimeAreRefused) {
  auto a = config::parse_run_config(kGoal, "a");
  auto b = a;
  b.mutable_runtime()->set_learner_url("tcp://10.0.0.2:5555");  // per learner: allowed
  EXPECT_NO_THROW(learner::require_same_run(a, b, 1));
  b.mutable_a2c()->set_lr(1e-3);
  EXPECT_THROW(learner::require_same_run(a, b, 1), std::runtime_error);
  b = a;
  b.mutable_runtime()->set_total_env_steps(5);
  EXPECT_THROW(learner::require_same_run(a, b, 1), std::runtime_error);
}

TEST(DataParallelTest, OptionDiscoveryAndBadRanksAreRefusedByValidation) {
  auto options = config::parse_run_config(
      "method { options { } } runtime { data_parallel { world_size: 2 } }", "options");
  EXPECT_THROW(config::validate(options), config::ConfigError);
  auto rank = config::parse_run_config(kGoal, "rank");
  rank.mutable_runtime()->mutable_data_parallel()->set_world_size(2);
  rank.mutable_runtime()->mutable_data_parallel()->set_rank(2);
  EXPECT_THROW(config::validate(rank), config::ConfigError);
  rank.mutable_runtime()->mutable_data_parallel()->set_rank(1);
  EXPECT_NO_THROW(config::validate(rank));
  rank.mutable_runtime()->mutable_data_parallel()->set_store_address("localhost");
  EXPECT_THROW(config::validate(rank), config::ConfigError);
}
