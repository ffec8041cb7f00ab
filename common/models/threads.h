#pragma once
// Torch's intra-op threads, set without pulling torch into the caller.

namespace irvic::models {

// One torch and one BLAS thread per process: more measured slower on these
// small networks, and they steal cores from the actors.
void use_single_thread();

}  // namespace irvic::models
