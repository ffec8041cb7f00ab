#pragma once
// ZeroMQ's authentication protocol (ZAP, RFC 27) for CURVE: a thread that
// answers the process's handshakes, letting in only client public keys on an
// allow list. The list is re-read (at most once a second, at a handshake), so
// adding or removing an actor's .pub needs no learner restart; a removed key's
// open connections stay until they close.
#include <atomic>
#include <memory>
#include <set>
#include <string>
#include <thread>

namespace irvic::net {

class ZapAuthenticator {
 public:
  // `always_allowed`: the learner's own public key (its embedded actors use it).
  // Throws when the list cannot be read or another authenticator runs in this process.
  ZapAuthenticator(std::string allow_path, std::string always_allowed_z85);
  ~ZapAuthenticator();
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }

 private:
  struct Impl;
  void serve();
  bool allowed(const std::string& key_bytes);
  std::set<std::string> read_allow_list() const;  // throws when the list cannot be read

  std::unique_ptr<Impl> impl_;
  std::string allow_path_;
  std::string always_allowed_;     // raw 32-byte key
  std::set<std::string> allowed_;  // raw 32-byte keys; only the serving thread touches it after start
  double last_reload_s_ = 0.0;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> accepted_{0}, rejected_{0};
  std::thread thread_;
};

}  // namespace irvic::net
