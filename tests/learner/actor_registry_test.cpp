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
