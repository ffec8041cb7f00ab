#include "common/net/shared_parameters.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace irvic::net {
namespace {

constexpr uint64_t kMagic = 0x31765049'43495652ULL;  // "RVICIPv1"
constexpr uint64_t kNever = std::numeric_limits<uint64_t>::max();
static_assert(std::atomic<uint64_t>::is_always_lock_free, "shared-memory atomics must be lock free");

struct SegmentHeader {
  std::atomic<uint64_t> magic;  // written last: a reader sees all of the header or no magic
  uint64_t token, floats, slots;
  uint64_t pad[4];
};

struct SlotHeader {
  std::atomic<uint64_t> sequence;  // odd while the slot is being written
  std::atomic<uint64_t> version;
  uint64_t pad[6];
};

static_assert(sizeof(SegmentHeader) == 64 && sizeof(SlotHeader) == 64, "cache-line sized headers");

size_t slot_bytes(uint64_t floats) { return (floats * sizeof(float) + 63) / 64 * 64; }
size_t segment_bytes(uint64_t floats, uint64_t slots) {
  return sizeof(SegmentHeader) + slots * sizeof(SlotHeader) + slots * slot_bytes(floats);
}
SlotHeader* slot_header(void* base, int slot) {
  return reinterpret_cast<SlotHeader*>(static_cast<char*>(base) + sizeof(SegmentHeader)) + slot;
}
char* slot_data(void* base, uint64_t floats, uint64_t slots, int slot) {
  return static_cast<char*>(base) + sizeof(SegmentHeader) + slots * sizeof(SlotHeader) + slot * slot_bytes(floats);
}

std::string sanitized(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return out;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

std::string shared_parameters_name(const std::string& run_id, uint64_t incarnation) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(incarnation));
  return "/irvic-" + sanitized(run_id) + "-" + hex;
}

int remove_stale_shared_parameters(const std::string& run_id) {
  const std::string prefix = "irvic-" + sanitized(run_id) + "-";
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string file = entry.path().filename().string();
    if (file.rfind(prefix, 0) == 0 && shm_unlink(("/" + file).c_str()) == 0) ++removed;
  }
  return removed;
}

SharedParameterWriter::SharedParameterWriter(const std::string& name, uint64_t token, uint64_t floats, int slots)
    : name_(name), token_(token), floats_(floats), slots_(slots) {
  if (slots < 1 || floats == 0) throw std::invalid_argument("shared parameters need at least one slot and value");
  bytes_ = segment_bytes(floats, static_cast<uint64_t>(slots));
  const int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  if (fd < 0) throw std::runtime_error("cannot create shared memory " + name + ": " + errno_text());
  // Allocated up front, not just sized: a full /dev/shm then fails here
  // instead of raising SIGBUS at the first write.
  if (const int err = posix_fallocate(fd, 0, static_cast<off_t>(bytes_)); err != 0) {
    close(fd);
    shm_unlink(name.c_str());
    throw std::runtime_error("cannot allocate " + std::to_string(bytes_) + " bytes of shared memory for " + name +
                             ": " + std::strerror(err));
  }
  base_ = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    shm_unlink(name.c_str());
    throw std::runtime_error("cannot map shared memory " + name + ": " + errno_text());
  }
  auto* header = static_cast<SegmentHeader*>(base_);
  header->token = token;
  header->floats = floats;
  header->slots = static_cast<uint64_t>(slots);
  for (int s = 0; s < slots; ++s) slot_header(base_, s)->version.store(kNever, std::memory_order_relaxed);
  header->magic.store(kMagic, std::memory_order_release);
}

SharedParameterWriter::~SharedParameterWriter() {
  if (base_) munmap(base_, bytes_);
  shm_unlink(name_.c_str());
}

void SharedParameterWriter::publish(uint64_t version, const float* values) {
  const int slot = static_cast<int>(version % static_cast<uint64_t>(slots_));
  SlotHeader* h = slot_header(base_, slot);
  const uint64_t s = h->sequence.load(std::memory_order_relaxed);
  h->sequence.store(s + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  h->version.store(version, std::memory_order_relaxed);
  std::memcpy(slot_data(base_, floats_, static_cast<uint64_t>(slots_), slot), values, floats_ * sizeof(float));
  h->sequence.store(s + 2, std::memory_order_release);
}

std::unique_ptr<SharedParameterReader> SharedParameterReader::open(const std::string& name, uint64_t token,
                                                                   uint64_t floats, std::string* why) {
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) {
    *why = "no shared memory " + name + " on this host (" + errno_text() + ")";
    return nullptr;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(SegmentHeader))) {
    close(fd);
    *why = "shared memory " + name + " is too small";
    return nullptr;
  }
  const size_t bytes = static_cast<size_t>(st.st_size);
  void* base = mmap(nullptr, bytes, PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (base == MAP_FAILED) {
    *why = "cannot map shared memory " + name + ": " + errno_text();
    return nullptr;
  }
  const auto* header = static_cast<const SegmentHeader*>(base);
  std::string problem;
  if (header->magic.load(std::memory_order_acquire) != kMagic) {
    problem = "is not an irvic parameter segment";
  } else if (header->token != token) {
    problem = "belongs to another learner";
  } else if (header->floats != floats || header->slots < 1 || header->slots > 1024 ||
             segment_bytes(floats, header->slots) > bytes) {
    problem = "does not hold " + std::to_string(floats) + " values";
  }
  if (!problem.empty()) {
    munmap(base, bytes);
    *why = "shared memory " + name + " " + problem;
    return nullptr;
  }
  std::unique_ptr<SharedParameterReader> r(new SharedParameterReader());
  r->token_ = token;
  r->floats_ = floats;
  r->slots_ = static_cast<int>(header->slots);
  r->bytes_ = bytes;
  r->base_ = base;
  return r;
}

SharedParameterReader::~SharedParameterReader() {
  if (base_) munmap(const_cast<void*>(base_), bytes_);
}

std::optional<SharedParameterReader::Read> SharedParameterReader::begin_read(uint64_t version) const {
  void* base = const_cast<void*>(base_);
  const int slot = static_cast<int>(version % static_cast<uint64_t>(slots_));
  const SlotHeader* h = slot_header(base, slot);
  const uint64_t s = h->sequence.load(std::memory_order_acquire);
  if (s & 1 || h->version.load(std::memory_order_relaxed) != version) return std::nullopt;
  return Read{reinterpret_cast<const float*>(slot_data(base, floats_, static_cast<uint64_t>(slots_), slot)), slot, s};
}

bool SharedParameterReader::end_read(const Read& read) const {
  std::atomic_thread_fence(std::memory_order_acquire);
  return slot_header(const_cast<void*>(base_), read.slot)->sequence.load(std::memory_order_relaxed) == read.sequence;
}

}  // namespace irvic::net
