// An actor's parameters: only newer versions wait, a pending one is loaded
// when asked, a model that is not the policy's is refused, and a version in
// shared memory loads from the segment or reports that it could not.
#include "actor/parameter_inbox.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/net/shared_parameters.h"
#include "common/wire/parameters_codec.h"

using namespace irvic;

namespace {

struct Fixture {
  proto::RunConfig config = config::parse_run_config("env { name: 'MultiRoom-N2-S4-V3' }", "test");
  std::unique_ptr<methods::LearnerMethod> learner = methods::make_learner_method(config);
  std::unique_ptr<methods::ActorPolicy> policy = methods::make_actor_policy(config, 4, 1);

  proto::Parameters over_socket(uint64_t version, const std::string& signature = "") const {
    proto::Parameters p;
    wire::encode_parameters(&p, version, signature.empty() ? learner->model_signature() : signature,
                            learner->parameters(), learner->parameter_count(), {});
    return p;
  }
  proto::Parameters notice(uint64_t version) const {
    proto::Parameters p;
    wire::encode_parameter_notice(&p, version, learner->model_signature(), {});
    return p;
  }
};

}  // namespace

TEST(ParameterInbox, KeepsOnlyNewerVersionsAndLoadsThePendingOneWhenAsked) {
  Fixture f;
  actor::ParameterInbox inbox;
  ASSERT_TRUE(inbox.load(f.over_socket(3), *f.policy));
  EXPECT_EQ(inbox.loaded_version(), 3u);
  auto older = f.over_socket(2);
  inbox.offer(older);
  EXPECT_EQ(inbox.latest_version(), 3u) << "an older version is not kept";
  auto v5 = f.over_socket(5);
  inbox.offer(v5);
  auto v4 = f.over_socket(4);
  inbox.offer(v4);
  EXPECT_EQ(inbox.latest_version(), 5u);
  EXPECT_EQ(inbox.loaded_version(), 3u) << "loaded only when a rollout needs it";
  uint64_t failed = 0;
  ASSERT_TRUE(inbox.load_pending(*f.policy, &failed));
  EXPECT_EQ(inbox.loaded_version(), 5u);
  EXPECT_TRUE(inbox.load_pending(*f.policy, &failed)) << "nothing pending";
  auto v6 = f.over_socket(6);
  inbox.offer(v6);
  inbox.clear_pending();
  EXPECT_EQ(inbox.latest_version(), 5u);
}

TEST(ParameterInbox, RefusesAnotherModel) {
  Fixture f;
  actor::ParameterInbox inbox;
  EXPECT_THROW(inbox.load(f.over_socket(1, "goal:other-model"), *f.policy), std::runtime_error);
}

TEST(ParameterInbox, ReadsANoticesVersionFromTheSegmentOrSaysItCouldNot) {
  Fixture f;
  actor::ParameterInbox inbox;
  auto notice = f.notice(7);
  inbox.offer(notice);
  uint64_t failed = 0;
  EXPECT_FALSE(inbox.load_pending(*f.policy, &failed)) << "no segment open";
  EXPECT_EQ(failed, 7u);

  const std::string name = net::shared_parameters_name("inbox-test", ::getpid());
  net::SharedParameterWriter writer(name, 42, f.learner->parameter_count(), 2);
  writer.publish(8, f.learner->parameters());
  proto::Welcome w;
  w.mutable_shared_parameters()->set_name(name);
  w.mutable_shared_parameters()->set_token(42);
  w.mutable_shared_parameters()->set_floats(f.learner->parameter_count());
  inbox.open_shared(w, true, "test");
  ASSERT_EQ(inbox.shared_token(), std::optional<uint64_t>(42));
  EXPECT_TRUE(inbox.load(f.notice(8), *f.policy));
  EXPECT_EQ(inbox.loaded_version(), 8u);
  EXPECT_FALSE(inbox.load(f.notice(9), *f.policy)) << "the segment does not hold v9";
  inbox.stop_shared();
  EXPECT_FALSE(inbox.shared_token());
  inbox.open_shared(w, true, "test");
  EXPECT_FALSE(inbox.shared_token()) << "closed for good after a failed read";
}
