// irvic-experiment: checks an experiment manifest (configs/experiments/) and
// hands it to the runner (tools/run_experiment.py).
//   irvic-experiment [--manifest FILE] --check              # problems, exit 1 if any
//   irvic-experiment [--manifest FILE] --json               # the manifest as one JSON object
//   irvic-experiment [--manifest FILE] --pretraining [NAME...]
//       one line per pretraining run (all, or the NAMEs; beta-sweep names
//       too): NAME <tab> CONFIG <tab> HEATMAP_EPISODES <tab> FIELD=VALUE ...,
//       HEATMAP_EPISODES -1 for a run without options (no heatmap), 0 for
//       irvic-heatmap's default; a beta-sweep name whose config is a listed
//       run's prints that run (so it is trained once)
// Every mode checks the manifest first and exits 1 naming its problems.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <google/protobuf/util/json_util.h>
#include <string>
#include <vector>

#include "common/config/experiment.h"
#include "common/config/run_config.h"

using namespace irvic;

namespace {

// The manifest as JSON for the runners, under the proto's field names (64-bit
// integers are strings, as protobuf's JSON mapping has them). A field left
// unset is left out (the runners tell "no paper figure" from 0), except the
// fields with a default, which are written out so the defaults live here only.
std::string to_json(proto::Experiment e) {
  e.set_seeds(e.seeds());
  if (e.has_beta_sweep()) {
    e.mutable_beta_sweep()->set_beta_field(e.beta_sweep().beta_field());
    e.mutable_beta_sweep()->set_seeds(e.beta_sweep().seeds());
  }
  for (auto& p : *e.mutable_pretraining()) p.set_heatmap_episodes(p.heatmap_episodes());
  for (auto& m : *e.mutable_transfer_method()) m.set_supplementary(m.supplementary());
  if (e.has_ablation()) {
    auto& a = *e.mutable_ablation();
    a.set_env(a.env());
    a.set_method(a.method());
    a.set_seeds(a.seeds());
  }
  for (auto& o : *e.mutable_option_seeds()) o.set_role(o.role());
  for (auto& c : *e.mutable_comparison()) {
    c.set_metric(c.metric());
    for (auto& v : *c.mutable_variant()) {
      v.set_learners(v.learners());
      v.set_actors(v.actors());
    }
  }
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(e, &out, options);
  if (!status.ok()) throw std::runtime_error("cannot print the manifest as JSON: " + status.ToString());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Checks an irvic experiment manifest and prints it for the runners"};
  std::string manifest = "configs/experiments/paper.pbtxt";
  std::string root = ".";
  bool check = false, as_json = false, pretraining = false;
  std::vector<std::string> names;
  app.add_option("--manifest", manifest, "the manifest (default: configs/experiments/paper.pbtxt)");
  app.add_option("--root", root, "the repository root its paths are relative to (default: .)");
  auto* modes = app.add_option_group("mode");
  modes->add_flag("--check", check, "print its problems");
  modes->add_flag("--json", as_json, "print it as JSON");
  modes->add_flag("--pretraining", pretraining, "print pretraining runs, one per line");
  modes->require_option(1);
  app.add_option("names", names, "with --pretraining: only these runs");
  CLI11_PARSE(app, argc, argv);
  try {
    const proto::Experiment e = config::load_experiment(manifest);
    const auto problems = config::experiment_problems(e, root);
    for (const auto& p : problems) std::fprintf(stderr, "irvic-experiment: %s: %s\n", manifest.c_str(), p.c_str());
    if (!problems.empty()) return 1;
    if (check) {
      std::printf("%s: sound (%d pretraining runs, %d transfer envs, %d methods, %s ablation, %d comparisons, "
                  "%d option-seed studies)\n",
                  manifest.c_str(), e.pretraining_size(), e.transfer_env_size(), e.transfer_method_size(),
                  e.has_ablation() ? "an" : "no", e.comparison_size(), e.option_seeds_size());
    } else if (as_json) {
      std::printf("%s\n", to_json(e).c_str());
    } else {
      std::vector<proto::Pretraining> runs;
      if (names.empty()) runs.assign(e.pretraining().begin(), e.pretraining().end());
      for (const auto& n : names) {
        const auto p = config::find_pretraining(e, n);
        if (!p) {
          std::string known;
          for (const auto& q : e.pretraining()) known += " " + q.name();
          std::fprintf(stderr, "irvic-experiment: %s has no pretraining run '%s' (it has:%s, and %s<BETA>)\n",
                       manifest.c_str(), n.c_str(), known.c_str(), e.beta_sweep().name_prefix().c_str());
          return 1;
        }
        // A sweep point that trains what a listed run trains is that run.
        runs.push_back(config::listed_run_training_the_same(e, *p, root).value_or(*p));
      }
      for (const auto& p : runs) {
        auto c = config::load_run_config(root + "/" + p.config());
        config::apply_overrides(c, {p.set().begin(), p.set().end()});
        std::string sets;
        for (const auto& s : p.set()) sets += (sets.empty() ? "" : " ") + s;
        std::printf("%s\t%s\t%d\t%s\n", p.name().c_str(), p.config().c_str(),
                    c.method().has_options() ? p.heatmap_episodes() : -1, sets.c_str());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-experiment: %s\n", e.what());
    return 1;
  }
  return 0;
}
