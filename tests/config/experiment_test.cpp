// The committed experiment manifest is sound, and each kind of mistake in one
// is named.
#include "common/config/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "common/config/config_error.h"

using namespace irvic;

namespace {

const std::string kRoot = IRVIC_SOURCE_DIR;

proto::Experiment committed() { return config::load_experiment(kRoot + "/configs/experiments/paper.pbtxt"); }

bool mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const auto& p : problems) {
    if (p.find(what) != std::string::npos) return true;
  }
  return false;
}

proto::TransferMethod& method(proto::Experiment& e, const std::string& key) {
  for (auto& m : *e.mutable_transfer_method()) {
    if (m.key() == key) return m;
  }
  throw std::runtime_error("no method " + key);
}

}  // namespace

TEST(ExperimentTest, TheCommittedManifestIsSound) {
  const auto e = committed();
  const auto problems = config::experiment_problems(e, kRoot);
  for (const auto& p : problems) ADD_FAILURE() << p;
  EXPECT_EQ(e.transfer_env_size(), 3);
  EXPECT_EQ(e.transfer_method_size(), 8);
  EXPECT_EQ(std::count_if(e.transfer_method().begin(), e.transfer_method().end(),
                          [](const proto::TransferMethod& m) { return m.supplementary(); }),
            1) << "the paper's 7 methods and the DIAYN row at IR-VIC's encoder sizes";
  EXPECT_EQ(e.seeds(), 10);
}

TEST(ExperimentTest, AnUnknownEnvAMissingEnvAndAMissingEncoderAreNamed) {
  auto e = committed();
  method(e, "count").mutable_env(0)->set_env("n9s9");
  method(e, "irvic").mutable_env(0)->clear_encoder();
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "'count' on 'n9s9': no transfer env has that key"));
  EXPECT_TRUE(mentions(problems, "'count' has no entry for transfer env 'n3s4'"));
  EXPECT_TRUE(mentions(problems, "'irvic' on 'n3s4': a IRVIC bonus needs an encoder"));
}

TEST(ExperimentTest, AnEncoderOfTheWrongMethodOrNoRunIsNamed) {
  auto e = committed();
  method(e, "diayn").mutable_env(0)->set_encoder("multiroom-n2s6-irvic-b1e-2");
  method(e, "infobot").mutable_env(0)->set_encoder("no-such-run");
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "encoder 'multiroom-n2s6-irvic-b1e-2' is not a DIAYN pretraining run"));
  EXPECT_TRUE(mentions(problems, "encoder 'no-such-run' is no pretraining run of this manifest"));
}

TEST(ExperimentTest, StatisticsOnAnUnknownEnvOrMethodOrWithABadAlphaAreNamed) {
  auto e = committed();
  ASSERT_TRUE(e.has_statistics());
  EXPECT_TRUE(config::experiment_problems(e, kRoot).empty());
  e.mutable_statistics()->set_env("n9s9");
  e.mutable_statistics()->set_method("nobody");
  e.mutable_statistics()->set_alpha(1.5);
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "statistics: no transfer env has key 'n9s9'"));
  EXPECT_TRUE(mentions(problems, "statistics: no transfer method has key 'nobody'"));
  EXPECT_TRUE(mentions(problems, "statistics: alpha must be in (0, 1)"));
}

TEST(ExperimentTest, AKappaSelectionWithAnUnknownMethodAWrongEncoderOrNoKappaIsNamed) {
  auto e = committed();
  ASSERT_GE(e.kappa_selection_size(), 1);
  auto* k = e.add_kappa_selection();
  k->set_name("bad");
  k->set_method("nobody");
  k->set_env("n6s25");
  k->add_seed(11);
  auto* wrong = e.add_kappa_selection();
  wrong->set_name("wrong-encoder");
  wrong->set_method("diayn");
  wrong->set_env("n6s25");
  wrong->set_encoder("multiroom-n2s10-irvic-b1e-2-h128-orth");
  wrong->add_kappa(-1);
  wrong->add_seed(11);
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "kappa_selection 'bad': no transfer method has key 'nobody'"));
  EXPECT_TRUE(mentions(problems, "kappa_selection 'bad' has no kappa to choose from"));
  EXPECT_TRUE(mentions(problems, "kappa_selection 'wrong-encoder': encoder 'multiroom-n2s10-irvic-b1e-2-h128-orth' is "
                                 "not a DIAYN pretraining run"));
  EXPECT_TRUE(mentions(problems, "kappa_selection 'wrong-encoder': kappa -1"));
  EXPECT_EQ(problems.size(), 4u) << "the committed selections are sound";
}

