// The learner's shared-memory parameter segment as actors on its host see it.
#include "common/net/shared_parameters.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

namespace irvic::net {
namespace {

std::string unique_run_id() { return "test-" + std::to_string(::getpid()); }

std::vector<float> values_of(uint64_t version, size_t n) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<float>(version * 1000 + i);
  return v;
}

TEST(SharedParametersTest, ReaderSeesEachPublishedVersionInPlaceUntilItsSlotIsReused) {
  const std::string name = shared_parameters_name(unique_run_id(), 1);
  SharedParameterWriter writer(name, 42, 100, 2);
  std::string why;
  auto reader = SharedParameterReader::open(name, 42, 100, &why);
  ASSERT_TRUE(reader) << why;
  EXPECT_FALSE(reader->begin_read(0)) << "nothing published yet";

  const auto v0 = values_of(0, 100), v1 = values_of(1, 100), v2 = values_of(2, 100);
  writer.publish(0, v0.data());
  writer.publish(1, v1.data());
  auto r0 = reader->begin_read(0), r1 = reader->begin_read(1);
  ASSERT_TRUE(r0 && r1);
  EXPECT_EQ(std::vector<float>(r0->values, r0->values + 100), v0);
  EXPECT_EQ(std::vector<float>(r1->values, r1->values + 100), v1);
  EXPECT_TRUE(reader->end_read(*r0));
  EXPECT_FALSE(reader->begin_read(2));

  // Version 2 takes version 0's slot: a read of 0 that began before is
  // told its values changed underneath it, and 0 is gone.
  r0 = reader->begin_read(0);
  ASSERT_TRUE(r0);
  writer.publish(2, v2.data());
  EXPECT_FALSE(reader->end_read(*r0));
  EXPECT_FALSE(reader->begin_read(0));
  EXPECT_TRUE(reader->end_read(*r1)) << "version 1's slot was not touched";
  auto r2 = reader->begin_read(2);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->values[99], v2[99]);
}

TEST(SharedParametersTest, OpeningRefusesAMissingSegmentAnotherLearnersTokenAndTheWrongSize) {
  const std::string name = shared_parameters_name(unique_run_id(), 2);
  std::string why;
  EXPECT_FALSE(SharedParameterReader::open(name, 7, 10, &why));
  EXPECT_NE(why.find("no shared memory"), std::string::npos) << why;

  SharedParameterWriter writer(name, 7, 10, 3);
  EXPECT_FALSE(SharedParameterReader::open(name, 8, 10, &why));
  EXPECT_NE(why.find("another learner"), std::string::npos) << why;
  EXPECT_FALSE(SharedParameterReader::open(name, 7, 11, &why));
  EXPECT_NE(why.find("does not hold 11 values"), std::string::npos) << why;
  EXPECT_TRUE(SharedParameterReader::open(name, 7, 10, &why)) << why;
}

TEST(SharedParametersTest, WriterRemovesItsSegmentAndStaleOnesOfTheSameRunAreRemoved) {
  const std::string run = unique_run_id() + "/odd name";
  const std::string name = shared_parameters_name(run, 3);
  EXPECT_EQ(name.find('/', 1), std::string::npos) << "the run id is sanitized: " << name;
  const std::string file = "/dev/shm" + name;
  {
    SharedParameterWriter writer(name, 1, 10, 2);
    EXPECT_TRUE(std::filesystem::exists(file));
  }
  EXPECT_FALSE(std::filesystem::exists(file));

  // A killed learner leaves its segment; the next learner of the run removes it.
  auto* leftover = new SharedParameterWriter(name, 1, 10, 2);
  EXPECT_THROW(SharedParameterWriter(name, 1, 10, 2), std::runtime_error) << "names are not reused";
  EXPECT_EQ(remove_stale_shared_parameters(run), 1);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_EQ(remove_stale_shared_parameters(run), 0);
  delete leftover;  // its unlink finds nothing left to remove
}

}  // namespace
}  // namespace irvic::net
