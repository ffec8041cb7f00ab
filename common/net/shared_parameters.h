#pragma once
// Parameter versions through POSIX shared memory, for actors on the learner's
// host: the learner writes each version once into a segment (one memcpy) and
// sends these actors only a small notice, instead of 628 KB per actor through
// serialization, ZeroMQ and the kernel and a parse at the other end.
// Measured on MultiRoom-N2-S4 with 2 actor processes over loopback TCP: the
// learner's median wait for rollouts 2.79 vs 3.06 ms, end to end +3.5%
// (docs/runtime.md, "Runtime throughput").
//
// A segment holds `slots` copies, version v in slot v % slots, each behind a
// sequence lock, so a reader can tell a slot that was rewritten while it read.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace irvic::net {

// "/irvic-<run id>-<incarnation>", with anything but [A-Za-z0-9_-] in the run
// id replaced by '_'.
std::string shared_parameters_name(const std::string& run_id, uint64_t incarnation);

// Removes the segments of earlier learners of this run (a learner killed with
// SIGKILL cannot remove its own). Returns how many it removed.
int remove_stale_shared_parameters(const std::string& run_id);

class SharedParameterWriter {
 public:
  // Creates the segment; throws std::runtime_error saying why when it cannot.
  SharedParameterWriter(const std::string& name, uint64_t token, uint64_t floats, int slots);
  ~SharedParameterWriter();  // unmaps and removes the segment
  SharedParameterWriter(const SharedParameterWriter&) = delete;
  SharedParameterWriter& operator=(const SharedParameterWriter&) = delete;

  // Writes `floats` values as `version`, into slot version % slots.
  void publish(uint64_t version, const float* values);

  const std::string& name() const { return name_; }
  uint64_t token() const { return token_; }
  uint64_t floats() const { return floats_; }

 private:
  std::string name_;
  uint64_t token_, floats_;
  int slots_;
  size_t bytes_ = 0;
  void* base_ = nullptr;
};

class SharedParameterReader {
 public:
  // Opens a segment the learner named; nullptr (and `why`) when it does not
  // exist here (another host), or its token or size is not the expected one.
  static std::unique_ptr<SharedParameterReader> open(const std::string& name, uint64_t token, uint64_t floats,
                                                     std::string* why);
  ~SharedParameterReader();
  SharedParameterReader(const SharedParameterReader&) = delete;
  SharedParameterReader& operator=(const SharedParameterReader&) = delete;

  // Reading version v: begin_read gives its values in place (nullopt when the
  // slot does not hold v, or is being written); after using them, end_read
  // says whether they were stable throughout (false: the slot was rewritten
  // meanwhile and what was read is not v).
  struct Read {
    const float* values;
    int slot;
    uint64_t sequence;
  };
  std::optional<Read> begin_read(uint64_t version) const;
  bool end_read(const Read& read) const;

  uint64_t token() const { return token_; }
  uint64_t floats() const { return floats_; }

 private:
  SharedParameterReader() = default;
  uint64_t token_ = 0, floats_ = 0;
  int slots_ = 0;
  size_t bytes_ = 0;
  const void* base_ = nullptr;
};

}  // namespace irvic::net
