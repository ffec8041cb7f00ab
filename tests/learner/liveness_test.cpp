// One stuck or hostile actor cannot hold the run: a credit it does not answer
// is reclaimed and the learner goes on with the actors that work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "actor/actor.h"
#include "common/config/run_config.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "learner/learner.h"

using namespace irvic;

namespace {

// The next message of `kind` for `c`, or an empty envelope after timeout_s.
proto::Envelope next(net::ControlClient& c, proto::Envelope::PayloadCase kind, double timeout_s) {
  net::Received msg;
  proto::Envelope e;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (c.receive(50, msg) && wire::decode_envelope(msg.data, msg.size, "", &e) == wire::DecodeStatus::Ok &&
        e.payload_case() == kind) {
      return e;
    }
  }
  return {};
}

}  // namespace

TEST(Liveness, AnActorThatHoldsACreditAndOnlyHeartbeatsCannotStallTheRun) {
  const std::string run_dir =
      (std::filesystem::temp_directory_path() / ("irvic_liveness_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(run_dir);
  learner::LearnerOptions opt;
  // A batch needs two actors' rollouts; the silent one is never timed out (it heartbeats, 60 s timeout).
  opt.config = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' } "
      "runtime { learner_url: 'inproc://liveness' actor_timeout_s: 60 total_env_steps: 100000000 }",
      "test");
  std::atomic<bool> learner_stop{false}, actor_stop{false};
  opt.run_dir = run_dir;
  opt.stop = &learner_stop;
  opt.progress = false;
  learner::Learner l(opt);
  const std::string endpoint = l.start();
  std::thread learner_thread([&] { l.run(); });

  net::ControlClient silent;
  silent.connect(endpoint);
  proto::Envelope hello = wire::make_envelope("");
  hello.mutable_hello()->set_actor_incarnation(7);
  hello.mutable_hello()->set_num_envs(32);
  silent.send(wire::encode_envelope(hello));
  const proto::Envelope welcome = next(silent, proto::Envelope::kWelcome, 10);
  ASSERT_EQ(welcome.payload_case(), proto::Envelope::kWelcome);
  ASSERT_EQ(next(silent, proto::Envelope::kCredit, 10).payload_case(), proto::Envelope::kCredit)
      << "the silent actor holds a credit";

  actor::ActorOptions a;
  a.learner_url = endpoint;
  a.stop = &actor_stop;
  std::thread actor_thread([&] { actor::Actor(a).run(); });

  uint64_t version = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (version < 5 && std::chrono::steady_clock::now() < until) {
    proto::Envelope beat = wire::make_envelope(welcome.run_id());
    beat.mutable_heartbeat()->set_actor_id(welcome.welcome().actor_id());
    beat.mutable_heartbeat()->set_actor_incarnation(7);
    silent.send(wire::encode_envelope(beat));
    proto::Envelope req = wire::make_envelope("");
    req.mutable_stats_request();
    silent.send(wire::encode_envelope(req));
    const proto::Envelope reply = next(silent, proto::Envelope::kStatsReply, 1);
    if (reply.payload_case() == proto::Envelope::kStatsReply) version = reply.stats_reply().version();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  actor_stop = true;
  actor_thread.join();
  learner_stop = true;
  learner_thread.join();
  std::filesystem::remove_all(run_dir);
  EXPECT_GE(version, 5u) << "the run stalled behind the silent actor's credit";
}
