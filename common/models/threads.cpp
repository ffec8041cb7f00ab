#include "common/models/threads.h"

#include <torch/torch.h>

#include <mutex>

#include "common/inference/blas_threads.h"

namespace irvic::models {

void use_single_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    torch::set_num_threads(1);
    torch::set_num_interop_threads(1);
    // Debian's libtorch runs on OpenBLAS, whose own thread pool ignores
    // torch's setting.
    inference::use_single_blas_thread();
  });
}

}  // namespace irvic::models
