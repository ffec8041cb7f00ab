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
