#include <gtest/gtest.h>

#include <cmath>

#include "common/methods/options/option_schedules.h"

using namespace irvic;
using methods::BetaSchedule;
using methods::OptionCurriculum;

namespace {

proto::OptionConfig small_config() {
  proto::OptionConfig c;
  c.set_initial_options(2);
  c.set_max_options(32);
  c.set_curriculum_threshold(0.8f);
  c.set_curriculum_interval(10);
  c.set_curriculum_window(20);
  c.set_beta(1e-3f);
  auto* s = c.mutable_beta_schedule();
  s->set_gate_empowerment(0.5f);
  s->set_gate_window_updates(4);
  s->set_gate_check_interval(2);
  s->set_delay_updates(3);
  s->set_ramp_updates(10);
  s->set_floor(1e-6f);
  s->set_delay_episodes(100);
  s->set_ramp_episodes(200);
  return c;
}

}  // namespace

TEST(OptionCurriculumTest, GrowsOnlyAtIntervalsWithAFullWindowAboveLogTheta) {
  OptionCurriculum c(small_config());
  const double good = std::log(0.9), bad = std::log(0.7);
  uint64_t u = 0;
  for (; u < 19; ++u) EXPECT_FALSE(c.after_update(u + 1, good, 0)) << "window not full at " << u + 1;
  EXPECT_TRUE(c.after_update(++u, good, 0));  // update 20: interval, full window, mean log q > log 0.8
  EXPECT_EQ(c.num_options(), 4);             // int(1.5 * 2 + 1)
  // The window restarts for the new K: update 30 is a check but holds only
  // 10 fresh values; 40 holds 20.
  for (int i = 0; i < 19; ++i) EXPECT_FALSE(c.after_update(++u, good, 0)) << "update " << u;
  EXPECT_EQ(c.num_options(), 4);
  EXPECT_TRUE(c.after_update(++u, good, 0));
  EXPECT_EQ(u, 40u);
  EXPECT_EQ(c.num_options(), 7);
  // Update 60 holds a full window again, but its mean is below log 0.8.
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(c.after_update(++u, bad, 0)) << "update " << u;
  EXPECT_EQ(c.num_options(), 7);
}

TEST(OptionCurriculumTest, GrowsByTheConfiguredNumberOfOptionsUpToTheCeiling) {
  auto cfg = small_config();  // interval 10, window 20
  cfg.set_curriculum_growth_options(2);
  cfg.set_curriculum_max_options(5);
  OptionCurriculum c(cfg);
  uint64_t u = 0;
  const auto grow = [&] {
    for (int i = 0; i < 19; ++i) EXPECT_FALSE(c.after_update(++u, std::log(0.9), 0)) << "update " << u;
    EXPECT_TRUE(c.after_update(++u, std::log(0.9), 0)) << "update " << u;
  };
  grow();
  EXPECT_EQ(c.num_options(), 4);
  grow();
  EXPECT_EQ(c.num_options(), 5) << "4 + 2 stops at the ceiling";
  EXPECT_FALSE(c.after_update(++u, std::log(0.9), 0));
  EXPECT_EQ(c.last_decision(), OptionCurriculum::Decision::kAtCeiling);
}

TEST(OptionCurriculumTest, SaysWhyKDidNotGrow) {
  using D = OptionCurriculum::Decision;
  OptionCurriculum c(small_config());  // interval 10, window 20
  c.after_update(1, std::log(0.9), 0);
  EXPECT_EQ(c.last_decision(), D::kNotACheck);
  for (uint64_t u = 2; u <= 10; ++u) c.after_update(u, std::log(0.5), 0);
  EXPECT_EQ(c.last_decision(), D::kWindowFilling) << "update 10 is a check with 10 of 20 values";
  for (uint64_t u = 11; u <= 20; ++u) c.after_update(u, std::log(0.5), 0);
  EXPECT_EQ(c.last_decision(), D::kBelowThreshold);
  EXPECT_NEAR(c.window_mean_log_q(), (std::log(0.9) + 19 * std::log(0.5)) / 20, 1e-12);
  for (uint64_t u = 21; u <= 40; ++u) c.after_update(u, std::log(0.95), 0);
  EXPECT_EQ(c.last_decision(), D::kGrew);
  EXPECT_TRUE(std::isnan(c.window_mean_log_q())) << "the window starts over with the new K";
  c.after_update(41, std::log(0.95), 0);
  c.restart_window();
  EXPECT_TRUE(std::isnan(c.window_mean_log_q()));

  auto cfg = small_config();
  cfg.set_curriculum_max_options(2);
  OptionCurriculum at_ceiling(cfg);
  at_ceiling.after_update(20, 0.0, 0);
  EXPECT_EQ(at_ceiling.last_decision(), D::kAtCeiling);
  cfg.set_curriculum(false);
  OptionCurriculum off(cfg);
  off.after_update(20, 0.0, 0);
  EXPECT_EQ(off.last_decision(), D::kDisabled);
}

