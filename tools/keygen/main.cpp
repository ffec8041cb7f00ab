// irvic-keygen PREFIX: makes a CURVE key pair for a learner, an actor host or
// irvic-stats: PREFIX.key (secret, mode 0600) and PREFIX.pub (give it to the
// other side: an actor's .pub goes on the learner's --curve-allow list, the
// learner's .pub is every actor's --learner-key).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "common/net/curve_keys.h"

int main(int argc, char** argv) {
  CLI::App app{"Make a CURVE key pair (PREFIX.key, PREFIX.pub) for irvic's authenticated tcp://"};
  std::string prefix;
  app.add_option("prefix", prefix, "path without extension, e.g. keys/learner")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto parent = std::filesystem::path(prefix).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    const auto key = irvic::net::generate_curve_key_pair();
    irvic::net::write_curve_key_files(key, prefix);
    std::printf("%s.key (secret) and %s.pub: public key %s\n", prefix.c_str(), prefix.c_str(), key.public_key.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-keygen: %s\n", e.what());
    return 1;
  }
}
