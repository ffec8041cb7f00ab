#pragma once
// Where each file of a run directory is (docs/protocol.md, "Run directory"): the one
// place that names them, for the learner that writes a run and the tools that
// read one (tools/rundir.py is the same table for the scripts).
#include <string>
#include <utility>

namespace irvic::learner {

class RunPaths {
 public:
  explicit RunPaths(std::string root) : root_(std::move(root)) {}
  const std::string& root() const { return root_; }

  std::string config() const { return in("config.pbtxt"); }
  std::string run_id() const { return in("run_id"); }
  std::string lock() const { return in("learner.lock"); }
  std::string endpoint() const { return in("endpoint"); }
  std::string checkpoints() const { return in("checkpoints"); }
  // The parameters of every validation (evaluation.keep_validated_parameters), as checkpoint files.
  std::string validated() const { return in("validated"); }
  // The transfer artifact: the best checkpoint so far and artifact.json saying why.
  std::string artifact() const { return in("artifact"); }
  std::string artifact_description() const { return in("artifact/artifact.json"); }
  std::string metrics_csv() const { return in("metrics.csv"); }
  std::string metrics_jsonl() const { return in("metrics.jsonl"); }
  // metrics.jsonl compressed, as results/ archives a finished run's.
  std::string metrics_jsonl_xz() const { return in("metrics.jsonl.xz"); }
  std::string evaluation_csv() const { return in("evaluation.csv"); }
  std::string evaluation_json() const { return in("evaluation.json"); }
  // One JSON line per resume: the checkpoint's version and env steps it went on from.
  std::string resumes_jsonl() const { return in("resumes.jsonl"); }
  // The one marker of a run that reached its step budget.
  std::string done() const { return in("done.json"); }
  std::string heatmap_json() const { return in("heatmap.json"); }
  std::string heatmap_png() const { return in("heatmap.png"); }
  // The address of the learner's live view while it runs (learner/live/).
  std::string live_view() const { return in("live_view"); }
  // deploy/launch.sh's actor-K.log of each actor.
  std::string actor_logs() const { return in("actors"); }

  // Whether `dir` is one of a run's own folders (checkpoints, artifact, actor
  // logs), which hold no runs.
  static bool is_own_folder(const std::string& dir) {
    const std::string parent = dir.substr(0, dir.find_last_of('/'));
    const RunPaths p(parent);
    return dir == p.checkpoints() || dir == p.artifact() || dir == p.actor_logs() || dir == p.validated();
  }

 private:
  std::string in(const char* name) const { return root_ + "/" + name; }
  std::string root_;
};

}  // namespace irvic::learner
