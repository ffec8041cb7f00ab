// irvic-heatmap --run-dir DIR [--episodes N] [--seed S] [--out FILE.json]: necessary
// option information per cell of an option-discovery run
// (shared/design/algorithm.md section 3), written as JSON for
// tools/plot_heatmap.py:
//   value   on-policy, uniformly random spawns and options: per cell the
//           total information over visits / visits, per option, averaged over
//           options, normalized to [0, 1]. IR-VIC: KL(p(z | omega, x_1..t) ||
//           N(0, I)); DIAYN: KL(pi(. | x, omega) || mean over omega of pi)
//   exact   the same from every free cell, direction and option, the encoder
//           on the single observation from a zero state (no sampling)
//   final   per option, how often each cell is the final state
// It prints the empowerment (with the spawns the run trained with) and, for
// FourRooms, the ratio of the mean value over the doorway cells to the mean
// over all visited cells, and a rank-based statistic that does not rest on
// the map's minimum cell: the doorway percentile, the mean over doorway cells
// of the fraction of valued cells below them (ties count half): 0.5 where
// doorways are typical cells, 1 where they are the map's brightest; and
// the doorway AUC (P(a doorway cell outshines a cell inside the rooms, away
// from the doorways), ties half) with its bootstrap 95% interval over the
// map's episodes, resampled in blocks of kEpisodesPerBlock.
// --expect NAME>=VALUE (repeatable) adds a last line saying whether the
// figures landed in the expected range (tools/heatmap/expectations.h).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/config/run_config.h"
#include "common/models/threads.h"
#include "tools/heatmap/cell_map.h"
#include "tools/heatmap/expectations.h"
#include "tools/heatmap/map_geometry.h"
#include "tools/heatmap/option_episodes.h"
#include "tools/heatmap/option_model.h"
#include "learner/run_paths.h"

using namespace irvic;
using namespace irvic::heatmap;

