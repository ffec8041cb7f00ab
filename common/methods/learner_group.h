#pragma once
// The learners of a data-parallel run as a method sees them: sums and a
// broadcast across every rank (learner/data_parallel/ implements them over
// Gloo). Every call is a collective: all ranks make the same calls, with the
// same sizes, in the same order, or the run fails with a timeout.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace irvic::methods {

// A collective that failed: another learner died, stalled past the
// timeout, or never joined.
class LearnerGroupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LearnerGroup {
 public:
  virtual ~LearnerGroup() = default;
  virtual int rank() const = 0;
  virtual int world_size() const = 0;
  // In place: every rank ends with the element-wise sum over the ranks.
  virtual void sum(float* values, int64_t n) = 0;
  virtual void sum(double* values, int64_t n) = 0;
  // Every rank ends with `root`'s bytes.
  virtual void broadcast(std::string& bytes, int root) = 0;
};

}  // namespace irvic::methods
