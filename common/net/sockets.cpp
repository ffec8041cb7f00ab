#include "common/net/sockets.h"

#include <cerrno>
#include <regex>
#include <stdexcept>
#include <zmq.hpp>

namespace irvic::net {
namespace {

// One context per process: inproc endpoints only meet within a context.
zmq::context_t& context() {
  static zmq::context_t ctx(1);
  return ctx;
}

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

std::string params_url_for(const std::string& control_url) {
  switch (parse_scheme(control_url)) {
    case Scheme::Tcp: {
      std::smatch m;
      std::regex_match(control_url, m, kTcp);
      const std::string port = m[2];
      return "tcp://" + std::string(m[1]) + ":" + (port == "*" ? "*" : std::to_string(std::stoi(port) + 1));
    }
    case Scheme::Ipc:
    case Scheme::Inproc:
      return control_url + "-params";
  }
  return control_url;
}

std::string dialable(const std::string& bound, const std::string& control_url) {
  std::smatch b, c;
  if (!std::regex_match(bound, b, kTcp) || !std::regex_match(control_url, c, kTcp)) return bound;
  const std::string host = b[1];
  if (host == "0.0.0.0" || host == "*" || host == "[::]") return "tcp://" + std::string(c[1]) + ":" + std::string(b[2]);
  return bound;
}

struct ControlServer::Impl {
  zmq::socket_t socket{context(), zmq::socket_type::router};
  zmq::message_t identity, body;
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

std::string ControlServer::bind(const std::string& url) {
  parse_scheme(url);
  impl_->socket.bind(url);
  return impl_->socket.get(zmq::sockopt::last_endpoint);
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
  zmq::message_t body;
};

ControlClient::ControlClient() : impl_(std::make_unique<Impl>()) {}
ControlClient::~ControlClient() = default;

void ControlClient::connect(const std::string& url) {
  parse_scheme(url);
  impl_->socket = std::make_unique<zmq::socket_t>(context(), zmq::socket_type::dealer);
  set_common(*impl_->socket);
  impl_->socket->set(zmq::sockopt::sndhwm, 16);
  impl_->socket->set(zmq::sockopt::immediate, 1);
  impl_->socket->connect(url);
}

void ControlClient::close() { impl_->socket.reset(); }

bool ControlClient::send(const std::string& body) {
  if (!impl_->socket) return false;
  if (!impl_->socket->send(zmq::buffer(body), zmq::send_flags::dontwait)) {
    ++traffic_.send_failures;
    return false;
  }
  traffic_.bytes_out += body.size();
  return true;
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

struct Publisher::Impl {
  zmq::socket_t socket{context(), zmq::socket_type::pub};
};

Publisher::Publisher() : impl_(std::make_unique<Impl>()) {
  set_common(impl_->socket);
  impl_->socket.set(zmq::sockopt::sndhwm, 4);
}
Publisher::~Publisher() = default;

std::string Publisher::bind(const std::string& url) {
  parse_scheme(url);
  impl_->socket.bind(url);
  return impl_->socket.get(zmq::sockopt::last_endpoint);
}

void Publisher::publish(const std::string& body) {
  if (impl_->socket.send(zmq::buffer(body), zmq::send_flags::dontwait)) {
    traffic_.bytes_out += body.size();
  } else {
    ++traffic_.send_failures;
  }
}

struct Subscriber::Impl {
  std::unique_ptr<zmq::socket_t> socket;
  zmq::message_t body;
};

Subscriber::Subscriber() : impl_(std::make_unique<Impl>()) {}
Subscriber::~Subscriber() = default;

void Subscriber::connect(const std::string& url) {
  parse_scheme(url);
  impl_->socket = std::make_unique<zmq::socket_t>(context(), zmq::socket_type::sub);
  set_common(*impl_->socket);
  impl_->socket->set(zmq::sockopt::conflate, 1);
  impl_->socket->set(zmq::sockopt::subscribe, "");
  impl_->socket->connect(url);
}

void Subscriber::close() { impl_->socket.reset(); }

bool Subscriber::receive(int timeout_ms, Received& out) {
  if (!impl_->socket) return false;
  zmq::pollitem_t item{impl_->socket->handle(), 0, ZMQ_POLLIN, 0};
  if (poll_items(&item, 1, timeout_ms) <= 0) return false;
  if (!impl_->socket->recv(impl_->body, zmq::recv_flags::dontwait)) return false;
  out.data = impl_->body.data();
  out.size = impl_->body.size();
  return true;
}

int wait_for_any(ControlClient& client, Subscriber& subscriber, int timeout_ms) {
  zmq::pollitem_t items[2];
  int n = 0;
  int bits[2];
  if (client.impl_->socket) {
    items[n] = {client.impl_->socket->handle(), 0, ZMQ_POLLIN, 0};
    bits[n++] = 1;
  }
  if (subscriber.impl_->socket) {
    items[n] = {subscriber.impl_->socket->handle(), 0, ZMQ_POLLIN, 0};
    bits[n++] = 2;
  }
  if (n == 0) return 0;
  if (poll_items(items, static_cast<size_t>(n), timeout_ms) <= 0) return 0;
  int mask = 0;
  for (int i = 0; i < n; ++i) {
    if (items[i].revents & ZMQ_POLLIN) mask |= bits[i];
  }
  return mask;
}

}  // namespace irvic::net
