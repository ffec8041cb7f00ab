// The learner's loop parts, each on its own: the progress it reports, when it
// checkpoints, and when skipped updates stop a run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "common/system/clock.h"
#include "learner/checkpoint_schedule.h"
#include "learner/run_directory.h"
#include "learner/skipped_updates.h"
#include "learner/training_progress.h"

using namespace irvic;
using namespace irvic::learner;
namespace fs = std::filesystem;

TEST(TrainingProgress, CountsUpdatesAndReportsTheHeadlineMetricAndEpisodesOnTheLineAndInStats) {
  TrainingProgress p(2, "empowerment");
  p.counters.env_steps = 1000;
  p.start_clock(system::monotonic_s());
  EXPECT_TRUE(std::isnan(p.headline_value())) << "before the first update";
  p.count_update(16, 5);
  p.count_update(16, 5);
  EXPECT_EQ(p.counters.version, 2u);
  EXPECT_EQ(p.counters.updates, 2u);
  EXPECT_EQ(p.counters.env_steps, 1160u);
  p.set_method_metrics({{"policy_loss", 0.5}, {"empowerment", 1.25}});
  EXPECT_EQ(p.headline_value(), 1.25);
  for (float r : {1.0f, 2.0f, 4.0f}) p.add_episode({r, 10, r > 1.5f});
  EXPECT_DOUBLE_EQ(p.episodes().mean_return(), 3.0) << "the window keeps the last 2";
  p.add_lag(0);
  p.add_lag(2);
  const std::string line = p.progress_line("run-a", 2000000, 3);
  EXPECT_NE(line.find("[run-a] v2 | 1.2k/2.00M steps (0.1%)"), std::string::npos) << line;
  EXPECT_NE(line.find("lag 1.00 | empowerment 1.250 | return 3.000 | 3 actors"), std::string::npos) << line;
  proto::StatsReply reply;
  p.fill_stats("run-a", 2000000, &reply);
  EXPECT_EQ(reply.version(), 2u);
  EXPECT_EQ(reply.env_steps(), 1160u);
  EXPECT_EQ(reply.policy_lag_max(), 2.0);
  EXPECT_EQ(reply.lag_histogram_size(), 2);
  EXPECT_EQ(reply.method_metric_name(), "empowerment");
  EXPECT_EQ(reply.method_metric(), 1.25);
}

TEST(TrainingProgress, SuccessRateAsTheHeadlineComesFromTheEpisodes) {
  TrainingProgress p(4, "success_rate");
  p.add_episode({1.0f, 3, true});
  p.add_episode({0.0f, 9, false});
  EXPECT_EQ(p.headline_value(), 0.5);
}

TEST(TrainingProgress, HumanCountsAndDurations) {
  EXPECT_EQ(human_count(789), "789");
  EXPECT_EQ(human_count(45600), "45.6k");
  EXPECT_EQ(human_count(1234567), "1.23M");
  EXPECT_EQ(human_duration(187), "3m07s");
  EXPECT_EQ(human_duration(3720), "1h02m");
  EXPECT_EQ(human_duration(-1), "?");
  EXPECT_EQ(human_duration(NAN), "?");
}

namespace {

struct ScheduleFixture {
  std::string dir = (fs::temp_directory_path() / ("irvic_ckpt_schedule_" + std::to_string(::getpid()))).string();
  std::unique_ptr<RunDirectory> run_dir;
  uint64_t version = 0;
  int flushes = 0;
  int snapshots = 0;

  explicit ScheduleFixture() {
    fs::remove_all(dir);
    run_dir = std::make_unique<RunDirectory>(dir);
  }
  ~ScheduleFixture() {
    run_dir.reset();
    fs::remove_all(dir);
  }
  std::unique_ptr<CheckpointSchedule> schedule(double interval_s, uint64_t interval_updates) {
    proto::RuntimeConfig rt;
    rt.set_checkpoint_interval_s(interval_s);
    rt.set_checkpoint_interval_updates(interval_updates);
    rt.set_keep_checkpoints(100);
    return std::make_unique<CheckpointSchedule>(
        *run_dir, rt,
        [this] {
          ++snapshots;
          wire::CheckpointData d;
          d.run_id = run_dir->run_id();
          d.version = version;
          d.updates = version;
          return d;
        },
        [this] { ++flushes; });
  }
  size_t checkpoints_on_disk() const {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) n += e.path().extension() == ".pb";
    return n;
  }
};

}  // namespace

TEST(CheckpointSchedule, TheFirstComesAfterTheFirstUpdateThenOnlyByInterval) {
  ScheduleFixture f;
  auto s = f.schedule(3600, 0);
  const double t0 = system::monotonic_s();
  s->start(t0, 0);
  s->maybe_checkpoint(t0, 0);
  EXPECT_EQ(f.snapshots, 0) << "nothing new before the first update";
  f.version = 1;
  s->maybe_checkpoint(t0, 1);
  s->requested(1);  // waits for that write; nothing new since
  EXPECT_EQ(f.snapshots, 1);
  EXPECT_EQ(f.flushes, 1) << "the metrics go to disk with every snapshot";
  f.version = 2;
  s->maybe_checkpoint(t0 + 10, 2);
  EXPECT_EQ(f.snapshots, 1) << "the hour-long interval is not over";
  s->requested(2);
  EXPECT_EQ(f.snapshots, 2) << "the method asked";
  f.version = 3;
  EXPECT_NE(s->write_now(3).find("ckpt-"), std::string::npos);
  EXPECT_EQ(f.checkpoints_on_disk(), 3u);
}

TEST(CheckpointSchedule, EveryMultipleOfTheUpdateIntervalIsCheckpointedWhateverTheClock) {
  ScheduleFixture f;
  auto s = f.schedule(3600, 4);
  const double t0 = system::monotonic_s();
  s->start(t0, 4);  // resumed at update 4
  s->requested(4);
  EXPECT_EQ(f.snapshots, 0) << "the resumed checkpoint holds update 4 already";
  for (uint64_t u = 5; u <= 12; ++u) {
    f.version = u;
    s->maybe_checkpoint(t0, u);
  }
  s->requested(12);
  EXPECT_EQ(f.snapshots, 3) << "update 5 (the first after the start), then 8 and 12";
  EXPECT_EQ(f.checkpoints_on_disk(), 3u);
}

TEST(SkippedUpdates, TwentyInARowStopTheRunAndAnAppliedUpdateStartsTheCountOver) {
  SkippedUpdates s;
  const methods::Metrics skipped{{"loss", NAN}, {methods::kUpdateSkipped, 1}};
  const methods::Metrics applied{{"loss", 1}, {methods::kUpdateSkipped, 0}};
  for (int i = 0; i < 19; ++i) {
    EXPECT_TRUE(s.note(skipped));
    s.stop_if_too_many();
  }
  EXPECT_FALSE(s.note(applied));
  for (int i = 0; i < 19; ++i) EXPECT_TRUE(s.note(skipped));
  EXPECT_NO_THROW(s.stop_if_too_many());
  EXPECT_TRUE(s.note(skipped));
  EXPECT_THROW(s.stop_if_too_many(), std::runtime_error);
  EXPECT_FALSE(s.note({{"loss", 1}})) << "a method without the metric never skips";
}
