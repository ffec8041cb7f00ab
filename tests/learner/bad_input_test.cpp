// Bad network input is counted and dropped, never a crash, never applied.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <thread>

#include "common/config/run_config.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "common/wire/rollout_codec.h"
#include "learner/learner.h"

using namespace irvic;

namespace {

class LearnerUnderAttack : public ::testing::Test {
 protected:
  void SetUp() override {
    run_dir_ = (std::filesystem::temp_directory_path() / ("irvic_bad_input_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(run_dir_);
    auto cfg = config::parse_run_config(
        "env { name: 'MultiRoom-N2-S4-V3' } runtime { learner_url: 'inproc://bad-input' max_message_bytes: 65536 "
        "max_actors: 2 " + extra_runtime() + " }",
        "test");
    learner::LearnerOptions opt;
    opt.config = cfg;
    opt.run_dir = run_dir_;
    opt.stop = &stop_;
    opt.progress = false;
    learner_ = std::make_unique<learner::Learner>(opt);
    endpoint_ = learner_->start();
    thread_ = std::thread([this] { learner_->run(); });
    client_.connect(endpoint_);
  }
  virtual std::string extra_runtime() const { return ""; }
  void TearDown() override {
    stop_ = true;
    thread_.join();
    std::filesystem::remove_all(run_dir_);
  }

  // The next message of the given kind (skipping credits and the like).
  proto::Envelope receive(proto::Envelope::PayloadCase kind, net::ControlClient& c) {
    net::Received msg;
    proto::Envelope e;
    for (int i = 0; i < 200; ++i) {
      if (!c.receive(50, msg)) continue;
      if (wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok && e.payload_case() == kind) {
        return e;
      }
    }
    ADD_FAILURE() << "no message of kind " << kind;
    return e;
  }

  // The welcomes client_ receives in about 400 ms.
  int welcomes_within_400ms() {
    int welcomes = 0;
    net::Received msg;
    proto::Envelope e;
    for (int i = 0; i < 20; ++i) {
      while (client_.receive(20, msg)) {
        if (wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok &&
            e.payload_case() == proto::Envelope::kWelcome) {
          ++welcomes;
        }
      }
    }
    return welcomes;
  }

  proto::StatsReply stats() {
    proto::Envelope req = wire::make_envelope("");
    req.mutable_stats_request();
    client_.send(wire::encode_envelope(req));
    return receive(proto::Envelope::kStatsReply, client_).stats_reply();
  }

  static uint64_t counter(const google::protobuf::RepeatedPtrField<proto::CounterValue>& cs, const std::string& n) {
    for (const auto& c : cs) {
      if (c.name() == n) return c.value();
    }
    return 0;
  }

  proto::Envelope rollout_envelope(const std::string& run_id, int actor_id, uint64_t incarnation) {
    auto specs = rollout::common_fields(3);
    specs.push_back({"h0", rollout::ElementType::F32, rollout::Axis::Envs, {128}, rollout::ValueCheck::Finite});
    specs.push_back({"exploration_bonus", rollout::ElementType::F32, rollout::Axis::Steps, {}, rollout::ValueCheck::Finite});
    specs.push_back({"starts_episode", rollout::ElementType::U8, rollout::Axis::Envs, {}, rollout::ValueCheck::Flag});
    rollout::Rollout r(specs, 5, 4);
    proto::Envelope e = wire::make_envelope(run_id);
    wire::encode_rollout(r, e.mutable_rollout());
    e.mutable_rollout()->set_actor_id(actor_id);
    e.mutable_rollout()->set_actor_incarnation(incarnation);
    return e;
  }

  static proto::Tensor& tensor(proto::Envelope& e, const std::string& name) {
    for (auto& t : *e.mutable_rollout()->mutable_tensors()) {
      if (t.name() == name) return *t.mutable_tensor();
    }
    throw std::out_of_range(name);
  }

  std::atomic<bool> stop_{false};
  std::string run_dir_, endpoint_;
  std::unique_ptr<learner::Learner> learner_;
  std::thread thread_;
  net::ControlClient client_;
};

}  // namespace

TEST_F(LearnerUnderAttack, EveryBadMessageIsCountedByReasonAndNothingIsApplied) {
  proto::Envelope hello = wire::make_envelope("");
  hello.mutable_hello()->set_actor_incarnation(42);
  hello.mutable_hello()->set_num_envs(4);
  client_.send(wire::encode_envelope(hello));
  const proto::Envelope welcome = receive(proto::Envelope::kWelcome, client_);
  const std::string run_id = welcome.run_id();
  const int id = welcome.welcome().actor_id();
  ASSERT_FALSE(run_id.empty());

  client_.send("\xff\xfe\xfd garbage");
  const std::string whole = wire::encode_envelope(rollout_envelope(run_id, id, 42));
  client_.send(whole.substr(0, whole.size() - 10));  // truncated
  proto::Envelope v9 = wire::make_envelope(run_id);
  v9.set_protocol_version(9);
  v9.mutable_heartbeat();
  client_.send(wire::encode_envelope(v9));
  client_.send(wire::encode_envelope(wire::make_envelope(run_id)));  // no payload
  client_.send(std::string(70000, 'x'));                             // over max_message_bytes
  proto::Envelope other_run = wire::make_envelope("another-run");
  other_run.mutable_heartbeat()->set_actor_id(id);
  client_.send(wire::encode_envelope(other_run));

  net::ControlClient stranger;
  stranger.connect(endpoint_);
  for (int i = 0; i < 20 && !stranger.send(wire::encode_envelope(rollout_envelope(run_id, 7, 1))); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(receive(proto::Envelope::kReject, stranger).reject().reason(), "unknown actor: say hello");

  proto::Envelope nan = rollout_envelope(run_id, id, 42);
  const float not_a_number = NAN;
  tensor(nan, "rewards").mutable_data()->replace(0, 4, reinterpret_cast<const char*>(&not_a_number), 4);
  client_.send(wire::encode_envelope(nan));
  // Finite but outside what a correct actor sends: a reward of 3e38 would make the loss infinite.
  proto::Envelope huge = rollout_envelope(run_id, id, 42);
  const float extreme = 3e38f;
  tensor(huge, "rewards").mutable_data()->replace(0, 4, reinterpret_cast<const char*>(&extreme), 4);
  client_.send(wire::encode_envelope(huge));
  proto::Envelope positive_logp = rollout_envelope(run_id, id, 42);
  const float five = 5.0f;
  tensor(positive_logp, "behaviour_logp").mutable_data()->replace(0, 4, reinterpret_cast<const char*>(&five), 4);
  client_.send(wire::encode_envelope(positive_logp));
  proto::Envelope shape = rollout_envelope(run_id, id, 42);
  tensor(shape, "h0").set_shape(1, 64);
  client_.send(wire::encode_envelope(shape));
  proto::Envelope action = rollout_envelope(run_id, id, 42);
  (*tensor(action, "actions").mutable_data())[3] = 9;
  client_.send(wire::encode_envelope(action));
  proto::Envelope future = rollout_envelope(run_id, id, 42);
  future.mutable_rollout()->set_param_version(1000);
  client_.send(wire::encode_envelope(future));
  client_.send(wire::encode_envelope(rollout_envelope(run_id, id, 42)));  // the one good rollout
  client_.send(wire::encode_envelope(rollout_envelope(run_id, id, 42)));  // and that one again

  proto::StatsReply s = stats();
  for (int i = 0; i < 50 && s.queue_depth() < 1; ++i) s = stats();
  for (const char* reason : {"undecodable", "wrong_version", "empty_payload", "oversized", "wrong_run_id",
                             "unknown_actor", "non_finite", "bad_shape", "bad_value", "future_version",
                             "repeated_rollout"}) {
    EXPECT_EQ(counter(s.rejected(), reason), reason == std::string("undecodable") ? 2u : 1u) << reason;
  }
  EXPECT_EQ(counter(s.rejected(), "out_of_range"), 2u);
  EXPECT_EQ(s.version(), 0u) << "nothing may have been trained on";
  EXPECT_EQ(s.queue_depth(), 1u) << "only the good rollout is queued";
  ASSERT_EQ(s.actors_size(), 1);
  EXPECT_EQ(s.actors(0).rollouts(), 1u);
}

// Each welcome carries the parameters: a peer repeating its hello must not
// make the learner queue one per hello.
TEST_F(LearnerUnderAttack, AHelloFloodFromOneSocketGetsOneWelcomeASecond) {
  proto::Envelope hello = wire::make_envelope("");
  hello.mutable_hello()->set_actor_incarnation(5);
  hello.mutable_hello()->set_num_envs(4);
  for (int i = 0; i < 70; ++i) client_.send(wire::encode_envelope(hello));
  EXPECT_EQ(welcomes_within_400ms(), 1);
  const proto::StatsReply s = stats();
  EXPECT_EQ(counter(s.rejected(), "repeated_hello"), 69u);
  EXPECT_EQ(s.actors_size(), 1);
}

// runtime.max_actors bounds the registry: a new peer beyond it is refused for
// good (a fatal reject ends the actor), the actors already in keep their place.
TEST_F(LearnerUnderAttack, ANewActorBeyondMaxActorsIsRefusedWithAFatalReject) {
  net::ControlClient second, third;
  second.connect(endpoint_);
  third.connect(endpoint_);
  std::vector<net::ControlClient*> clients = {&client_, &second, &third};
  for (size_t i = 0; i < clients.size(); ++i) {
    proto::Envelope hello = wire::make_envelope("");
    hello.mutable_hello()->set_actor_incarnation(100 + i);
    hello.mutable_hello()->set_num_envs(4);
    clients[i]->send(wire::encode_envelope(hello));
    if (i < 2) receive(proto::Envelope::kWelcome, *clients[i]);
  }
  const proto::Envelope reject = receive(proto::Envelope::kReject, third);
  EXPECT_EQ(reject.reject().reason().rfind("fatal: ", 0), 0u) << reject.reject().reason();
  EXPECT_NE(reject.reject().reason().find("runtime.max_actors"), std::string::npos) << reject.reject().reason();
  const proto::StatsReply s = stats();
  EXPECT_EQ(counter(s.rejected(), "too_many_actors"), 1u);
  EXPECT_EQ(s.actors_size(), 2);
}

// The same socket naming a new incarnation with every hello is one peer: it
// still gets one welcome, not one per incarnation.
TEST_F(LearnerUnderAttack, AHelloFloodWithANewIncarnationEachTimeGetsOneWelcome) {
  for (int i = 0; i < 70; ++i) {
    proto::Envelope hello = wire::make_envelope("");
    hello.mutable_hello()->set_actor_incarnation(1000 + i);
    hello.mutable_hello()->set_num_envs(4);
    client_.send(wire::encode_envelope(hello));
  }
  EXPECT_EQ(welcomes_within_400ms(), 1);
  const proto::StatsReply s = stats();
  EXPECT_EQ(counter(s.rejected(), "repeated_hello"), 69u);
  EXPECT_EQ(s.actors_size(), 1);
}

class LearnerUnderHelloFlood : public LearnerUnderAttack {
 protected:
  std::string extra_runtime() const override { return "max_pending_actors: 1"; }
};

// Welcomes in flight are bounded: while one welcomed actor has not answered,
// a new socket's hello is turned away for now (not for good), and admitted
// once the first one answers.
TEST_F(LearnerUnderHelloFlood, ANewActorWaitsWhileMaxPendingActorsHaveNotAnsweredTheirWelcome) {
  net::ControlClient second;
  second.connect(endpoint_);
  proto::Envelope hello = wire::make_envelope("");
  hello.mutable_hello()->set_actor_incarnation(7);
  hello.mutable_hello()->set_num_envs(4);
  client_.send(wire::encode_envelope(hello));
  const proto::Welcome welcome = receive(proto::Envelope::kWelcome, client_).welcome();

  hello.mutable_hello()->set_actor_incarnation(8);
  second.send(wire::encode_envelope(hello));
  const proto::Envelope busy = receive(proto::Envelope::kReject, second);
  EXPECT_EQ(busy.reject().reason().rfind("busy: ", 0), 0u) << busy.reject().reason();
  EXPECT_NE(busy.reject().reason().find("runtime.max_pending_actors"), std::string::npos) << busy.reject().reason();

  proto::Envelope beat = wire::make_envelope(busy.run_id());
  beat.mutable_heartbeat()->set_actor_id(welcome.actor_id());
  beat.mutable_heartbeat()->set_actor_incarnation(welcome.actor_incarnation());
  client_.send(wire::encode_envelope(beat));
  receive(proto::Envelope::kHeartbeat, client_);  // answered: no longer pending
  second.send(wire::encode_envelope(hello));
  receive(proto::Envelope::kWelcome, second);
  const proto::StatsReply s = stats();
  EXPECT_EQ(counter(s.rejected(), "pending_limit"), 1u);
  EXPECT_EQ(s.actors_size(), 2);
}
