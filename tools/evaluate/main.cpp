// irvic-evaluate --run-dir DIR [--split test|validation] [--parameters final|best]
//   [--episodes N] [--seed S]: the held-out evaluation of a goal-driven run
// (transfer or InfoBot) from its newest checkpoint, after the fact: the same
// Evaluator the learner runs (sampled policy, no bonus, one episode per fixed
// layout of the split), printed as one JSON line. "best" is the
// best-by-validation parameters the checkpoint carries. The default seed is
// the learner's final-test seed, so on the machine that ran it the final
// test of a finished run is reproduced exactly.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "common/config/run_config.h"
#include "common/models/threads.h"
#include "common/rollout/named_array.h"
#include "learner/checkpoints.h"
#include "learner/evaluator.h"

using namespace irvic;

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a goal-driven irvic run's checkpoint on its validation or test layouts"};
  std::string run_dir, split_name = "test", which = "final";
  int episodes = 0;
  uint64_t seed = 0;
  app.add_option("--run-dir", run_dir, "the run (config.pbtxt and checkpoints/)")->required();
  app.add_option("--split", split_name, "layout set")->check(CLI::IsMember({"validation", "test"}));
  app.add_option("--parameters", which, "final or best-by-validation")->check(CLI::IsMember({"final", "best"}));
  app.add_option("--episodes", episodes, "episodes (default: the run's evaluation.episodes)")
      ->check(CLI::Range(1, 4096));
  auto* seed_option = app.add_option("--seed", seed, "drives the sampled actions (default: the final test's)");
  CLI11_PARSE(app, argc, argv);
  models::use_single_thread();

  try {
    auto cfg = config::load_run_config(run_dir + "/config.pbtxt");
    if (!cfg.method().has_goal() && !cfg.method().has_infobot())
      throw std::runtime_error(run_dir + " is not a goal-driven run (transfer or InfoBot): nothing to evaluate");
    if (episodes > 0) cfg.mutable_evaluation()->set_episodes(episodes);
    std::string path;
    auto ckpt = learner::load_latest_checkpoint(run_dir + "/checkpoints", &path);
    if (!ckpt) throw std::runtime_error("no readable checkpoint in " + run_dir + "/checkpoints");

    auto method = methods::make_learner_method(cfg);
    if (ckpt->model_signature != method->model_signature())
      throw std::runtime_error(path + " holds a different model than " + run_dir + "/config.pbtxt builds");
    method->restore(ckpt->parameters, ckpt->method_state);
    std::vector<float> parameters = ckpt->parameters;
    if (which == "best") {
      const rollout::NamedArray* best = nullptr;
      for (const auto& a : ckpt->method_state)
        if (a.name == "evaluation.best_parameters") best = &a;
      if (!best) throw std::runtime_error(path + " has no best-by-validation parameters (no validation ran yet)");
      parameters = best->values;
    }
    methods::ParameterView view;
    view.version = ckpt->version;
    view.flat = parameters.data();
    view.size = static_cast<int64_t>(parameters.size());
    view.state = method->actor_state();

    if (!*seed_option) seed = learner::final_test_seed(cfg);
    const learner::Evaluator evaluator(cfg, env::split_from_name(split_name));
    const learner::EvaluationResult r = evaluator.run(view, seed);
    std::printf(
        "{\"run_dir\": \"%s\", \"checkpoint\": \"%s\", \"env_steps\": %llu, \"parameters\": \"%s\", \"split\": \"%s\", "
        "\"episodes\": %d, \"success_rate\": %g, \"average_return\": %g, \"episode_length\": %g, \"rooms_reached\": %g}\n",
        run_dir.c_str(), path.c_str(), static_cast<unsigned long long>(ckpt->env_steps), which.c_str(),
        split_name.c_str(), r.episodes, r.success_rate, r.average_return, r.episode_length, r.rooms_reached);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-evaluate: %s\n", e.what());
    return 1;
  }
  return 0;
}
