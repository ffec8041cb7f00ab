#pragma once
// CURVE key pairs (ZeroMQ's Curve25519 encryption and authentication) and the
// files that hold them:
//   NAME.key  public-key = "<Z85>" and secret-key = "<Z85>"; keep it private
//   NAME.pub  public-key = "<Z85>"; give it to the other side
// Keys are 32 bytes written as 40 Z85 characters. A line starting with `#`
// is a comment.
#include <optional>
#include <string>
#include <vector>

namespace irvic::net {

struct CurveKeyPair {
  std::string public_key;  // Z85
  std::string secret_key;  // Z85
};

// What a learner needs to accept CURVE clients: its key pair and where the
// public keys it lets in are (a .pub file, a file of keys, or a folder of .pub files).
struct ServerCurve {
  CurveKeyPair key;
  std::string allow_path;
};

// What an actor or irvic-stats needs to reach a CURVE learner.
struct ClientCurve {
  CurveKeyPair key;
  std::string server_public_key;  // Z85
};

CurveKeyPair generate_curve_key_pair();

// Writes PREFIX.key (mode 0600) and PREFIX.pub; refuses to overwrite either.
void write_curve_key_files(const CurveKeyPair& key, const std::string& prefix);

// A .key file; throws std::runtime_error naming the file and what is wrong
// (missing, no secret key, malformed key, public key not the secret's).
CurveKeyPair load_curve_key_pair(const std::string& path);

// The public key of a .pub (or .key) file.
std::string load_curve_public_key(const std::string& path);

// Every public key in a file (`public-key = "..."` lines or bare keys, one per
// line) or in the *.pub files of a folder. Empty when there are none.
std::vector<std::string> load_curve_allow_list(const std::string& path);

// The client side from its two files (--curve-key, --learner-key): nothing
// when both are empty; throws when only one is given.
std::optional<ClientCurve> client_curve_from_files(const std::string& key_path, const std::string& server_public_path);

// True for 40 Z85 characters that decode to 32 bytes.
bool is_curve_key(const std::string& z85);

// The 32 raw bytes of a Z85 key (what ZeroMQ's ZAP requests carry).
std::string curve_key_bytes(const std::string& z85);
std::string curve_key_z85(const std::string& bytes);

}  // namespace irvic::net
