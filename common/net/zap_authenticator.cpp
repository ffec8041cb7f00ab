#include "common/net/zap_authenticator.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "common/net/context.h"
#include "common/net/curve_keys.h"

namespace irvic::net {
namespace {

// Fixed by ZeroMQ: where a context looks for its ZAP handler.
constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

struct ZapAuthenticator::Impl {
  zmq::socket_t socket{process_context(), zmq::socket_type::rep};
};

ZapAuthenticator::ZapAuthenticator(std::string allow_path, std::string always_allowed_z85)
    : impl_(std::make_unique<Impl>()),
      allow_path_(std::move(allow_path)),
      always_allowed_(curve_key_bytes(always_allowed_z85)) {
  allowed_ = read_allow_list();
  impl_->socket.set(zmq::sockopt::linger, 0);
  try {
    impl_->socket.bind(kZapEndpoint);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error(std::string("cannot start CURVE authentication (one CURVE learner per process): ") +
                             e.what());
  }
  last_reload_s_ = now_s();
  thread_ = std::thread([this] { serve(); });
}

ZapAuthenticator::~ZapAuthenticator() {
  stop_ = true;
  thread_.join();
  // Closing a socket frees its inproc name later, on ZeroMQ's reaper thread;
  // unbinding frees it now, so a next authenticator in this process can bind.
  try {
    impl_->socket.unbind(kZapEndpoint);
  } catch (const zmq::error_t&) {
  }
}

std::set<std::string> ZapAuthenticator::read_allow_list() const {
  std::set<std::string> keys{always_allowed_};
  for (const auto& k : load_curve_allow_list(allow_path_)) keys.insert(curve_key_bytes(k));
  return keys;
}

bool ZapAuthenticator::allowed(const std::string& key_bytes) {
  // The list on disk decides, read again at most once a second: a key added
  // gets in and a key removed is refused from its next handshake on.
  if (now_s() - last_reload_s_ >= 1.0) {
    last_reload_s_ = now_s();
    try {
      allowed_ = read_allow_list();
    } catch (const std::exception& e) {
      // A half-written list must not stop the learner; keep the keys we had.
      std::fprintf(stderr, "irvic: CURVE allow list not re-read: %s\n", e.what());
    }
  }
  return allowed_.count(key_bytes) > 0;
}

void ZapAuthenticator::serve() {
  zmq::socket_t& socket = impl_->socket;
  while (!stop_) {
    zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
    try {
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) <= 0) continue;
    } catch (const zmq::error_t&) {
      continue;  // EINTR
    }
    // Request: version, request id, domain, address, routing id, mechanism, credentials...
    std::vector<zmq::message_t> frames;
    do {
      frames.emplace_back();
      if (!socket.recv(frames.back(), zmq::recv_flags::dontwait)) break;
    } while (frames.back().more());
    // A REP socket must answer every request, a malformed one included.
    const bool well_formed = frames.size() >= 7 && frames[0].to_string() == "1.0";
    const std::string request_id = frames.size() > 1 ? frames[1].to_string() : std::string();
    bool ok = false;
    std::string user;
    if (well_formed && frames[5].to_string() == "CURVE") {
      const std::string key = frames[6].to_string();
      ok = key.size() == 32 && allowed(key);
      if (key.size() == 32) user = curve_key_z85(key);
    }
    (ok ? accepted_ : rejected_)++;
    const std::string status = ok ? "200" : "400", text = ok ? "OK" : "public key not on the learner's allow list";
    socket.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(status), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(text), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(user), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(std::string()), zmq::send_flags::none);
  }
}

}  // namespace irvic::net
