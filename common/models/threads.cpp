#include "common/models/threads.h"

#include <torch/torch.h>

namespace irvic::models {

void use_single_thread() {
  torch::set_num_threads(1);
  torch::set_num_interop_threads(1);
}

}  // namespace irvic::models