TEST(OptionCurriculumTest, FollowsTheVALORSequenceAndStopsAtTheMaximum) {
  auto cfg = small_config();
  cfg.set_curriculum_window(1);
  cfg.set_curriculum_interval(1);
  OptionCurriculum c(cfg);
  const int expected[] = {4, 7, 11, 17, 26, 32, 32};
  for (int i = 0; i < 7; ++i) {
    c.after_update(i + 1, std::log(0.95), 0);
    EXPECT_EQ(c.num_options(), expected[i]) << i;
  }
}

TEST(OptionCurriculumTest, StaysAtKWhenBelowThresholdOrDisabledAndRestoresItsState) {
  OptionCurriculum below(small_config());
  for (uint64_t u = 1; u <= 100; ++u) below.after_update(u, std::log(0.79), 0);
  EXPECT_EQ(below.num_options(), 2);
  auto cfg = small_config();
  cfg.set_curriculum(false);
  OptionCurriculum off(cfg);
  for (uint64_t u = 1; u <= 100; ++u) off.after_update(u, 0.0, 0);
  EXPECT_EQ(off.num_options(), 2);

  OptionCurriculum a(small_config());
  for (uint64_t u = 1; u <= 25; ++u) a.after_update(u, std::log(0.95), 0);
  OptionCurriculum b(small_config());
  rollout::MethodState saved;
  a.save(saved);
  b.restore(saved);
  EXPECT_EQ(b.num_options(), a.num_options());
  for (uint64_t u = 26; u <= 60; ++u) {
    EXPECT_EQ(a.after_update(u, std::log(0.95), 0), b.after_update(u, std::log(0.95), 0));
  }
}

TEST(OptionCurriculumTest, PatienceGrowsKOnlyWhenItHasStoodLongEnoughWithAllButOneOptionReached) {
  auto cfg = small_config();
  cfg.set_initial_options(4);
  cfg.set_curriculum_patience_updates(50);
  const double merged = std::log(0.6);  // a pair at ~0.5 each keeps the mean under log 0.8
  OptionCurriculum one_short(cfg);
  for (uint64_t u = 1; u < 50; ++u) EXPECT_FALSE(one_short.after_update(u, merged, 3)) << "update " << u;
  EXPECT_TRUE(one_short.after_update(50, merged, 3)) << "K 4 stood 50 updates with 3 of 4 reached";
  EXPECT_EQ(one_short.num_options(), 7);
  for (uint64_t u = 51; u < 100; ++u) EXPECT_FALSE(one_short.after_update(u, merged, 6)) << "patience restarts";
  EXPECT_TRUE(one_short.after_update(100, merged, 6));
  EXPECT_EQ(one_short.num_options(), 11);

  OptionCurriculum two_short(cfg);
  for (uint64_t u = 1; u <= 200; ++u) EXPECT_FALSE(two_short.after_update(u, merged, 2)) << "update " << u;
  EXPECT_EQ(two_short.num_options(), 4);

  cfg.set_initial_options(2);
  OptionCurriculum at_two(cfg);  // at K 2 one short is no option told apart at all
  for (uint64_t u = 1; u <= 200; ++u) EXPECT_FALSE(at_two.after_update(u, merged, 1)) << "update " << u;
  EXPECT_EQ(at_two.num_options(), 2);

  cfg.set_initial_options(4);
  cfg.set_curriculum_patience_updates(0);
  OptionCurriculum off(cfg);
  for (uint64_t u = 1; u <= 200; ++u) EXPECT_FALSE(off.after_update(u, merged, 3)) << "update " << u;
  EXPECT_EQ(off.num_options(), 4);
}

