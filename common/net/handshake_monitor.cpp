#include "common/net/handshake_monitor.h"

#include <atomic>
#include <cstring>

#include "common/net/context.h"

namespace irvic::net {
namespace {

constexpr int kEvents = ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                        ZMQ_EVENT_HANDSHAKE_FAILED_AUTH | ZMQ_EVENT_HANDSHAKE_SUCCEEDED;

std::string monitor_endpoint() {
  static std::atomic<uint64_t> next{0};
  return "inproc://irvic-handshake-monitor-" + std::to_string(next++);
}

std::string describe(uint16_t event, uint32_t value, const std::string& peer, bool uses_curve) {
  switch (event) {
    case ZMQ_EVENT_HANDSHAKE_FAILED_AUTH:
      return "the CURVE key was refused by " + peer + " (status " + std::to_string(value) +
             "): add this side's .pub to the learner's --curve-allow list";
    case ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL:
      if (value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
        return "security mismatch with " + peer +
               ": one side uses CURVE and the other not (pass --curve-key and --learner-key to both, or to neither)";
      }
      if (value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC) {
        return "CURVE handshake with " + peer + " failed: the learner's public key (--learner-key) is not this learner's";
      }
      return "handshake with " + peer + " failed (ZMTP protocol error " + std::to_string(value) + ")";
    default:
      // The peer hung up mid-handshake: a CURVE/plain mismatch or a wrong server key, seen before its reason arrived.
      return "handshake with " + peer + " broke off (" + zmq_strerror(static_cast<int>(value)) + "): " +
             (uses_curve ? "check that --learner-key is this learner's .pub and that the learner uses CURVE"
                         : "the learner may require CURVE (pass --curve-key and --learner-key)");
  }
}

}  // namespace

HandshakeMonitor::HandshakeMonitor(zmq::socket_t& watched, bool uses_curve)
    : watched_(watched), events_(process_context(), zmq::socket_type::pair), uses_curve_(uses_curve) {
  const std::string endpoint = monitor_endpoint();
  if (zmq_socket_monitor(watched_.handle(), endpoint.c_str(), kEvents) != 0) throw zmq::error_t();
  events_.set(zmq::sockopt::linger, 0);
  events_.connect(endpoint);
}

HandshakeMonitor::~HandshakeMonitor() { zmq_socket_monitor(watched_.handle(), nullptr, 0); }

void HandshakeMonitor::poll() {
  zmq::message_t head, address;
  while (events_.recv(head, zmq::recv_flags::dontwait)) {
    if (!head.more() || !events_.recv(address, zmq::recv_flags::dontwait) || head.size() < 6) continue;
    uint16_t event;
    uint32_t value;
    std::memcpy(&event, head.data(), sizeof(event));
    std::memcpy(&value, static_cast<const char*>(head.data()) + 2, sizeof(value));
    if (event == ZMQ_EVENT_HANDSHAKE_SUCCEEDED) {
      last_failure_.clear();
      continue;
    }
    ++failures_;
    if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) ++auth_failures_;
    last_failure_ = describe(event, value, address.to_string(), uses_curve_);
  }
}

}  // namespace irvic::net
