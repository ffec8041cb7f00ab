#include "common/net/curve_keys.h"

#include <sys/stat.h>
#include <zmq.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace irvic::net {
namespace fs = std::filesystem;
namespace {

constexpr size_t kZ85Chars = 40;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

struct KeyFile {
  std::map<std::string, std::string> fields;  // public-key, secret-key
  std::vector<std::string> bare_keys;
};

// Reads `name = value` lines and bare keys; throws naming the file and line.
KeyFile read_key_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read CURVE key file " + path + " (make one with irvic-keygen)");
  KeyFile out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    // Only whole-line comments: '#' is a Z85 digit.
    if (line.empty() || line[0] == '#' || line == "curve") continue;
    // A bare key first: '=' is a Z85 digit too.
    if (is_curve_key(line)) {
      out.bare_keys.push_back(line);
      continue;
    }
    const auto eq = line.find('=');
    const std::string where = path + ":" + std::to_string(n);
    if (eq == std::string::npos) {
      throw std::runtime_error(where + ": not a CURVE key (40 Z85 characters): '" + line + "'");
    }
    const std::string name = trim(line.substr(0, eq));
    const std::string value = unquote(trim(line.substr(eq + 1)));
    if (name != "public-key" && name != "secret-key") {
      throw std::runtime_error(where + ": unknown field '" + name + "' (expected public-key or secret-key)");
    }
    if (!is_curve_key(value)) throw std::runtime_error(where + ": " + name + " is not 40 Z85 characters");
    out.fields[name] = value;
  }
  return out;
}

std::string public_of_secret(const std::string& secret) {
  char pub[kZ85Chars + 1];
  if (zmq_curve_public(pub, secret.c_str()) != 0) {
    throw std::runtime_error(std::string("cannot derive a CURVE public key: ") + zmq_strerror(zmq_errno()));
  }
  return pub;
}

void write_file(const fs::path& path, const std::string& text, mode_t mode) {
  if (fs::exists(path)) throw std::runtime_error(path.string() + " exists; not overwriting a key (remove it first)");
  {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path.string());
    out << text;
  }
  if (::chmod(path.c_str(), mode) != 0) throw std::runtime_error("cannot set the mode of " + path.string());
}

}  // namespace

bool is_curve_key(const std::string& z85) {
  if (z85.size() != kZ85Chars) return false;
  uint8_t bytes[32];
  return zmq_z85_decode(bytes, z85.c_str()) != nullptr;
}

std::string curve_key_bytes(const std::string& z85) {
  uint8_t bytes[32];
  if (!is_curve_key(z85) || !zmq_z85_decode(bytes, z85.c_str())) throw std::invalid_argument("not a CURVE key: " + z85);
  return std::string(reinterpret_cast<const char*>(bytes), sizeof(bytes));
}

std::string curve_key_z85(const std::string& bytes) {
  if (bytes.size() != 32) throw std::invalid_argument("a CURVE key has 32 bytes, not " + std::to_string(bytes.size()));
  char z85[kZ85Chars + 1];
  zmq_z85_encode(z85, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  return z85;
}

CurveKeyPair generate_curve_key_pair() {
  char pub[kZ85Chars + 1], sec[kZ85Chars + 1];
  if (zmq_curve_keypair(pub, sec) != 0) {
    throw std::runtime_error(std::string("cannot make a CURVE key pair (is libzmq built with libsodium?): ") +
                             zmq_strerror(zmq_errno()));
  }
  return {pub, sec};
}

void write_curve_key_files(const CurveKeyPair& key, const std::string& prefix) {
  const fs::path secret_path = prefix + ".key", public_path = prefix + ".pub";
  if (fs::exists(public_path)) throw std::runtime_error(public_path.string() + " exists; not overwriting a key");
  write_file(secret_path,
             "# irvic CURVE key pair: keep this file private; give " + public_path.filename().string() +
                 " to the other side\npublic-key = \"" + key.public_key + "\"\nsecret-key = \"" + key.secret_key +
                 "\"\n",
             0600);
  write_file(public_path, "# irvic CURVE public key\npublic-key = \"" + key.public_key + "\"\n", 0644);
}

CurveKeyPair load_curve_key_pair(const std::string& path) {
  const KeyFile f = read_key_file(path);
  const auto secret = f.fields.find("secret-key");
  if (secret == f.fields.end()) {
    throw std::runtime_error(path + " holds no secret-key (a .pub file? pass the .key file made by irvic-keygen)");
  }
  CurveKeyPair key{public_of_secret(secret->second), secret->second};
  const auto pub = f.fields.find("public-key");
  if (pub != f.fields.end() && pub->second != key.public_key) {
    throw std::runtime_error(path + ": its public-key is not the public key of its secret-key");
  }
  return key;
}

std::string load_curve_public_key(const std::string& path) {
  const KeyFile f = read_key_file(path);
  if (const auto pub = f.fields.find("public-key"); pub != f.fields.end()) return pub->second;
  if (const auto sec = f.fields.find("secret-key"); sec != f.fields.end()) return public_of_secret(sec->second);
  if (f.bare_keys.size() == 1) return f.bare_keys[0];
  throw std::runtime_error(path + " holds no public-key");
}

std::vector<std::string> load_curve_allow_list(const std::string& path) {
  std::vector<std::string> files;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path)) {
      if (e.is_regular_file() && e.path().extension() == ".pub") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  } else if (fs::exists(path)) {
    files.push_back(path);
  } else {
    throw std::runtime_error("the CURVE allow list " + path + " does not exist (a .pub file or a folder of them)");
  }
  std::vector<std::string> keys;
  for (const auto& file : files) {
    const KeyFile f = read_key_file(file);
    if (const auto pub = f.fields.find("public-key"); pub != f.fields.end()) keys.push_back(pub->second);
    keys.insert(keys.end(), f.bare_keys.begin(), f.bare_keys.end());
  }
  return keys;
}

std::optional<ClientCurve> client_curve_from_files(const std::string& key_path, const std::string& server_public_path) {
  if (key_path.empty() && server_public_path.empty()) return std::nullopt;
  if (key_path.empty() || server_public_path.empty()) {
    throw std::invalid_argument("--curve-key and --learner-key go together: this side's .key and the learner's .pub");
  }
  return ClientCurve{load_curve_key_pair(key_path), load_curve_public_key(server_public_path)};
}

}  // namespace irvic::net
