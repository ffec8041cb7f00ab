#include "common/net/sockets.h"

#include <cerrno>
#include <regex>
#include <stdexcept>
#include <zmq.hpp>

#include "common/net/context.h"
#include "common/net/handshake_monitor.h"
#include "common/net/zap_authenticator.h"

namespace irvic::net {
namespace {

const std::regex kTcp(R"(tcp://([^:/]+|\[[0-9a-fA-F:]+\]):(\d+|\*))");

void set_common(zmq::socket_t& s) {
  s.set(zmq::sockopt::linger, 0);
}

// zmq::poll, with a signal arriving (EINTR) read as a timeout so that the
// caller's loop can notice a stop request.
int poll_items(zmq::pollitem_t* items, size_t n, int timeout_ms) {
  try {
    return zmq::poll(items, n, std::chrono::milliseconds(timeout_ms));
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return 0;
    throw;
  }
}

}  // namespace

Scheme parse_scheme(const std::string& url) {
  std::smatch m;
  if (std::regex_match(url, m, kTcp)) return Scheme::Tcp;
  if (url.rfind("ipc://", 0) == 0 && url.size() > 6) return Scheme::Ipc;
  if (url.rfind("inproc://", 0) == 0 && url.size() > 9) return Scheme::Inproc;
  throw std::invalid_argument("bad endpoint '" + url +
                              "' (use tcp://host:port, tcp://host:* to pick a free port, ipc://path or "
                              "inproc://name)");
}

bool is_loopback(const std::string& url) {
  for (const char* prefix : {"tcp://127.", "tcp://localhost:", "tcp://[::1]:"}) {
    if (url.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

struct ControlServer::Impl {
  zmq::socket_t socket{process_context(), zmq::socket_type::router};
  zmq::message_t identity, body;
  // Declared after the socket: they let go of it first.
  std::unique_ptr<ZapAuthenticator> authenticator;
  std::unique_ptr<HandshakeMonitor> monitor;
  bool bound = false;
};

ControlServer::ControlServer(uint64_t hard_limit_bytes) : impl_(std::make_unique<Impl>()) {
  // Let the last messages (shutdown notices) leave before the socket closes.
  impl_->socket.set(zmq::sockopt::linger, 1000);
  impl_->socket.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(hard_limit_bytes));
  impl_->socket.set(zmq::sockopt::router_mandatory, 1);
  impl_->socket.set(zmq::sockopt::sndhwm, 64);
  impl_->socket.set(zmq::sockopt::rcvhwm, 256);
}
ControlServer::~ControlServer() = default;

void ControlServer::require_curve(const ServerCurve& curve) {
  if (impl_->bound) throw std::logic_error("require_curve must come before bind");
  impl_->authenticator = std::make_unique<ZapAuthenticator>(curve.allow_path, curve.key.public_key);
  impl_->socket.set(zmq::sockopt::curve_server, 1);
  impl_->socket.set(zmq::sockopt::curve_secretkey, curve.key.secret_key);
  impl_->socket.set(zmq::sockopt::zap_domain, "irvic");
  impl_->monitor = std::make_unique<HandshakeMonitor>(impl_->socket, true);
}

std::string ControlServer::bind(const std::string& url) {
  if (parse_scheme(url) == Scheme::Inproc && impl_->authenticator) {
    throw std::invalid_argument("CURVE secures tcp:// and ipc://; " + url + " is inproc (no handshake to secure)");
  }
  try {
    impl_->socket.bind(url);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind " + url + ": " + e.what() +
                             (e.num() == EADDRINUSE ? " (another process listens there: stop it, or pick another "
                                                      "port or tcp://HOST:* for a free one)"
                                                    : ""));
  }
  impl_->bound = true;
  return impl_->socket.get(zmq::sockopt::last_endpoint);
}

RefusedConnections ControlServer::refused() const {
  RefusedConnections r;
  if (!impl_->authenticator) return r;
  impl_->monitor->poll();
  r.unauthorized_key = impl_->authenticator->rejected();
  r.failed_handshake = impl_->monitor->failures() - impl_->monitor->auth_failures();
  return r;
}

bool ControlServer::receive(int timeout_ms, Received& out) {
  zmq::pollitem_t item{impl_->socket.handle(), 0, ZMQ_POLLIN, 0};
  if (poll_items(&item, 1, timeout_ms) <= 0) return false;
  if (!impl_->socket.recv(impl_->identity, zmq::recv_flags::dontwait)) return false;
  // A DEALER sends one body frame; drain and ignore any extra frames.
  if (!impl_->identity.more() || !impl_->socket.recv(impl_->body, zmq::recv_flags::dontwait)) {
    impl_->body.rebuild(0);
  }
  while (impl_->body.more()) {
    zmq::message_t extra;
    if (!impl_->socket.recv(extra, zmq::recv_flags::dontwait)) break;
    if (!extra.more()) break;
  }
  out.peer.assign(static_cast<const char*>(impl_->identity.data()), impl_->identity.size());
  out.data = impl_->body.data();
  out.size = impl_->body.size();
  traffic_.bytes_in += out.size;
  return true;
}

bool ControlServer::send(const std::string& peer, const std::string& body) {
  try {
    if (!impl_->socket.send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
      ++traffic_.send_failures;
      return false;
    }
    impl_->socket.send(zmq::buffer(body), zmq::send_flags::dontwait);
  } catch (const zmq::error_t&) {
    ++traffic_.send_failures;  // EHOSTUNREACH: the peer is gone
    return false;
  }
  traffic_.bytes_out += body.size();
  return true;
}

struct ControlClient::Impl {
  std::unique_ptr<zmq::socket_t> socket;
  std::unique_ptr<HandshakeMonitor> monitor;  // reset before the socket
  zmq::message_t body;
};

ControlClient::ControlClient() : impl_(std::make_unique<Impl>()) {}
ControlClient::~ControlClient() = default;

void ControlClient::connect(const std::string& url, const ClientCurve* curve) {
  const Scheme scheme = parse_scheme(url);
  close();
  impl_->socket = std::make_unique<zmq::socket_t>(process_context(), zmq::socket_type::dealer);
  set_common(*impl_->socket);
  impl_->socket->set(zmq::sockopt::sndhwm, 16);
  impl_->socket->set(zmq::sockopt::immediate, 1);
  const bool uses_curve = curve && scheme != Scheme::Inproc;
  if (uses_curve) {
    impl_->socket->set(zmq::sockopt::curve_serverkey, curve->server_public_key);
    impl_->socket->set(zmq::sockopt::curve_publickey, curve->key.public_key);
    impl_->socket->set(zmq::sockopt::curve_secretkey, curve->key.secret_key);
  }
  if (scheme != Scheme::Inproc) impl_->monitor = std::make_unique<HandshakeMonitor>(*impl_->socket, uses_curve);
  impl_->socket->connect(url);
}

void ControlClient::close() {
  impl_->monitor.reset();
  impl_->socket.reset();
}

std::string ControlClient::handshake_failure() {
  if (!impl_->monitor) return "";
  impl_->monitor->poll();
  return impl_->monitor->last_failure();
}

bool ControlClient::send(const std::string& body) {
  if (!impl_->socket) return false;
  if (!impl_->socket->send(zmq::buffer(body), zmq::send_flags::dontwait)) {
    ++traffic_.send_failures;
    return false;
  }
  traffic_.bytes_out += body.size();
  return true;
}

bool ControlClient::wait(int timeout_ms) {
  if (!impl_->socket) return false;
  zmq::pollitem_t item{impl_->socket->handle(), 0, ZMQ_POLLIN, 0};
  return poll_items(&item, 1, timeout_ms) > 0;
}

bool ControlClient::receive(int timeout_ms, Received& out) {
  if (!impl_->socket) return false;
  zmq::pollitem_t item{impl_->socket->handle(), 0, ZMQ_POLLIN, 0};
  if (poll_items(&item, 1, timeout_ms) <= 0) return false;
  if (!impl_->socket->recv(impl_->body, zmq::recv_flags::dontwait)) return false;
  out.data = impl_->body.data();
  out.size = impl_->body.size();
  traffic_.bytes_in += out.size;
  return true;
}

}  // namespace irvic::net