TEST(OptionCurriculumTest, AllOptionsReachedGrowsKAtAChecksFullWindowWhateverTheMeanLogQ) {
  auto cfg = small_config();  // interval 10, window 20
  cfg.set_curriculum_when_all_reached(true);
  const double noisy = std::log(0.6);  // under log 0.8
  OptionCurriculum c(cfg);
  for (uint64_t u = 1; u < 20; ++u) EXPECT_FALSE(c.after_update(u, noisy, 2)) << "update " << u;
  EXPECT_TRUE(c.after_update(20, noisy, 2)) << "both of K 2 reached at a check with a full window";
  EXPECT_EQ(c.num_options(), 4);
  for (uint64_t u = 21; u <= 60; ++u) EXPECT_FALSE(c.after_update(u, noisy, 3)) << "3 of 4: update " << u;
  for (uint64_t u = 61; u < 70; ++u) EXPECT_FALSE(c.after_update(u, noisy, 4)) << "not a check: update " << u;
  EXPECT_TRUE(c.after_update(70, noisy, 4));
  EXPECT_EQ(c.num_options(), 7);
  cfg.set_curriculum_reached_slack(1);
  OptionCurriculum slack(cfg);
  for (uint64_t u = 1; u <= 40; ++u) EXPECT_FALSE(slack.after_update(u, noisy, 1)) << "no slack at K 2: update " << u;
  EXPECT_TRUE(slack.after_update(50, noisy, 2));
  for (uint64_t u = 51; u < 70; ++u) slack.after_update(u, noisy, 3);
  EXPECT_TRUE(slack.after_update(70, noisy, 3)) << "3 of 4 reached with a slack of 1";
  EXPECT_EQ(slack.num_options(), 7);
  cfg.set_curriculum_reached_slack_from_options(7);
  OptionCurriculum slack_from_7(cfg);
  for (uint64_t u = 1; u < 20; ++u) slack_from_7.after_update(u, noisy, 2);
  EXPECT_TRUE(slack_from_7.after_update(20, noisy, 2));
  for (uint64_t u = 21; u <= 60; ++u) EXPECT_FALSE(slack_from_7.after_update(u, noisy, 3)) << "K 4: update " << u;
  for (uint64_t u = 61; u < 70; ++u) slack_from_7.after_update(u, noisy, 4);
  EXPECT_TRUE(slack_from_7.after_update(70, noisy, 4)) << "all 4 reached";
  for (uint64_t u = 71; u < 90; ++u) slack_from_7.after_update(u, noisy, 6);
  EXPECT_TRUE(slack_from_7.after_update(90, noisy, 6)) << "6 of 7 reached: the slack applies from K 7";
  EXPECT_EQ(slack_from_7.num_options(), 11);
  cfg.set_curriculum_reached_slack_from_options(0);
  cfg.set_curriculum_reached_slack(0);
  cfg.set_curriculum_when_all_reached(false);
  OptionCurriculum off(cfg);
  for (uint64_t u = 1; u <= 100; ++u) EXPECT_FALSE(off.after_update(u, noisy, 2)) << "update " << u;
}

TEST(OptionCurriculumTest, MaxOptionsOfTheCurriculumStopsKBelowTheNetworksSlots) {
  auto cfg = small_config();
  cfg.set_curriculum_window(1);
  cfg.set_curriculum_interval(1);
  cfg.set_curriculum_max_options(11);
  OptionCurriculum c(cfg);
  EXPECT_EQ(c.ceiling(), 11);
  const int expected[] = {4, 7, 11, 11, 11};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(c.after_update(i + 1, std::log(0.95), 0), i < 3) << i;
    EXPECT_EQ(c.num_options(), expected[i]) << i;
  }
  cfg.set_curriculum_max_options(0);
  EXPECT_EQ(OptionCurriculum(cfg).ceiling(), 32) << "0: max_options";
}

TEST(OptionCurriculumTest, RestoredCurriculumKeepsItsPatience) {
  auto cfg = small_config();
  cfg.set_initial_options(4);
  cfg.set_curriculum_patience_updates(50);
  OptionCurriculum a(cfg);
  for (uint64_t u = 1; u <= 45; ++u) a.after_update(u, std::log(0.6), 3);
  rollout::MethodState saved;
  a.save(saved);
  OptionCurriculum b(cfg);
  b.restore(saved);
  for (uint64_t u = 46; u <= 60; ++u) {
    EXPECT_EQ(a.after_update(u, std::log(0.6), 3), b.after_update(u, std::log(0.6), 3)) << "update " << u;
  }
  EXPECT_EQ(b.num_options(), 7) << "grew at update 50, not 95";
}

