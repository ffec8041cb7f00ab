#pragma once
// What config parsing and validation throw: the message names the field.
#include <stdexcept>

namespace irvic::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace irvic::config
