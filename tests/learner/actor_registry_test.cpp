// What a peer says about itself reaches logs, irvic-stats and JSON only as printable text.
#include <gtest/gtest.h>

#include "learner/actor_registry.h"

using namespace irvic;

namespace {

bool all_printable_ascii(const std::string& s) {
  for (unsigned char c : s) {
    if (c < 0x20 || c >= 0x7f) return false;
  }
  return true;
}

}  // namespace

TEST(PrintablePeerString, KeepsAnOrdinaryHostnameAsItIs) {
  EXPECT_EQ(learner::printable_peer_string("node-17.cluster.example"), "node-17.cluster.example");
}

TEST(PrintablePeerString, EscapesBytesThatAreNotPrintableAsciiAndTheBackslash) {
  EXPECT_EQ(learner::printable_peer_string(std::string("a\xff\nb\\c\0d", 8)), "a\\xff\\x0ab\\x5cc\\x00d");
}

TEST(PrintablePeerString, ReadsAtMostMaxBytesOfInput) {
  EXPECT_EQ(learner::printable_peer_string(std::string(1000, 'h'), 8), "hhhhhhhh...");
}

TEST(ActorRegistry, StoresAHostnameWithInvalidUtf8AndANewlineAsPrintableText) {
  learner::ActorRegistry registry;
  bool replaced = false;
  const std::string hostile = "\xff\xfe\n[2026-12-17 00:00:00.000] [info] fake line";
  const learner::ActorRecord& a = registry.admit(-1, 1, "peer", 4, hostile, 42, 0.0, &replaced);
  EXPECT_TRUE(all_printable_ascii(a.hostname)) << a.hostname;
  EXPECT_EQ(a.hostname.rfind("\\xff\\xfe\\x0a", 0), 0u) << a.hostname;
}

TEST(ActorRegistry, ReclaimsACreditHeldPastTenTimesTheActorsRolloutTime) {
  learner::ActorRegistry registry;
  bool replaced = false;
  learner::ActorRecord& a = registry.admit(-1, 1, "peer", 4, "host", 1, 0.0, &replaced);
  registry.granted(a, 0.0);
  registry.granted(a, 0.0);
  registry.answered(a, 0.1);  // this actor's rollouts take 0.1 s
  EXPECT_EQ(a.credits, 1u);
  EXPECT_TRUE(registry.reclaim_overdue(4.0, 5.0, 10.0).empty()) << "not before the 5 s floor";
  const auto reclaimed = registry.reclaim_overdue(5.5, 5.0, 10.0);
  ASSERT_EQ(reclaimed.size(), 1u);
  EXPECT_EQ(reclaimed[0].first, a.id);
  EXPECT_DOUBLE_EQ(reclaimed[0].second, 5.5);
  EXPECT_EQ(a.credits, 0u);
  EXPECT_EQ(a.reclaimed_unanswered, 1u);

  // Its late rollout answers the reclaimed credit, not one granted since.
  registry.granted(a, 6.0);
  registry.answered(a, 6.1);
  EXPECT_EQ(a.reclaimed_unanswered, 0u);
  EXPECT_EQ(a.credits, 1u);
}

TEST(ActorRegistry, BeforeItsFirstRolloutAnActorHasTheFirstDeadline) {
  learner::ActorRegistry registry;
  bool replaced = false;
  learner::ActorRecord& a = registry.admit(-1, 1, "peer", 4, "host", 1, 0.0, &replaced);
  registry.granted(a, 0.0);
  EXPECT_TRUE(registry.reclaim_overdue(9.0, 5.0, 10.0).empty()) << "a first rollout may take long (env setup)";
  EXPECT_EQ(registry.reclaim_overdue(10.5, 5.0, 10.0).size(), 1u);
}

namespace {

learner::ActorRecord& join(learner::ActorRegistry& registry, const std::string& peer, int envs) {
  bool replaced = false;
  return registry.admit(-1, 1, peer, envs, "host", 1, 0.0, &replaced);
}

std::vector<int> ids(const std::vector<learner::ActorRecord*>& grants) {
  std::vector<int> out;
  for (const auto* a : grants) out.push_back(a->id);
  return out;
}

}  // namespace

TEST(ActorRegistry, GrantsCreditsRoundRobinUntilTheTargetEnvsAreInFlight) {
  learner::ActorRegistry registry;
  join(registry, "a", 8);
  join(registry, "b", 8);
  join(registry, "c", 8);
  // 16 envs per update, lag 1: 32 envs queued or promised.
  EXPECT_EQ(ids(registry.grant_credits(0, 32, 2, 0.0)), (std::vector<int>{0, 1, 2, 0}));
  EXPECT_TRUE(registry.grant_credits(0, 32, 2, 0.0).empty()) << "the target is met";
  registry.answered(*registry.find(1), 0.1);
  // Actor 1's rollout is now queued (8 envs): the pipeline is full again.
  EXPECT_TRUE(registry.grant_credits(8, 32, 2, 0.1).empty());
  // Once it is trained on, the next credit goes on round the ring from actor 1.
  EXPECT_EQ(ids(registry.grant_credits(0, 32, 2, 0.2)), (std::vector<int>{1}));
}

TEST(ActorRegistry, GrantsNoMoreThanCreditsPerActorAndNoneToAnActorOwingARollout) {
  learner::ActorRegistry registry;
  learner::ActorRecord& a = join(registry, "a", 4);
  learner::ActorRecord& b = join(registry, "b", 4);
  EXPECT_EQ(ids(registry.grant_credits(0, 100, 2, 0.0)), (std::vector<int>{0, 1, 0, 1}));
  EXPECT_TRUE(registry.grant_credits(0, 100, 2, 0.0).empty()) << "each holds credits_per_actor";
  EXPECT_EQ(registry.reclaim_overdue(20.0, 5.0, 10.0).size(), 4u);
  EXPECT_TRUE(registry.grant_credits(0, 100, 2, 20.0).empty()) << "both owe the rollouts of reclaimed credits";
  registry.answered(a, 21.0);
  registry.answered(a, 21.0);
  EXPECT_EQ(ids(registry.grant_credits(0, 100, 2, 21.0)), (std::vector<int>{0, 0}));
  EXPECT_EQ(b.credits, 0u);
}
