#pragma once
// Torch's intra-op threads, set without pulling torch into the caller.

namespace irvic::models {

// One thread per process: two measured slower on these small networks.
void use_single_thread();

}  // namespace irvic::models
