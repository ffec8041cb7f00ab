#pragma once
// The only code that knows ZeroMQ: the learner's ROUTER and the actors' (and
// irvic-stats') DEALERs, over tcp://, ipc:// or inproc:// alike.
#include <cstdint>
#include <memory>
#include <string>

namespace irvic::net {

enum class Scheme { Tcp, Ipc, Inproc };

// Throws std::invalid_argument for anything but tcp://host:port (port may be
// * when binding), ipc://path and inproc://name.
Scheme parse_scheme(const std::string& url);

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

class ControlServer {
 public:
  // Messages above `hard_limit_bytes` make ZeroMQ drop the connection.
  explicit ControlServer(uint64_t hard_limit_bytes);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Returns the endpoint actually bound (the port resolved when it was *).
  std::string bind(const std::string& url);
  bool receive(int timeout_ms, Received& out);
  // Never blocks; a message to a vanished or saturated peer is dropped and counted.
  bool send(const std::string& peer, const std::string& body);
  const Traffic& traffic() const { return traffic_; }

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

  void connect(const std::string& url);
  // Drops the connection and any queued messages (before reconnecting).
  void close();
  bool send(const std::string& body);
  bool receive(int timeout_ms, Received& out);
  // Waits until a message is there to receive; false on timeout.
  bool wait(int timeout_ms);
  const Traffic& traffic() const { return traffic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Traffic traffic_;
};

}  // namespace irvic::net
