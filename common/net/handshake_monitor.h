#pragma once
// Watches one socket's security handshakes (ZeroMQ's socket monitor), so that
// a refused key or a CURVE/plain mismatch becomes a message instead of silence.
#include <zmq.hpp>

#include <cstdint>
#include <string>

namespace irvic::net {

class HandshakeMonitor {
 public:
  // `uses_curve`: whether the watched side itself uses CURVE (it phrases the advice).
  HandshakeMonitor(zmq::socket_t& watched, bool uses_curve);
  ~HandshakeMonitor();
  HandshakeMonitor(const HandshakeMonitor&) = delete;
  HandshakeMonitor& operator=(const HandshakeMonitor&) = delete;

  // Reads the pending events without blocking.
  void poll();
  uint64_t failures() const { return failures_; }
  uint64_t auth_failures() const { return auth_failures_; }
  // The newest failure since the last successful handshake, in words ("" if none).
  const std::string& last_failure() const { return last_failure_; }

 private:
  zmq::socket_t& watched_;
  zmq::socket_t events_;
  bool uses_curve_;
  uint64_t failures_ = 0, auth_failures_ = 0;
  std::string last_failure_;
};

}  // namespace irvic::net
