#pragma once
// glibc malloc tuned for processes that allocate the same large buffers
// (rollouts, parameter messages) over and over.

namespace irvic::system {

// Serve large blocks from the heap and keep freed memory instead of handing
// it back to the kernel: otherwise every 600 KB parameter message and rollout
// is a fresh mmap whose page faults cost more than the copy (measured: 23.1k
// -> 27.9k env steps/s end to end over TCP). Call first thing in main().
void keep_freed_memory_mapped();

}  // namespace irvic::system
