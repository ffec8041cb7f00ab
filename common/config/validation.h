#pragma once
// The checks behind config::validate, shared by the per-method validation in
// each method's folder (common/methods/*/..._config.cpp). Each throws
// ConfigError naming the field and what it must be.
#include <cmath>
#include <string>

#include "common/config/config_error.h"

namespace irvic::config {

[[noreturn]] inline void bad(const std::string& field, const std::string& why) {
  throw ConfigError("config field " + field + ": " + why);
}

inline void require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) bad(field, why);
}

inline void require_finite_positive(double v, const std::string& field) {
  require(std::isfinite(v) && v > 0, field, "must be a positive number, got " + std::to_string(v));
}

inline void require_unit(double v, const std::string& field, bool open_low) {
  const bool ok = std::isfinite(v) && (open_low ? v > 0 : v >= 0) && v <= 1;
  require(ok, field, std::string("must be in ") + (open_low ? "(0, 1]" : "[0, 1]") + ", got " + std::to_string(v));
}

}  // namespace irvic::config
