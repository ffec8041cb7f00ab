#include "common/net/context.h"

namespace irvic::net {

zmq::context_t& process_context() {
  static zmq::context_t ctx(1);
  return ctx;
}

}  // namespace irvic::net