TEST(BetaScheduleTest, ReferenceGateThenDelayThenLinearRampWithFloor) {
  BetaSchedule s(small_config());
  EXPECT_FALSE(s.noise_on());
  EXPECT_EQ(s.beta(0, 0), 0.0);
  s.after_update(1, 0.6);
  s.after_update(2, 0.6);  // a check, but only 2 of 4 values
  EXPECT_EQ(s.gate_opened_at(), 0u);
  s.after_update(3, 0.6);
  s.after_update(4, 0.6);  // check with a full window, mean 0.6 > 0.5
  EXPECT_EQ(s.gate_opened_at(), 4u);
  EXPECT_TRUE(s.noise_on());
  for (uint64_t u = 4; u < 7; ++u) EXPECT_EQ(s.beta(u, 0), 0.0) << "delay of 3 updates";
  EXPECT_NEAR(s.beta(7, 0), 1e-6, 1e-12) << "the floor once on";
  EXPECT_NEAR(s.beta(12, 0), 5e-4, 1e-9);
  EXPECT_NEAR(s.beta(17, 0), 1e-3, 1e-9);
  EXPECT_NEAR(s.beta(1000, 0), 1e-3, 1e-9);
}

TEST(BetaScheduleTest, ReferenceGateNeedsTheAverageAboveTheThreshold) {
  BetaSchedule s(small_config());
  for (uint64_t u = 1; u <= 40; ++u) s.after_update(u, u % 2 ? 0.9 : 0.05);  // mean 0.475
  EXPECT_EQ(s.gate_opened_at(), 0u);
  EXPECT_FALSE(s.noise_on());
}

TEST(BetaScheduleTest, PaperScheduleCountsEpisodesAndKeepsNoiseOn) {
  auto cfg = small_config();
  cfg.mutable_beta_schedule()->set_kind(proto::BetaScheduleConfig::PAPER);
  BetaSchedule s(cfg);
  EXPECT_TRUE(s.noise_on());
  EXPECT_EQ(s.beta(5, 50), 0.0);
  EXPECT_EQ(s.beta(5, 100), 0.0);
  EXPECT_NEAR(s.beta(5, 200), 5e-4, 1e-9);
  EXPECT_NEAR(s.beta(5, 300), 1e-3, 1e-9);
  EXPECT_NEAR(s.beta(5, 10000), 1e-3, 1e-9);
}

TEST(BetaScheduleTest, VicHasNoBottleneckAndDiaynNoNoise) {
  auto vic = small_config();
  vic.set_beta(0.0f);
  BetaSchedule v(vic);
  for (uint64_t u = 1; u <= 8; ++u) v.after_update(u, 1.0);
  EXPECT_TRUE(v.noise_on());
  EXPECT_EQ(v.beta(100, 0), 0.0) << "no floor when beta is 0";
  auto diayn = small_config();
  diayn.set_objective(proto::OptionConfig::DIAYN);
  BetaSchedule d(diayn);
  for (uint64_t u = 1; u <= 8; ++u) d.after_update(u, 1.0);
  EXPECT_FALSE(d.noise_on());
  EXPECT_EQ(d.beta(100, 0), 0.0);
}

TEST(BetaScheduleTest, StateRoundTrip) {
  BetaSchedule a(small_config());
  for (uint64_t u = 1; u <= 4; ++u) a.after_update(u, 0.7);
  BetaSchedule b(small_config());
  rollout::MethodState saved;
  a.save(saved);
  b.restore(saved);
  EXPECT_EQ(b.gate_opened_at(), a.gate_opened_at());
  EXPECT_EQ(b.beta(20, 0), a.beta(20, 0));
}

// The encoders in results/encoders/ were checkpointed before typed state: one
// float array per schedule. They must keep loading.
TEST(OptionSchedulesTest, RestoreFromTheFloatArraysOfAnOlderCheckpoint) {
  rollout::MethodState old;
  old.arrays = {{"curriculum", {3}, {5.0f, -0.25f, -0.5f}}, {"beta_schedule", {2}, {4.0f, 0.7f}}};
  OptionCurriculum c(small_config());
  c.restore(old);
  EXPECT_EQ(c.num_options(), 5);
  BetaSchedule b(small_config());
  b.restore(old);
  EXPECT_EQ(b.gate_opened_at(), 4u);
  EXPECT_TRUE(b.noise_on());
  EXPECT_THROW(OptionCurriculum(small_config()).restore(rollout::MethodState{}), std::invalid_argument);
}
