// The actor service hands the learner complete batches: nothing until a
// batch's envs are queued, rollouts sampled too many versions ago dropped as
// "stale", and a skipped update's rollouts counted as dropped.
#include "learner/actor_service.h"

#include <gtest/gtest.h>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "common/wire/rollout_codec.h"

using namespace irvic;

namespace {

class ServiceWithOneActor : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = config::parse_run_config(
        "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 } a2c { batch_envs: 8 rollout_steps: 5 } "
        "runtime { max_policy_lag: 1 envs_per_actor: 4 }",
        "test");
    config::validate(config_);
    method_ = methods::make_learner_method(config_);
    fields_ = rollout::common_fields(3);
    for (auto& f : method_->extra_fields()) fields_.push_back(f);
    learner::ActorServiceOptions o;
    o.config = &config_;
    o.run_id = "service-test";
    o.incarnation = 1;
    o.method = method_.get();
    o.rollout_fields = fields_;
    service_ = std::make_unique<learner::ActorService>(std::move(o));
    client_.connect(service_->bind("inproc://service-test"));
    proto::Envelope hello = wire::make_envelope("");
    hello.mutable_hello()->set_actor_incarnation(42);
    hello.mutable_hello()->set_num_envs(4);
    client_.send(wire::encode_envelope(hello));
    proto::Envelope e;
    for (int i = 0; i < 100 && actor_id_ < 0; ++i) {
      service_->poll(10);
      net::Received msg;
      while (client_.receive(0, msg)) {
        if (wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok &&
            e.payload_case() == proto::Envelope::kWelcome) {
          actor_id_ = e.welcome().actor_id();
        }
      }
    }
    ASSERT_GE(actor_id_, 0) << "no welcome";
    service_->grant_credits();
  }

  // A valid rollout of 4 envs (all zeros) sampled with parameter version `version`.
  void send_rollout(uint64_t version) {
    rollout::Rollout r(fields_, 5, 4);
    proto::Envelope e = wire::make_envelope("service-test");
    wire::encode_rollout(r, e.mutable_rollout());
    e.mutable_rollout()->set_actor_id(actor_id_);
    e.mutable_rollout()->set_actor_incarnation(42);
    e.mutable_rollout()->set_param_version(version);
    e.mutable_rollout()->set_sequence(sequence_++);
    client_.send(wire::encode_envelope(e));
  }
  // Polls until `n` more rollouts were accepted.
  void accept(size_t rollouts_before, size_t n) {
    for (int i = 0; i < 200 && service_->actors().all().begin()->second.rollouts < rollouts_before + n; ++i) {
      service_->poll(5);
    }
  }

  proto::RunConfig config_;
  std::unique_ptr<methods::LearnerMethod> method_;
  std::vector<rollout::FieldSpec> fields_;
  std::unique_ptr<learner::ActorService> service_;
  net::ControlClient client_;
  int actor_id_ = -1;
  uint64_t sequence_ = 0;
};

}  // namespace

TEST_F(ServiceWithOneActor, HandsOutABatchOnlyOnceItsEnvsAreQueuedAndCountsASkippedUpdatesRollouts) {
  send_rollout(0);
  accept(0, 1);
  EXPECT_TRUE(service_->next_batch(0).empty()) << "4 of the batch's 8 envs";
  EXPECT_FALSE(service_->batch_ready());
  send_rollout(0);
  accept(1, 1);
  ASSERT_TRUE(service_->batch_ready());
  const auto parts = service_->next_batch(0);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(service_->next_batch(0).size(), 2u) << "queued until released";
  service_->release_batch(parts.size(), false);
  EXPECT_EQ(service_->dropped_rollouts(), 2u) << "a skipped update's rollouts are dropped";
  EXPECT_FALSE(service_->batch_ready());
}

TEST_F(ServiceWithOneActor, DropsRolloutsOlderThanTheLagAllowsAsStale) {
  service_->set_version(3);
  send_rollout(1);
  send_rollout(2);
  accept(0, 2);
  EXPECT_TRUE(service_->next_batch(3).empty()) << "v1 is 2 versions old, max_policy_lag 1";
  EXPECT_EQ(service_->dropped_rollouts(), 1u);
  send_rollout(3);
  accept(2, 1);
  const auto parts = service_->next_batch(3);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0]->param_version, 2u);
  service_->release_batch(parts.size(), true);
  EXPECT_EQ(service_->dropped_rollouts(), 1u) << "trained on, not dropped";
}
