// The frozen model of a transfer run: the learner loads a pretraining run's
// artifact, serves it to every actor that joins, and nothing changes it while
// actors use it for the bonus.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "actor/actor.h"
#include "common/config/run_config.h"
#include "common/methods/goal/goal_policy_net.h"
#include "common/methods/options/option_nets.h"
#include "common/methods/options/option_schedules.h"
#include "common/models/flat_parameters.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "common/wire/frozen_model_codec.h"
#include "learner/checkpoints.h"
#include "learner/frozen_models.h"
#include "learner/learner.h"

using namespace irvic;
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class FrozenModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() / ("irvic_frozen_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    pretrained_ = root_ + "/pretraining";
    fs::create_directories(pretrained_);
    // A pretraining run as the option learner leaves it: its config and an
    // artifact/ checkpoint (untrained weights do: only frozenness is tested).
    const auto source = config::parse_run_config(
        "name: 'tiny-vic' env { name: 'MultiRoom-N2-S4-V3' max_steps: 30 goal: false doors_open: true "
        "spawn: 'first_room' layouts { fixed: true } } a2c { rollout_steps: 30 } "
        "method { options { hidden: 16 z_dim: 4 } }",
        "test");
    config::save_run_config(source, pretrained_ + "/config.pbtxt");
    const auto& oc = source.method().options();
    models::OptionAgent agent(env::ObservationLayout(3), oc.hidden(), oc.z_dim(), oc.max_options());
    models::FlatParameters flat(*agent);
    wire::CheckpointData d;
    d.run_id = "pretraining";
    d.version = 7;
    d.model_signature = "options:" + flat.signature();
    d.parameters.assign(flat.data(), flat.data() + flat.size());
    methods::OptionCurriculum(oc).save(d.method_state);
    d.config_text = config::to_text(source);
    artifact_file_ = learner::write_checkpoint(pretrained_ + "/artifact", d, 1);
    artifact_parameters_ = d.parameters;
  }
  void TearDown() override { fs::remove_all(root_); }

  proto::RunConfig transfer_config(const std::string& url) const {
    auto cfg = config::parse_run_config(
        "env { name: 'MultiRoom-N2-S4-V3' } a2c { batch_envs: 64 rollout_steps: 5 } "
        "method { goal { bonus { kind: IRVIC kappa: 0.1 } } } "
        "runtime { envs_per_actor: 32 min_actors: 2 total_env_steps: 6400 }",
        "test");
    cfg.mutable_method()->mutable_goal()->mutable_bonus()->set_pretrained_run(pretrained_);
    cfg.mutable_runtime()->set_learner_url(url);
    config::validate(cfg);
    return cfg;
  }

  std::string root_, pretrained_, artifact_file_;
  std::vector<float> artifact_parameters_;
};

}  // namespace

TEST_F(FrozenModelTest, LearnerServesThePretrainingArtifactToActorsThatJoin) {
  learner::LearnerOptions opt;
  opt.config = transfer_config("inproc://frozen-welcome");
  opt.run_dir = root_ + "/transfer";
  std::atomic<bool> stop{false};
  opt.stop = &stop;
  opt.progress = false;
  learner::Learner l(opt);
  const std::string endpoint = l.start();
  std::thread t([&] { l.run(); });
  net::ControlClient client;
  client.connect(endpoint);
  proto::Envelope hello = wire::make_envelope("");
  hello.mutable_hello()->set_actor_incarnation(1);
  hello.mutable_hello()->set_num_envs(32);
  client.send(wire::encode_envelope(hello));
  proto::Envelope e;
  net::Received msg;
  bool welcomed = false;
  for (int i = 0; i < 100 && !welcomed; ++i) {
    if (client.receive(50, msg) && wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok &&
        e.payload_case() == proto::Envelope::kWelcome) {
      welcomed = true;
    }
  }
  stop = true;
  t.join();
  ASSERT_TRUE(welcomed);
  ASSERT_TRUE(e.welcome().has_frozen_model());
  const bonus::FrozenModel served = wire::decode_frozen_model(e.welcome().frozen_model());
  EXPECT_EQ(served.parameters, artifact_parameters_);
  EXPECT_EQ(bonus::frozen_option_count(served), 2) << "the curriculum's K at the artifact";
  EXPECT_EQ(served.source.name(), "tiny-vic");
}

TEST_F(FrozenModelTest, StaysFrozenWhileActorsUseItForTheBonus) {
  const std::string before = read_bytes(artifact_file_);
  learner::LearnerOptions opt;
  opt.config = transfer_config("inproc://frozen-run");
  opt.run_dir = root_ + "/transfer";
  opt.progress = false;
  learner::Learner l(opt);
  const std::string endpoint = l.start();
  std::atomic<bool> actors_stop{false};
  std::vector<std::thread> actors;
  for (int i = 0; i < 2; ++i) {
    actors.emplace_back([&, i] {
      actor::ActorOptions a;
      a.learner_url = endpoint;
      a.actor_id = i;
      a.stop = &actors_stop;
      actor::Actor(a).run();
    });
  }
  ASSERT_EQ(l.run(), 0);
  actors_stop = true;
  for (auto& t : actors) t.join();

  EXPECT_EQ(read_bytes(artifact_file_), before) << "the pretraining artifact is never written";
  const auto reloaded = learner::load_frozen_model(transfer_config("inproc://unused"));
  ASSERT_TRUE(reloaded.has_value());
  EXPECT_EQ(reloaded->parameters, artifact_parameters_);

  // The learner trains the goal policy only: its checkpoint holds no frozen weights.
  std::string path;
  const auto ckpt = learner::load_latest_checkpoint(opt.run_dir + "/checkpoints", &path);
  ASSERT_TRUE(ckpt.has_value());
  models::GoalPolicyNet goal(env::ObservationLayout(3), 128);
  EXPECT_EQ(static_cast<int64_t>(ckpt->parameters.size()), models::FlatParameters(*goal).size());

  // And the actors did use it: the bonus column of the metrics is positive.
  std::ifstream csv(opt.run_dir + "/metrics.csv");
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line)) last = line;
  std::vector<std::string> names, values;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  for (std::stringstream v(last); std::getline(v, line, ',');) values.push_back(line);
  const auto it = std::find(names.begin(), names.end(), "bonus_mean");
  ASSERT_NE(it, names.end());
  EXPECT_GT(std::stod(values[it - names.begin()]), 0.0);
}
