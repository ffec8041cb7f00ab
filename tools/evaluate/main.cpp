// irvic-evaluate --run-dir DIR [--split test|validation | --layout-seeds A-B|A,B,...|FILE]
//   [--parameters final|best|validated] [--episodes N] [--seed S]: the held-out evaluation
// of a goal-driven run (transfer or InfoBot) from its newest checkpoint, after
// the fact: the same Evaluator the learner runs (sampled policy, no bonus, one
// episode per layout, in order), printed as one JSON line. --layout-seeds
// scores any layouts of the run's env, chosen after training: a range A-B
// (inclusive), a comma list, or a file of seeds (one per line, # comments);
// episodes default to one per seed. "best" is the best-by-validation parameters
// the checkpoint carries; "validated" each validation's parameters the run
// kept (evaluation.keep_validated_parameters), one JSON line each, in order of
// env steps (the paper's Figure 3: test return over training). The default
// seed is the learner's final-test seed,
// so on the machine that ran it the final test of a finished run is
// reproduced exactly.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method_configs.h"
#include "common/models/threads.h"
#include "learner/checkpoints.h"
#include "learner/evaluator.h"
#include "learner/run_paths.h"

using namespace irvic;

namespace {

uint64_t parse_seed(const std::string& text, const std::string& where) {
  size_t used = 0;
  uint64_t v = 0;
  try {
    if (!text.empty() && text[0] != '-') v = std::stoull(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::invalid_argument("--layout-seeds: '" + text + "' in " + where + " is not a non-negative integer seed");
  }
  return v;
}

// "A-B", "A,B,C" or a file of seeds.
std::vector<uint64_t> parse_layout_seeds(const std::string& spec) {
  std::vector<uint64_t> seeds;
  std::ifstream file(spec);
  if (file) {
    std::string line;
    for (int n = 1; std::getline(file, line); ++n) {
      line = line.substr(0, line.find('#'));
      std::istringstream words(line);
      for (std::string w; words >> w;) seeds.push_back(parse_seed(w, spec + ":" + std::to_string(n)));
    }
  } else if (const auto dash = spec.find('-'); dash != std::string::npos && spec.find(',') == std::string::npos) {
    const uint64_t a = parse_seed(spec.substr(0, dash), spec), b = parse_seed(spec.substr(dash + 1), spec);
    if (b < a) throw std::invalid_argument("--layout-seeds: the range " + spec + " ends before it starts");
    if (b - a >= 1u << 20) throw std::invalid_argument("--layout-seeds: the range " + spec + " has over 2^20 seeds");
    for (uint64_t s = a; s <= b; ++s) seeds.push_back(s);
  } else {
    std::istringstream parts(spec);
    for (std::string p; std::getline(parts, p, ',');) seeds.push_back(parse_seed(p, spec));
  }
  if (seeds.empty()) throw std::invalid_argument("--layout-seeds: '" + spec + "' names no seeds");
  return seeds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a goal-driven irvic run's checkpoint on held-out layouts"};
  std::string run_dir, split_name = "test", which = "final", layout_seeds;
  int episodes = 0;
  uint64_t seed = 0;
  app.add_option("--run-dir", run_dir, "the run (config.pbtxt and checkpoints/)")->required();
  auto* split_option =
      app.add_option("--split", split_name, "layout set")->check(CLI::IsMember({"validation", "test"}));
  app.add_option("--layout-seeds", layout_seeds, "layouts by seed instead of a split: A-B, A,B,... or a file")
      ->excludes(split_option);
  app.add_option("--parameters", which, "final, best-by-validation, or every validated one")
      ->check(CLI::IsMember({"final", "best", "validated"}));
  app.add_option("--episodes", episodes, "episodes (default: the run's evaluation.episodes, or one per layout seed)")
      ->check(CLI::Range(1, 4096));
  auto* seed_option = app.add_option("--seed", seed, "drives the sampled actions (default: the final test's)");
  CLI11_PARSE(app, argc, argv);
  models::use_single_thread();

  try {
    const learner::RunPaths paths(run_dir);
    auto cfg = config::load_run_config(paths.config());
    if (!methods::goal_driven(cfg))
      throw std::runtime_error(run_dir + " is not a goal-driven run (transfer or InfoBot): nothing to evaluate");
    env::LayoutChoice layouts;
    std::string layouts_name = split_name;
    if (!layout_seeds.empty()) {
      layouts.mode = env::LayoutChoice::Mode::List;
      layouts.seeds = parse_layout_seeds(layout_seeds);
      layouts_name = "seeds " + layout_seeds;
      if (episodes == 0) {
        if (layouts.seeds.size() > 4096)
          throw std::invalid_argument("--layout-seeds names over 4096 layouts: set --episodes (at most 4096)");
        episodes = static_cast<int>(layouts.seeds.size());
      }
    }
    if (episodes > 0) cfg.mutable_evaluation()->set_episodes(episodes);
    std::string path;
    auto ckpt = learner::load_latest_checkpoint(paths.checkpoints(), &path);
    if (!ckpt) throw std::runtime_error("no readable checkpoint in " + paths.checkpoints());

    auto method = methods::make_learner_method(cfg);
    if (ckpt->model_signature != method->model_signature())
      throw std::runtime_error(path + " holds a different model than " + paths.config() + " builds");
    method->restore(ckpt->parameters, ckpt->method_state);
    std::vector<float> parameters = ckpt->parameters;
    if (which == "best") {
      if (!ckpt->best_by_validation)
        throw std::runtime_error(path + " has no best-by-validation parameters (no validation ran yet)");
      parameters = ckpt->best_by_validation->parameters;
    }
    // (path, version, env steps, parameters) of each evaluation
    std::vector<std::tuple<std::string, uint64_t, uint64_t, std::vector<float>>> scored;
    if (which == "validated") {
      for (auto& [file, kept] : learner::load_checkpoints(paths.validated())) {
        if (kept.model_signature != method->model_signature())
          throw std::runtime_error(file + " holds a different model than " + paths.config() + " builds");
        scored.emplace_back(file, kept.version, kept.env_steps, std::move(kept.parameters));
      }
      if (scored.empty())
        throw std::runtime_error("no validated parameters in " + paths.validated() +
                                 ": the run needs evaluation.keep_validated_parameters");
      std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return std::get<2>(a) < std::get<2>(b); });
    } else {
      scored.emplace_back(path, ckpt->version, ckpt->env_steps, std::move(parameters));
    }
    if (!*seed_option) seed = learner::final_test_seed(cfg);
    const learner::Evaluator evaluator = layout_seeds.empty()
                                             ? learner::Evaluator(cfg, env::split_from_name(split_name))
                                             : learner::Evaluator(cfg, layouts);
    for (auto& [file, version, env_steps, flat] : scored) {
      methods::ParameterView view;
      view.version = version;
      view.flat = flat.data();
      view.size = static_cast<int64_t>(flat.size());
      view.state = method->actor_state();
      const learner::EvaluationResult r = evaluator.run(view, seed);
      const nlohmann::json out{{"run_dir", run_dir},         {"checkpoint", file},          {"env_steps", env_steps},
                               {"parameters", which},        {"split", layouts_name},       {"episodes", r.episodes},
                               {"success_rate", r.success_rate}, {"average_return", r.average_return},
                               {"episode_length", r.episode_length}, {"rooms_reached", r.rooms_reached}};
      std::printf("%s\n", out.dump().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-evaluate: %s\n", e.what());
    return 1;
  }
  return 0;
}
