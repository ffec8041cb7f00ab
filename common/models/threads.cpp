#include "common/models/threads.h"

#include <dlfcn.h>
#include <torch/torch.h>

#include <mutex>

namespace irvic::models {

void use_single_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    torch::set_num_threads(1);
    torch::set_num_interop_threads(1);
    // Debian's libtorch runs on OpenBLAS, whose own thread pool ignores
    // torch's setting; its spinning threads took the other core from the
    // actors (measured 16.7k vs 23.4k env steps/s end to end).
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  });
}

}  // namespace irvic::models
