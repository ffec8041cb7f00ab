#pragma once
// Checkpoint files in <run dir>/checkpoints: written atomically (temp file,
// fsync, rename), the newest `keep` kept; loading takes the newest that
// passes its checksum and decodes.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/wire/checkpoint_codec.h"

namespace irvic::learner {

// Returns the path written. On failure (a full disk) throws with the cause and
// leaves no partial file; the older checkpoints are kept.
std::string write_checkpoint(const std::string& dir, const wire::CheckpointData& data, int keep);
// Every valid checkpoint in `dir`, oldest first, with its path (each one
// skipped is logged by name).
std::vector<std::pair<std::string, wire::CheckpointData>> load_checkpoints(const std::string& dir);
// The newest valid checkpoint (each one skipped is logged by name), nullopt
// if `dir` holds none; throws if it holds checkpoints and none is valid.
std::optional<wire::CheckpointData> load_latest_checkpoint(const std::string& dir, std::string* loaded_path);

}  // namespace irvic::learner
