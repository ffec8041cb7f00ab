#pragma once
// The only code that knows ZeroMQ: the learner's ROUTER and the actors' (and
// irvic-stats') DEALERs, over tcp://, ipc:// or inproc:// alike.
#include <cstdint>
#include <memory>
#include <string>

#include "common/net/curve_keys.h"

namespace irvic::net {

enum class Scheme { Tcp, Ipc, Inproc };

// Throws std::invalid_argument for anything but tcp://host:port (port may be
// * when binding), ipc://path and inproc://name.
Scheme parse_scheme(const std::string& url);

// True for tcp:// on 127.x, localhost or [::1]: a URL other hosts cannot reach.
bool is_loopback(const std::string& url);

// A received message: its bytes stay valid until the next receive.
struct Received {
  std::string peer;  // routing id (ControlServer only)
  const void* data = nullptr;
  size_t size = 0;
};

struct Traffic {
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  uint64_t send_failures = 0;  // peer gone or its queue full: dropped
};

// Connections refused before any message (CURVE servers only).
struct RefusedConnections {
  uint64_t unauthorized_key = 0;  // a CURVE key not on the allow list
  uint64_t failed_handshake = 0;  // no CURVE, or encrypted for another server key
};

class ControlServer {
 public:
  // Messages above `hard_limit_bytes` make ZeroMQ drop the connection.
  explicit ControlServer(uint64_t hard_limit_bytes);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Before bind: only CURVE clients whose public key is on the allow list may
  // connect over tcp:// or ipc:// (inproc:// has no handshake to secure).
  void require_curve(const ServerCurve& curve);
  // Returns the endpoint actually bound (the port resolved when it was *).
  std::string bind(const std::string& url);
  bool receive(int timeout_ms, Received& out);
  // Never blocks; a message to a vanished or saturated peer is dropped and counted.
  bool send(const std::string& peer, const std::string& body);
  const Traffic& traffic() const { return traffic_; }
  RefusedConnections refused() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Traffic traffic_;
};

class ControlClient {
 public:
  ControlClient();
  ~ControlClient();
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;

  // With `curve`, the connection is encrypted and authenticated (tcp://, ipc://).
  void connect(const std::string& url, const ClientCurve* curve = nullptr);
  // Drops the connection and any queued messages (before reconnecting).
  void close();
  bool send(const std::string& body);
  bool receive(int timeout_ms, Received& out);
  // Waits until a message is there to receive; false on timeout.
  bool wait(int timeout_ms);
  const Traffic& traffic() const { return traffic_; }
  // Why the newest security handshake failed ("" when none failed since the
  // last success): a refused key or a CURVE/plain mismatch never delivers a message.
  std::string handshake_failure();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Traffic traffic_;
};

}  // namespace irvic::net
