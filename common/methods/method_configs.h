#pragma once
// Each method's config validation, torch-free (config::validate calls it; the
// checks live in the method's folder: goal/goal_config.cpp, ...).
#include "irvic/config.pb.h"

namespace irvic::methods {

// Throws config::ConfigError naming the first invalid field of the chosen
// method (and the env and A2C settings that method needs).
void validate_method_config(const proto::RunConfig& config);

void validate_goal_config(const proto::RunConfig& config);
void validate_options_config(const proto::RunConfig& config);
void validate_infobot_config(const proto::RunConfig& config);

}  // namespace irvic::methods