TEST(ExperimentTest, AnEarlierTableWithAnUnknownEnvOrNoArchivedJobsIsNamed) {
  auto e = committed();
  ASSERT_GE(e.earlier_table1_size(), 1);
  auto* t = e.add_earlier_table1();
  t->set_name("never-run");
  t->add_env("n9s9");
  *e.add_earlier_table1() = e.earlier_table1(0);
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "earlier_table1 'never-run': no transfer env has key 'n9s9'"));
  EXPECT_TRUE(mentions(problems, "earlier_table1 'never-run': its jobs are not archived in results/jobs/never-run"));
  EXPECT_TRUE(mentions(problems, "earlier_table1 '" + e.earlier_table1(0).name() + "' is listed twice"));
  EXPECT_EQ(problems.size(), 3u) << "the committed earlier tables are sound";
}

TEST(ExperimentTest, ABetaSweepChoosingKappaOnAReportedSeedOrByABadFactorIsNamed) {
  auto e = committed();
  ASSERT_GE(e.beta_sweep().kappa_seed_size(), 1);
  auto& sweep = *e.mutable_beta_sweep();
  sweep.add_kappa_seed(2);
  sweep.add_kappa_factor(0);
  auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "beta_sweep: kappa_seed 2 is one of the reported seeds 1..3"));
  EXPECT_TRUE(mentions(problems, "beta_sweep: kappa_factor 0.000000 is not > 0"));
  EXPECT_EQ(problems.size(), 2u) << "the committed sweep is sound";
  sweep.clear_kappa_seed();
  problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "beta_sweep: kappa_factor without a kappa_seed to choose on"));
}

TEST(ExperimentTest, ASupplementaryRowMayRunOnSomeEnvsButNotOnNoneNorBeTheTestedMethod) {
  auto e = committed();
  auto* row = e.add_transfer_method();
  row->set_key("diayn-other");
  row->set_label("DIAYN (128/128)");
  row->set_bonus(proto::BonusConfig::DIAYN);
  row->set_supplementary(true);
  auto* on = row->add_env();
  on->set_env("n6s25");
  on->set_kappa(0.1);
  on->set_encoder("multiroom-n2s10-diayn-h128-orth");
  EXPECT_TRUE(config::experiment_problems(e, kRoot).empty()) << "one env is enough for a supplementary row";
  row->clear_env();
  e.mutable_statistics()->set_method("diayn-other");
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "transfer method 'diayn-other' runs on no transfer env"));
  EXPECT_TRUE(mentions(problems, "statistics: 'diayn-other' is a supplementary row, outside the tests' family"));
  EXPECT_EQ(problems.size(), 2u);
}

TEST(ExperimentTest, AConfirmatorySeedThatWasExploredOrTunedOnIsNamed) {
  auto e = committed();
  ASSERT_EQ(e.confirmatory_seed_size(), 10);
  e.add_confirmatory_seed(3);
  e.add_confirmatory_seed(11);
  e.add_confirmatory_seed(e.confirmatory_seed(0));
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "confirmatory_seed 3 is an exploratory seed (1..10)"));
  EXPECT_TRUE(mentions(problems, "confirmatory_seed 11 is a tuning seed of a kappa selection or the beta sweep"));
  EXPECT_TRUE(mentions(problems, "confirmatory_seed 201 is listed twice"));
  EXPECT_EQ(problems.size(), 3u) << "the committed seeds are sound";
}

TEST(ExperimentTest, ABadOverrideOrConfigPathIsNamed) {
  auto e = committed();
  e.mutable_pretraining(0)->add_set("method.options.no_such_field=1");
  e.mutable_transfer_env(0)->set_config("configs/transfer/missing.pbtxt");
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "no_such_field"));
  EXPECT_TRUE(mentions(problems, "missing.pbtxt"));
}

TEST(ExperimentTest, BetaSweepNamesAreTheSweepConfigAtThatBeta) {
  const auto e = committed();
  const auto listed = config::find_pretraining(e, "multiroom-n2s10-irvic-b1e-2");
  ASSERT_TRUE(listed);
  EXPECT_EQ(listed->set_size(), 0) << "a listed run is taken as listed";
  const auto swept = config::find_pretraining(e, "multiroom-n2s10-irvic-h128-b1e-4");
  ASSERT_TRUE(swept);
  EXPECT_EQ(swept->config(), "configs/irvic_multiroom_n2s10.pbtxt");
  ASSERT_GE(swept->set_size(), 1);
  EXPECT_EQ(swept->set(swept->set_size() - 1), "method.options.beta=1e-4") << "the beta comes last, over the sweep's sets";
  EXPECT_FALSE(config::find_pretraining(e, "multiroom-n2s10-irvic-h128-bhigh"));
  EXPECT_FALSE(config::find_pretraining(e, "fourrooms-vic"));
}

