// An actor facing a scripted learner: it reads parameters from the learner's
// shared memory when it can, once a rollout needs them (a credit), and when a
// notice names a version it cannot read there, it falls back to the socket for
// good instead of sampling with values it could not check.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "actor/actor.h"
#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/net/shared_parameters.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "common/wire/parameters_codec.h"

using namespace irvic;

namespace {

constexpr const char* kRunId = "fallback-test";

class ScriptedLearner {
 public:
  // runtime_extra: more fields of the runtime block the actors are welcomed with.
  explicit ScriptedLearner(const std::string& runtime_extra = "") : server_(1 << 24) {
    config_ = config::parse_run_config(
        "env { name: 'MultiRoom-N2-S4-V3' } runtime { envs_per_actor: 4 heartbeat_interval_s: 0.1 " + runtime_extra +
            " }",
        "test");
    method_ = methods::make_learner_method(config_);
    url_ = server_.bind("inproc://fallback-test");
    shared_ = std::make_unique<net::SharedParameterWriter>(net::shared_parameters_name(kRunId, ::getpid()), 99,
                                                           method_->parameter_count(), 2);
  }

  const std::string& url() const { return url_; }

  // The next message of `kind` from the actor (others are skipped).
  proto::Envelope next(proto::Envelope::PayloadCase kind) {
    net::Received msg;
    proto::Envelope e;
    for (int i = 0; i < 200; ++i) {
      if (!server_.receive(50, msg)) continue;
      peer_ = msg.peer;
      if (wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok && e.payload_case() == kind) {
        return e;
      }
    }
    ADD_FAILURE() << "no message of kind " << kind << " from the actor";
    return e;
  }

  // Whether a message of `kind` arrives within timeout_ms (others are skipped).
  bool poll_for(proto::Envelope::PayloadCase kind, int timeout_ms) {
    net::Received msg;
    proto::Envelope e;
    for (int waited = 0; waited < timeout_ms; waited += 10) {
      if (!server_.receive(10, msg)) continue;
      peer_ = msg.peer;
      if (wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok && e.payload_case() == kind) {
        return true;
      }
    }
    return false;
  }

  void welcome() {
    proto::Envelope e = wire::make_envelope(kRunId);
    auto* w = e.mutable_welcome();
    w->set_actor_id(0);
    *w->mutable_config() = config_;
    wire::encode_parameters(w->mutable_parameters(), 0, method_->model_signature(), method_->parameters(),
                            method_->parameter_count(), {});
    auto* sp = w->mutable_shared_parameters();
    sp->set_name(shared_->name());
    sp->set_token(shared_->token());
    sp->set_floats(shared_->floats());
    server_.send(peer_, wire::encode_envelope(e));
  }

  void notice(uint64_t version) {
    proto::Envelope e = wire::make_envelope(kRunId);
    wire::encode_parameter_notice(e.mutable_parameters(), version, method_->model_signature(), {});
    server_.send(peer_, wire::encode_envelope(e));
  }

  void credit(uint32_t count, uint64_t min_version) {
    proto::Envelope e = wire::make_envelope(kRunId);
    e.mutable_credit()->set_count(count);
    e.mutable_credit()->set_min_version(min_version);
    server_.send(peer_, wire::encode_envelope(e));
  }

  // A message from another run (its run id), which the actor must drop.
  void foreign_heartbeat() {
    proto::Envelope e = wire::make_envelope("another-run");
    e.mutable_heartbeat();
    server_.send(peer_, wire::encode_envelope(e));
  }

  net::SharedParameterWriter& shared() { return *shared_; }
  const float* parameters() const { return method_->parameters(); }

 private:
  net::ControlServer server_;
  proto::RunConfig config_;
  std::unique_ptr<methods::LearnerMethod> method_;
  std::unique_ptr<net::SharedParameterWriter> shared_;
  std::string url_, peer_;
};

TEST(ActorSharedMemoryTest, ReadsNoticesFromTheSegmentAndFallsBackToTheSocketWhenAVersionIsNotThere) {
  ScriptedLearner learner;
  std::atomic<bool> stop{false};
  actor::ActorOptions opt;
  opt.learner_url = learner.url();
  opt.stop = &stop;
  std::thread t([&] { actor::Actor(opt).run(); });

  learner.next(proto::Envelope::kHello);
  learner.welcome();
  const proto::Envelope hb = learner.next(proto::Envelope::kHeartbeat);
  EXPECT_EQ(hb.heartbeat().shared_parameters_token(), learner.shared().token()) << "it opened the segment";

  // A version that is in the segment is taken from there when a credit asks
  // for it: the rollout is sampled with it.
  learner.shared().publish(1, learner.parameters());
  learner.notice(1);
  learner.credit(1, 1);
  EXPECT_EQ(learner.next(proto::Envelope::kRollout).rollout().param_version(), 1u)
      << "version 1 was loaded from shared memory";

  // Version 3 was never written. Without a credit the actor does not read it;
  // with one it says hello again, and after the new welcome it no longer
  // claims the segment.
  learner.notice(3);
  EXPECT_FALSE(learner.poll_for(proto::Envelope::kHello, 300)) << "a notice is read only when a rollout needs it";
  learner.credit(1, 3);
  learner.next(proto::Envelope::kHello);
  learner.welcome();
  const proto::Envelope after = learner.next(proto::Envelope::kHeartbeat);
  EXPECT_FALSE(after.heartbeat().has_shared_parameters_token());
  EXPECT_EQ(after.heartbeat().param_version(), 0u) << "the welcome's parameters, over the socket";

  stop = true;
  t.join();
}

TEST(ActorLiveness, MessagesOfAnotherRunDoNotKeepAnActorFromReconnecting) {
  ScriptedLearner learner("actor_timeout_s: 1");
  std::atomic<bool> stop{false};
  actor::ActorOptions opt;
  opt.learner_url = learner.url();
  opt.stop = &stop;
  std::thread t([&] { actor::Actor(opt).run(); });
  learner.next(proto::Envelope::kHello);
  learner.welcome();
  learner.next(proto::Envelope::kHeartbeat);
  // From here on only another run's messages arrive: after 1 s of silence
  // from its own learner the actor reconnects and says hello again. The
  // deadline is wall time, generous for a loaded CI machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  bool said_hello = false;
  while (!said_hello && std::chrono::steady_clock::now() < deadline) {
    learner.foreign_heartbeat();
    said_hello = learner.poll_for(proto::Envelope::kHello, 100);
  }
  EXPECT_TRUE(said_hello) << "the actor never reconnected";
  stop = true;
  t.join();
}

}  // namespace
