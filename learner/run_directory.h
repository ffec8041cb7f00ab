#pragma once
// A learner's run directory, and the only code that writes it besides the
// metrics and evaluation logs: the lock (one learner per run), the run id
// actors must name, config.pbtxt, the endpoint file, checkpoints/, the
// transfer artifact/ and done.json, the one marker of a finished run.
// Parameters that are not finite are never written over good ones.
#include <memory>
#include <optional>
#include <string>

#include "common/wire/checkpoint_codec.h"
#include "irvic/config.pb.h"
#include "learner/run_dir_lock.h"

namespace irvic::learner {

class RunDirectory {
 public:
  // Creates the directory, takes its lock (throws if another learner holds
  // it) and reads its run id, or makes one for a new run.
  explicit RunDirectory(std::string path);

  const std::string& path() const { return path_; }
  const std::string& run_id() const { return run_id_; }

  // The newest readable checkpoint, if any; its path in *loaded_path.
  std::optional<wire::CheckpointData> latest_checkpoint(std::string* loaded_path) const;
  // checkpoints/ckpt-<version>.pb, the newest `keep` kept; returns its path.
  std::string write_checkpoint(const wire::CheckpointData& data, int keep) const;
  // The best parameters so far for transfer: artifact/{ckpt-<version>.pb,artifact.json},
  // `description` a JSON value saying why they are the best.
  void write_artifact(const wire::CheckpointData& data, const std::string& description) const;
  // validated/ckpt-<version>.pb: the parameters of one validation, every one kept.
  void write_validated(const wire::CheckpointData& data) const;
  // A resume to `version` removes the validated parameters after it (their validations are redone).
  void cut_validated_after(uint64_t version) const;
  void save_config(const proto::RunConfig& config) const;
  // Where the learner listens, for launch scripts and irvic-stats.
  void write_endpoint(const std::string& endpoint) const;
  // The live view's address while the learner runs (gone when it ends).
  void write_live_view(const std::string& url) const;
  void clear_live_view() const;

  // A line in resumes.jsonl: this start goes on from `checkpoint` (version, env steps).
  void record_resume(uint64_t version, uint64_t env_steps, const std::string& checkpoint) const;

  // done.json: the run reached its step budget, written last (after the
  // final checkpoint and test), so every tool and runner tells a finished
  // run by this file alone. `json` is its content.
  void write_done(const std::string& json) const;
  // A resumed run whose budget was raised is not finished any more.
  void clear_done() const;

 private:
  std::string path_;
  std::unique_ptr<RunDirLock> lock_;
  std::string run_id_;
};

}  // namespace irvic::learner
