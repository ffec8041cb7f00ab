#pragma once
// On-policy option episodes for the heatmap tool: uniformly random options
// from the layout's reachable cells, the policy sampling its actions, 256
// episodes stepped together.
#include <cstdint>
#include <vector>

#include "common/env/random.h"
#include "tools/heatmap/bootstrap.h"
#include "tools/heatmap/cell_map.h"
#include "tools/heatmap/map_geometry.h"
#include "tools/heatmap/option_model.h"

namespace irvic::heatmap {

// Episodes the heatmap tool's bootstrap resamples together: a multiple of
// the 256 stepped at once.
constexpr int kEpisodesPerBlock = 1024;

// Per option: the necessary option information summed per cell, the visits
// per cell, and how often each cell ended an episode; the first two also per
// block of kEpisodesPerBlock episodes, for bootstrap intervals.
struct OptionVisits {
  std::vector<CellMap> information, visits, final_states;
  EpisodeBlocks blocks;
  OptionVisits(int options, int width, int height)
      : information(options, CellMap(width, height)),
        visits(options, CellMap(width, height)),
        final_states(options, CellMap(width, height)),
        blocks(options, width, height, kEpisodesPerBlock) {}
};

// `count` episodes of `episode_spec` (its spawns; the geometry's layout),
// returning the empowerment in nats: IR-VIC's mean log q(omega | s_0, s_f) +
// log K, DIAYN's best step's mean log q(omega | s_t+1) + log K. With `record`,
// the information per cell (IR-VIC: KL(p(z | omega, x_1..t) || N(0, I));
// DIAYN: KL(pi(. | x, omega) || the options' mixture)) and the final states
// are added to it.
double run_option_episodes(const OptionModel& model, const MapGeometry& geometry, const env::EnvSpec& episode_spec,
                           uint64_t env_seed, int count, env::Rng& rng, OptionVisits* record);

// The information of every reachable free cell, averaged over the 4
// directions and the options, from a zero GRU state on the single
// observation (no sampling); NaN elsewhere.
CellMap exact_information_map(const OptionModel& model, const MapGeometry& geometry);

}  // namespace irvic::heatmap
