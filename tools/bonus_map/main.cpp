// irvic-bonus-map --config TRANSFER_CONFIG [--set FIELD=VALUE ...] [--layouts N]:
// where a transfer run's frozen-model bonus b(x) is large, without training.
// Over the first N validation layouts of the run's env, the agent is put on
// every cell it can stand on (floor, the goal and doors, the door it stands
// on open) facing each direction, and the bonus model scores the
// observation. Prints one JSON line: the mean b over all those states, at
// doorways (door cells), at the cells in front of or behind a door (one step
// from it) and in room interiors (every other cell), and the doorway /
// interior ratio, and quantiles of b over all states (a few cells with a
// large b can be farmed: kappa b / sqrt(c) summed over c visits grows without
// bound). COUNT and HEURISTIC have b = 1 everywhere (their ratio is
// 1); their bonus differs only through kappa and the visit count.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/bonus/state_bonus.h"
#include "common/config/run_config.h"
#include "common/env/encoding.h"
#include "common/env/layout_sets.h"
#include "common/methods/registry.h"
#include "common/models/threads.h"
#include "learner/frozen_models.h"

using namespace irvic;

namespace {

struct Sum {
  double total = 0.0;
  long n = 0;
  void add(double v) {
    total += v;
    ++n;
  }
  double mean() const { return n ? total / n : 0.0; }
};

bool next_to_door(const env::Grid& g, env::Vec2 p) {
  for (const env::Vec2 d : env::kForward) {
    const env::Vec2 q = p + d;
    if (g.contains(q) && g.at(q).type == env::ObjectType::Door) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Map a transfer run's frozen-model exploration bonus b(x) over the cells of held-out layouts"};
  std::string config_path;
  std::vector<std::string> sets;
  int layouts = 64;
  app.add_option("--config", config_path, "the transfer run's config (its bonus and pretrained_run)")->required();
  app.add_option("--set", sets, "config override FIELD=VALUE (repeatable)");
  app.add_option("--layouts", layouts, "validation layouts to map")->check(CLI::Range(1, 4096));
  CLI11_PARSE(app, argc, argv);
  models::use_single_thread();
  try {
    auto config = config::load_run_config(config_path);
    config::apply_overrides(config, sets);
    config::validate(config);
    if (!config.method().has_goal()) throw std::invalid_argument(config_path + " is not a transfer (goal) config");
    const auto& b = config.method().goal().bonus();
    const auto frozen = learner::load_frozen_model(config);
    const env::EnvSpec spec = config::env_spec(config);
    const env::ObservationLayout layout(spec.view_size);
    auto model = methods::make_state_bonus_model(b, frozen ? &*frozen : nullptr, layout);

    env::LayoutChoice choice = config::evaluation_layout_choice(config, env::LayoutSplit::Validation);
    env::LayoutPool pool(spec, choice);
    const env::ObservationEncoder encoder(spec.view_size);
    env::Rng unused(0);
    Sum all, doorway, beside_door, interior;
    std::vector<float> obs, values, every_b;
    std::vector<int> kind;  // 0 interior, 1 beside a door, 2 doorway
    for (int l = 0; l < layouts; ++l) {
      const env::Layout& lay = pool.layout(pool.next_seed(unused));
      env::GridWorld world;
      world.load(lay, 1);
      obs.clear();
      kind.clear();
      for (int y = 0; y < lay.grid.height(); ++y) {
        for (int x = 0; x < lay.grid.width(); ++x) {
          const env::Vec2 p{x, y};
          const env::Cell c = lay.grid.at(p);
          const bool door = c.type == env::ObjectType::Door;
          if (!door && c.type != env::ObjectType::Empty && c.type != env::ObjectType::Goal) continue;
          if (door) world.mutable_grid().at(p).state = env::DoorState::Open;
          for (int d = 0; d < env::kNumDirections; ++d) {
            world.set_agent(p, d);
            obs.resize(obs.size() + static_cast<size_t>(layout.size));
            encoder.encode(world, obs.data() + obs.size() - layout.size);
            kind.push_back(door ? 2 : next_to_door(lay.grid, p) ? 1 : 0);
          }
          if (door) world.mutable_grid().at(p) = c;
        }
      }
      const int n = static_cast<int>(kind.size());
      values.assign(static_cast<size_t>(n), 1.0f);
      if (model) model->compute(obs.data(), n, values.data());
      for (int i = 0; i < n; ++i) {
        all.add(values[i]);
        every_b.push_back(values[i]);
        (kind[i] == 2 ? doorway : kind[i] == 1 ? beside_door : interior).add(values[i]);
      }
    }
    std::sort(every_b.begin(), every_b.end());
    const auto quantile = [&](double q) {
      return every_b.empty() ? 0.0 : every_b[static_cast<size_t>(q * static_cast<double>(every_b.size() - 1))];
    };
    const nlohmann::ordered_json out{
        {"config", config_path},
        {"bonus", proto::BonusConfig::Kind_Name(b.kind())},
        {"layouts", layouts},
        {"states", all.n},
        {"mean_b", all.mean()},
        {"doorway_mean_b", doorway.mean()},
        {"beside_door_mean_b", beside_door.mean()},
        {"interior_mean_b", interior.mean()},
        {"doorway_interior_ratio", interior.mean() > 0 ? doorway.mean() / interior.mean() : 0.0},
        {"b_p50", quantile(0.5)},
        {"b_p90", quantile(0.9)},
        {"b_p99", quantile(0.99)},
        {"b_max", quantile(1.0)},
        {"kappa", b.kappa()}};
    std::printf("%s\n", out.dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-bonus-map: %s\n", e.what());
    return 1;
  }
  return 0;
}
