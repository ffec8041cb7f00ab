#include "common/inference/blas_threads.h"

#include <dlfcn.h>

#include <mutex>

namespace irvic::inference {

void use_single_blas_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Looked up, not linked: a reference BLAS has no such call.
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  });
}

}  // namespace irvic::inference