TEST(ExperimentTest, ASweepPointThatTrainsWhatAListedRunTrainsIsThatRun) {
  const auto e = committed();
  const auto table_point = config::find_pretraining(e, "multiroom-n2s10-irvic-h128-b1e-2");
  ASSERT_TRUE(table_point);
  const auto same = config::listed_run_training_the_same(e, *table_point, kRoot);
  ASSERT_TRUE(same) << "the sweep at beta 1e-2 trains Table 1's N6S25 encoder";
  EXPECT_EQ(same->name(), "multiroom-n2s10-irvic-b1e-2-h128-orth");
  const auto other_point = config::find_pretraining(e, "multiroom-n2s10-irvic-h128-b1e-4");
  ASSERT_TRUE(other_point);
  EXPECT_FALSE(config::listed_run_training_the_same(e, *other_point, kRoot)) << "no listed run has beta 1e-4 at 128";
  const auto listed = config::find_pretraining(e, "multiroom-n2s10-irvic-b1e-2");
  ASSERT_TRUE(listed);
  EXPECT_FALSE(config::listed_run_training_the_same(e, *listed, kRoot)) << "a listed run stands for itself";
}

TEST(ExperimentTest, AStudyOnABaseHasTheBasesEntriesAndItsOwn) {
  const auto e = config::load_experiment(kRoot + "/configs/experiments/ablation.pbtxt");
  EXPECT_FALSE(e.has_base()) << "the base is merged in";
  EXPECT_EQ(e.transfer_env_size(), committed().transfer_env_size());
  EXPECT_EQ(e.transfer_method_size(), committed().transfer_method_size());
  ASSERT_TRUE(e.has_ablation());
  EXPECT_EQ(e.ablation().difference(0).key(), "D1") << "in transfer_gap.md's ranking";
  for (const auto& p : config::experiment_problems(e, kRoot)) ADD_FAILURE() << p;
}

TEST(ExperimentTest, AMissingOrCircularBaseIsNamed) {
  const std::string dir = ::testing::TempDir();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::FILE* f = std::fopen((dir + "/" + name).c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  };
  write("a.pbtxt", "base: \"b.pbtxt\"\n");
  write("b.pbtxt", "base: \"a.pbtxt\"\n");
  write("c.pbtxt", "base: \"no-such.pbtxt\"\n");
  EXPECT_THROW(config::load_experiment(dir + "/a.pbtxt"), config::ConfigError);
  try {
    config::load_experiment(dir + "/c.pbtxt");
    ADD_FAILURE() << "a missing base loaded";
  } catch (const std::exception& ex) {
    EXPECT_NE(std::string(ex.what()).find("no-such.pbtxt"), std::string::npos) << ex.what();
  }
}

TEST(ExperimentTest, AnAblationWithABadEnvKeyOrOverrideIsNamed) {
  auto e = config::load_experiment(kRoot + "/configs/experiments/ablation.pbtxt");
  e.mutable_ablation()->set_method("no-such-method");
  auto* d = e.mutable_ablation()->mutable_difference(0);
  d->mutable_ours(0)->add_set("a2c.no_such_field=1");
  d->add_theirs()->set_env("n9s9");
  e.mutable_ablation()->add_difference()->set_key("D1");
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "ablation: no transfer method has key 'no-such-method'"));
  EXPECT_TRUE(mentions(problems, "ablation difference 'D1', ours on n3s4"));
  EXPECT_TRUE(mentions(problems, "no_such_field"));
  EXPECT_TRUE(mentions(problems, "no transfer env has key 'n9s9'"));
  EXPECT_TRUE(mentions(problems, "ablation difference 'D1' is listed twice"));
}

TEST(ExperimentTest, AComparisonWithUnevenActorsOrABadVariantIsNamed) {
  auto e = config::load_experiment(kRoot + "/configs/experiments/comparisons.pbtxt");
  for (const auto& p : config::experiment_problems(e, kRoot)) ADD_FAILURE() << p;
  auto& c = *e.mutable_comparison(0);
  c.mutable_variant(0)->set_learners(2);
  c.mutable_variant(0)->set_actors(3);
  c.mutable_variant(1)->add_set("runtime.max_policy_lag=-1");
  c.clear_seed();
  const auto problems = config::experiment_problems(e, kRoot);
  EXPECT_TRUE(mentions(problems, "actors (3) must be a positive multiple of learners (2)"));
  EXPECT_TRUE(mentions(problems, "variant 'lag1-vtrace'"));
  EXPECT_TRUE(mentions(problems, "comparison 'lag-n2s4' has no seed"));
}
