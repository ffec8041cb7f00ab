#pragma once
// The process's one ZeroMQ context (inproc endpoints only meet within one).
#include <zmq.hpp>

namespace irvic::net {

zmq::context_t& process_context();

}  // namespace irvic::net