namespace {

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

std::vector<std::string> ascii_layout(const env::Layout& layout) {
  std::vector<std::string> rows;
  for (int y = 0; y < layout.grid.height(); ++y) {
    std::string row;
    for (int x = 0; x < layout.grid.width(); ++x) {
      const env::Cell c = layout.grid.at({x, y});
      row += c.type == env::ObjectType::Wall ? '#' : c.type == env::ObjectType::Door ? 'D' : '.';
    }
    rows.push_back(row);
  }
  return rows;
}

// A map's doorway figures (FourRooms; NaN elsewhere), on-policy and exact.
struct DoorwayFigures {
  double ratio = NAN, ratio_exact = NAN, percentile = NAN, percentile_exact = NAN, auc = NAN, auc_exact = NAN;
  EpisodeBlocks::Interval auc_interval{NAN, NAN};  // the on-policy AUC's bootstrap 95% interval
};

DoorwayFigures doorway_figures(const CellMap& value, const CellMap& exact, const OptionVisits& visits,
                               int bootstrap_resamples, uint64_t seed) {
  DoorwayFigures f;
  f.ratio = doorway_ratio(value);
  f.ratio_exact = doorway_ratio(exact);
  f.percentile = doorway_percentile(value);
  f.percentile_exact = doorway_percentile(exact);
  f.auc = doorway_auc(value);
  f.auc_exact = doorway_auc(exact);
  // The on-policy map is a sample of episodes: its AUC's 95% interval.
  if (visits.blocks.blocks() >= 2) f.auc_interval = visits.blocks.interval(doorway_auc, bootstrap_resamples, seed);
  return f;
}

struct MapSummary {
  std::string objective;  // IR-VIC, VIC or DIAYN
  int K = 0;
  int episodes = 0, empowerment_episodes = 0, bootstrap_resamples = 0;
  double empowerment = 0;
  DoorwayFigures doorways;
};

void write_json(const std::string& path, const OptionModel& model, const MapGeometry& geometry, const MapSummary& s,
                const CellMap& value, const CellMap& exact, const OptionVisits& visits) {
  const DoorwayFigures& d = s.doorways;
  nlohmann::json out;
  out["run"] = model.config.name();
  out["env"] = geometry.spec.name();
  out["objective"] = s.objective;
  out["beta"] = model.options().beta();
  out["checkpoint"] = model.checkpoint;
  out["K"] = s.K;
  out["episodes"] = s.episodes;
  out["empowerment_episodes"] = s.empowerment_episodes;
  out["empowerment"] = s.empowerment;
  out["doorway_ratio"] = finite_or_null(d.ratio);
  out["doorway_ratio_exact"] = finite_or_null(d.ratio_exact);
  out["doorway_percentile"] = finite_or_null(d.percentile);
  out["doorway_percentile_exact"] = finite_or_null(d.percentile_exact);
  out["doorway_auc"] = finite_or_null(d.auc);
  out["doorway_auc_low"] = finite_or_null(d.auc_interval.low);
  out["doorway_auc_high"] = finite_or_null(d.auc_interval.high);
  out["doorway_auc_exact"] = finite_or_null(d.auc_exact);
  out["bootstrap_resamples"] = s.bootstrap_resamples;
  out["episodes_per_block"] = kEpisodesPerBlock;
  out["options_reached"] = finite_or_null(model.options_reached);
  out["layout"] = ascii_layout(geometry.layout);
  out["value"] = value.rows();
  out["exact"] = exact.rows();
  nlohmann::json finals = nlohmann::json::array();
  for (int k = 0; k < s.K; ++k) finals.push_back(visits.final_states[k].rows());
  out["final_states"] = finals;
  std::ofstream(path) << out.dump() << "\n";
}

// The summary line, and with expectations the verdict line.
void print_summary(const OptionModel& model, const MapSummary& s, const std::string& out_path,
                   const std::vector<Expectation>& expected) {
  const DoorwayFigures& d = s.doorways;
  char beta[32];
  std::snprintf(beta, sizeof(beta), "%g", model.options().beta());
  const std::string method = model.diayn ? "DIAYN" : s.objective + " (beta " + beta + ")";
  std::printf("%s: %s, K %d, empowerment %.3f nats over %d episodes, map over %d episodes",
              model.config.name().c_str(), method.c_str(), s.K, s.empowerment, s.empowerment_episodes, s.episodes);
  if (std::isfinite(d.ratio)) {
    std::printf(
        ", doorway ratio %.2f (exact map %.2f), doorway percentile %.2f (exact map %.2f), doorway AUC %.3f "
        "[%.3f, %.3f] (exact map %.3f)",
        d.ratio, d.ratio_exact, d.percentile, d.percentile_exact, d.auc, d.auc_interval.low, d.auc_interval.high,
        d.auc_exact);
  }
  if (std::isfinite(model.options_reached)) std::printf(", options reached %g", model.options_reached);
  std::printf("\nwrote %s\n", out_path.c_str());
  if (expected.empty()) return;
  const std::map<std::string, double> figures{{"K", s.K},
                                              {"empowerment", s.empowerment},
                                              {"doorway_ratio", d.ratio},
                                              {"doorway_ratio_exact", d.ratio_exact},
                                              {"doorway_percentile", d.percentile},
                                              {"doorway_percentile_exact", d.percentile_exact},
                                              {"doorway_auc", d.auc},
                                              {"doorway_auc_low", d.auc_interval.low},
                                              {"doorway_auc_exact", d.auc_exact},
                                              {"options_reached", model.options_reached}};
  std::printf("%s\n", check_expectations(expected, figures).line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Heatmaps of necessary option information of an irvic option-discovery run"};
  std::string run_dir, out_path, checkpoint_dir;
  // The doorway ratio divides by (mean - min) of the normalized map, so a noisy
  // minimum cell pulls it down: 2048 episodes gave 1.41-2.25 for one artifact,
  // 262144 gave 1.94-2.03 (results/log.md).
  int episodes = 262144;
  int empowerment_episodes = 16384;
  uint64_t seed = 12345;
  app.add_option("--run-dir", run_dir, "the pretraining run")->required();
  std::string parameters = "artifact";
  auto* parameters_option =
      app.add_option("--parameters", parameters,
                     "artifact (the transfer artifact's, default) or final (the run's last checkpoint)")
          ->check(CLI::IsMember({"artifact", "final"}));
  app.add_option("--checkpoint-dir", checkpoint_dir, "where to load parameters from instead")
      ->excludes(parameters_option);
  app.add_option("--episodes", episodes, "on-policy option episodes for the map")->check(CLI::PositiveNumber);
  app.add_option("--empowerment-episodes", empowerment_episodes, "on-policy option episodes for the empowerment")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "spawns, options and actions");
  int bootstrap_resamples = 1000;
  app.add_option("--bootstrap-resamples", bootstrap_resamples,
                 "resamples of the map's episodes (blocks of " + std::to_string(kEpisodesPerBlock) +
                     ") for the doorway AUC's 95% interval")
      ->check(CLI::Range(2, 100000));
  app.add_option("--out", out_path, "output JSON (default: <run-dir>/heatmap.json)");
  std::vector<std::string> expect_texts;
  app.add_option("--expect", expect_texts, "NAME>=VALUE or NAME<=VALUE: print whether the run is in this range");
  CLI11_PARSE(app, argc, argv);
  models::use_single_thread();
  torch::manual_seed(seed);  // the z noise: a map is a function of --seed
  if (checkpoint_dir.empty()) {
    const learner::RunPaths paths(run_dir);
    checkpoint_dir = parameters == "final" ? paths.checkpoints() : paths.artifact();
  }
  if (out_path.empty()) out_path = learner::RunPaths(run_dir).heatmap_json();

  try {
    std::vector<Expectation> expected;
    for (const auto& t : expect_texts) expected.push_back(parse_expectation(t));
    const OptionModel model = load_option_model(run_dir, checkpoint_dir);
    env::Rng rng(seed);
    const MapGeometry geometry = map_geometry(model.config, rng);
    MapSummary summary;
    summary.K = model.num_options;
    summary.episodes = episodes;
    summary.empowerment_episodes = empowerment_episodes;
    summary.bootstrap_resamples = bootstrap_resamples;
    summary.objective = model.diayn ? "DIAYN" : (model.options().beta() > 0 ? "IR-VIC" : "VIC");

    OptionVisits visits(summary.K, geometry.width, geometry.height);
    run_option_episodes(model, geometry, geometry.spec, seed + 1, episodes, rng, &visits);
    // The empowerment is measured where the options were trained to start.
    summary.empowerment = run_option_episodes(model, geometry, config::env_spec(model.config), seed + 2,
                                              empowerment_episodes, rng, nullptr);
    CellMap value = per_option_mean(visits.information, visits.visits);
    normalize(value);
    CellMap exact = exact_information_map(model, geometry);
    normalize(exact);
    if (geometry.spec.family == env::Family::FourRooms) {
      summary.doorways = doorway_figures(value, exact, visits, bootstrap_resamples, seed + 3);
    }
    write_json(out_path, model, geometry, summary, value, exact, visits);
    print_summary(model, summary, out_path, expected);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-heatmap: %s\n", e.what());
    return 1;
  }
  return 0;
}
