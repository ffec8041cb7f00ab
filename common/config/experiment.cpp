#include "common/config/experiment.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <google/protobuf/util/message_differencer.h>

#include "common/config/config_error.h"
#include "common/config/run_config.h"
#include "common/config/text_format.h"
#include "common/methods/method_configs.h"

namespace irvic::config {
namespace {

// The config at root/path with `sets` applied and validated; the problem in
// words when it cannot be.
std::optional<RunConfig> checked_config(const std::string& root, const std::string& path,
                                        const std::vector<std::string>& sets, const std::string& who,
                                        std::vector<std::string>& problems) {
  if (path.empty()) {
    problems.push_back(who + " has no config");
    return std::nullopt;
  }
  try {
    RunConfig c = load_run_config((std::filesystem::path(root) / path).string());
    apply_overrides(c, sets);
    validate(c);
    return c;
  } catch (const std::exception& e) {
    problems.push_back(who + ": " + e.what());
    return std::nullopt;
  }
}

std::vector<std::string> sets_of(const proto::Pretraining& p) { return {p.set().begin(), p.set().end()}; }

bool needs_encoder(proto::BonusConfig::Kind kind) {
  return kind == proto::BonusConfig::IRVIC || kind == proto::BonusConfig::DIAYN ||
         kind == proto::BonusConfig::INFOBOT;
}

// The overrides of one side of an ablation difference on transfer env `env`:
// the entry for that env, else the general one.
std::vector<std::string> side_on(const google::protobuf::RepeatedPtrField<proto::Overrides>& side,
                                 const std::string& env) {
  const proto::Overrides* general = nullptr;
  for (const auto& o : side) {
    if (o.env() == env) return {o.set().begin(), o.set().end()};
    if (o.env().empty()) general = &o;
  }
  if (!general) return {};
  return {general->set().begin(), general->set().end()};
}

void ablation_problems(const proto::Experiment& experiment, const std::set<std::string>& env_keys,
                       const std::set<std::string>& method_keys, const std::string& repo_root,
                       std::vector<std::string>& problems) {
  const auto& a = experiment.ablation();
  if (!env_keys.count(a.env())) problems.push_back("ablation: no transfer env has key '" + a.env() + "'");
  if (!method_keys.count(a.method())) problems.push_back("ablation: no transfer method has key '" + a.method() + "'");
  if (a.seeds() < 1) problems.push_back("ablation: seeds must be at least 1");
  if (a.difference_size() == 0) problems.push_back("ablation has no difference");
  std::set<std::string> keys;
  for (const auto& d : a.difference()) {
    const std::string who = "ablation difference '" + d.key() + "'";
    if (d.key().empty()) problems.push_back("an ablation difference has no key");
    if (!keys.insert(d.key()).second) problems.push_back(who + " is listed twice");
    if (d.what().empty() || d.ours_what().empty()) problems.push_back(who + " needs what and ours_what");
    for (const auto* side : {&d.ours(), &d.theirs()}) {
      for (const auto& o : *side) {
        if (!o.env().empty() && !env_keys.count(o.env())) {
          problems.push_back(who + ": no transfer env has key '" + o.env() + "'");
        }
      }
    }
    // Every env's config takes either side's overrides.
    for (const auto& e : experiment.transfer_env()) {
      checked_config(repo_root, e.config(), side_on(d.ours(), e.key()), who + ", ours on " + e.key(), problems);
      checked_config(repo_root, e.config(), side_on(d.theirs(), e.key()), who + ", the authors' on " + e.key(),
                     problems);
    }
  }
}

void comparison_problems(const proto::Comparison& c, const std::string& repo_root, std::vector<std::string>& problems) {
  const std::string who = "comparison '" + c.name() + "'";
  if (c.name().empty()) problems.push_back("a comparison has no name");
  if (c.title().empty()) problems.push_back(who + " has no title");
  if (c.seed_size() == 0) problems.push_back(who + " has no seed");
  if (c.variant_size() == 0) problems.push_back(who + " has no variant");
  std::set<std::string> names;
  for (const auto& v : c.variant()) {
    const std::string where = who + ", variant '" + v.name() + "'";
    if (v.name().empty() || v.label().empty()) problems.push_back(who + ": a variant needs a name and a label");
    if (!names.insert(v.name()).second) problems.push_back(where + " is listed twice");
    if (v.learners() < 1 || v.actors() < v.learners() || v.actors() % v.learners() != 0) {
      problems.push_back(where + ": actors (" + std::to_string(v.actors()) + ") must be a positive multiple of learners (" +
                         std::to_string(v.learners()) + ")");
    }
    std::vector<std::string> sets(c.set().begin(), c.set().end());
    sets.insert(sets.end(), v.set().begin(), v.set().end());
    checked_config(repo_root, c.config(), sets, where, problems);
  }
}

// What is wrong with `encoder` as the frozen model of a `bonus` bonus ("" if nothing).
std::string encoder_misfit(const proto::Experiment& experiment, const std::string& repo_root, proto::BonusConfig::Kind bonus,
                           const std::string& encoder) {
  const auto p = find_pretraining(experiment, encoder);
  if (!p) return "encoder '" + encoder + "' is no pretraining run of this manifest";
  std::vector<std::string> ignored;  // its own problems are reported with the pretraining runs
  const auto c = checked_config(repo_root, p->config(), sets_of(*p), "", ignored);
  if (!c) return "";
  // The bonus's source method, and for option discovery the objective the bonus names.
  const bool fits = c->method().method_case() == methods::bonus_source_method(bonus) &&
                    (!c->method().has_options() ||
                     (c->method().options().objective() == proto::OptionConfig::DIAYN) == (bonus == proto::BonusConfig::DIAYN));
  return fits ? "" : "encoder '" + encoder + "' is not a " + proto::BonusConfig::Kind_Name(bonus) + " pretraining run";
}

// Each transfer method: a key and label, an entry per env, and an encoder
// of the right pretraining method where its bonus needs one.
std::set<std::string> transfer_method_problems(const proto::Experiment& experiment, const std::set<std::string>& env_keys,
                                               const std::string& repo_root, std::vector<std::string>& problems) {
  std::set<std::string> method_keys;
  for (const auto& m : experiment.transfer_method()) {
    const std::string who = "transfer method '" + m.key() + "'";
    if (m.key().empty()) problems.push_back("a transfer method has no key");
    if (!method_keys.insert(m.key()).second) problems.push_back(who + " is listed twice");
    if (m.label().empty()) problems.push_back(who + " has no label");
    std::set<std::string> covered;
    for (const auto& on : m.env()) {
      const std::string where = who + " on '" + on.env() + "'";
      if (!env_keys.count(on.env())) problems.push_back(where + ": no transfer env has that key");
      if (!covered.insert(on.env()).second) problems.push_back(where + " is listed twice");
      if (!std::isfinite(on.kappa()) || on.kappa() < 0) problems.push_back(where + ": kappa must be >= 0");
      if (!needs_encoder(m.bonus())) {
        if (!on.encoder().empty()) problems.push_back(where + ": a " + proto::BonusConfig::Kind_Name(m.bonus()) +
                                                      " bonus has no encoder, yet '" + on.encoder() + "' is named");
        continue;
      }
      if (on.encoder().empty()) {
        problems.push_back(where + ": a " + proto::BonusConfig::Kind_Name(m.bonus()) + " bonus needs an encoder");
        continue;
      }
      if (const std::string misfit = encoder_misfit(experiment, repo_root, m.bonus(), on.encoder()); !misfit.empty()) {
        problems.push_back(where + ": " + misfit);
      }
    }
    if (m.supplementary() && covered.empty()) problems.push_back(who + " runs on no transfer env");
    for (const auto& k : env_keys) {
      if (!covered.count(k) && !m.supplementary()) problems.push_back(who + " has no entry for transfer env '" + k + "'");
    }
  }
  return method_keys;
}

}  // namespace

proto::Experiment load_experiment(const std::string& path) {
  // A manifest on its base, that on its own base, ...: a few levels at most.
  constexpr int kMaxBases = 8;
  std::vector<proto::Experiment> chain;
  std::string at = path;
  for (;;) {
    if (static_cast<int>(chain.size()) > kMaxBases) {
      throw ConfigError(path + ": more than " + std::to_string(kMaxBases) + " bases in a row (is the chain circular?)");
    }
    chain.emplace_back();
    parse_text_format(read_text_file(at, "experiment manifest"), at, chain.back());
    if (!chain.back().has_base()) break;
    // A base is named relative to the manifest that names it.
    at = (std::filesystem::path(at).parent_path() / chain.back().base()).string();
  }
  proto::Experiment merged;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) merged.MergeFrom(*it);
  merged.clear_base();
  return merged;
}

std::optional<proto::Pretraining> find_pretraining(const proto::Experiment& experiment, const std::string& name) {
  for (const auto& p : experiment.pretraining()) {
    if (p.name() == name) return p;
  }
  if (!experiment.has_beta_sweep()) return std::nullopt;
  const auto& sweep = experiment.beta_sweep();
  const std::string& prefix = sweep.name_prefix();
  if (prefix.empty() || name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string beta = name.substr(prefix.size());
  char* end = nullptr;
  const double value = std::strtod(beta.c_str(), &end);
  if (end != beta.c_str() + beta.size() || !std::isfinite(value) || value < 0) return std::nullopt;
  proto::Pretraining p;
  p.set_name(name);
  p.set_config(sweep.config());
  for (const auto& s : sweep.set()) p.add_set(s);
  p.add_set(sweep.beta_field() + "=" + beta);
  return p;
}

std::optional<proto::Pretraining> listed_run_training_the_same(const proto::Experiment& experiment,
                                                                const proto::Pretraining& run,
                                                                const std::string& repo_root) {
  const auto resolved = [&](const proto::Pretraining& p) {
    RunConfig c = load_run_config((std::filesystem::path(repo_root) / p.config()).string());
    apply_overrides(c, sets_of(p));
    return c;
  };
  for (const auto& p : experiment.pretraining()) {
    if (p.name() == run.name()) return std::nullopt;
  }
  const RunConfig wanted = resolved(run);
  for (const auto& p : experiment.pretraining()) {
    if (google::protobuf::util::MessageDifferencer::Equals(resolved(p), wanted)) return p;
  }
  return std::nullopt;
}

std::vector<std::string> experiment_problems(const proto::Experiment& experiment, const std::string& repo_root) {
  std::vector<std::string> problems;
  if (experiment.seeds() < 1) problems.push_back("seeds must be at least 1, got " + std::to_string(experiment.seeds()));

  std::set<std::string> pretraining_names;
  for (const auto& p : experiment.pretraining()) {
    const std::string who = "pretraining '" + p.name() + "'";
    if (p.name().empty()) problems.push_back("a pretraining run has no name");
    if (!pretraining_names.insert(p.name()).second) problems.push_back(who + " is listed twice");
    for (const auto& s : p.set()) {
      if (s.find_first_of(" \t\n") != std::string::npos) problems.push_back(who + ": override '" + s + "' has whitespace");
    }
    if (p.heatmap_episodes() < 0) problems.push_back(who + ": heatmap_episodes must not be negative");
    checked_config(repo_root, p.config(), sets_of(p), who, problems);
  }

  std::set<std::string> env_keys;
  for (const auto& e : experiment.transfer_env()) {
    const std::string who = "transfer env '" + e.key() + "'";
    if (e.key().empty()) problems.push_back("a transfer env has no key");
    if (!env_keys.insert(e.key()).second) problems.push_back(who + " is listed twice");
    if (e.total_env_steps() == 0) problems.push_back(who + " has no total_env_steps");
    if (e.validation_interval_env_steps() == 0) problems.push_back(who + " has no validation_interval_env_steps");
    if (e.held_out_layouts() < 0 || e.held_out_layouts() > 4096) {
      problems.push_back(who + ": held_out_layouts must be 0-4096 (irvic-evaluate's episodes)");
    }
    const auto c = checked_config(repo_root, e.config(), {}, who, problems);
    if (c && !c->method().has_goal()) problems.push_back(who + ": " + e.config() + " is not a goal (transfer) config");
  }

  const std::set<std::string> method_keys = transfer_method_problems(experiment, env_keys, repo_root, problems);

  if (experiment.has_beta_sweep()) {
    const auto& sweep = experiment.beta_sweep();
    if (sweep.name_prefix().empty()) problems.push_back("beta_sweep has no name_prefix");
    std::vector<std::string> sets(sweep.set().begin(), sweep.set().end());
    sets.push_back(sweep.beta_field() + "=0.01");
    checked_config(repo_root, sweep.config(), sets, "beta_sweep", problems);
    if (!env_keys.count(sweep.transfer_env())) {
      problems.push_back("beta_sweep: no transfer env has key '" + sweep.transfer_env() + "'");
    }
    if (!method_keys.count(sweep.method())) problems.push_back("beta_sweep: no transfer method has key '" + sweep.method() + "'");
    for (const double f : sweep.kappa_factor()) {
      if (!std::isfinite(f) || f <= 0) problems.push_back("beta_sweep: kappa_factor " + std::to_string(f) + " is not > 0");
    }
    if (sweep.kappa_factor_size() > 0 && sweep.kappa_seed_size() == 0) {
      problems.push_back("beta_sweep: kappa_factor without a kappa_seed to choose on");
    }
    for (const int s : sweep.kappa_seed()) {
      if (s >= 1 && s <= sweep.seeds()) {
        problems.push_back("beta_sweep: kappa_seed " + std::to_string(s) + " is one of the reported seeds 1.." +
                           std::to_string(sweep.seeds()) + "; choose kappa on other seeds");
      }
    }
    for (const auto& b : sweep.beta()) {
      char* end = nullptr;
      const double v = std::strtod(b.c_str(), &end);
      if (b.empty() || *end != '\0' || !(v >= 0)) problems.push_back("beta_sweep: beta '" + b + "' is not a number >= 0");
    }
  }
  for (const auto& f : experiment.pretraining_figure()) {
    if (f.path().empty()) problems.push_back("a pretraining_figure has no path");
    for (const auto& r : f.run()) {
      if (!find_pretraining(experiment, r)) {
        problems.push_back("pretraining_figure '" + f.path() + "': '" + r + "' is no pretraining run of this manifest");
      }
    }
  }
  if (experiment.has_statistics()) {
    const auto& st = experiment.statistics();
    if (!env_keys.count(st.env())) problems.push_back("statistics: no transfer env has key '" + st.env() + "'");
    if (!method_keys.count(st.method())) problems.push_back("statistics: no transfer method has key '" + st.method() + "'");
    for (const auto& m : experiment.transfer_method()) {
      if (m.key() == st.method() && m.supplementary()) {
        problems.push_back("statistics: '" + st.method() + "' is a supplementary row, outside the tests' family");
      }
    }
    if (!(st.alpha() > 0 && st.alpha() < 1)) problems.push_back("statistics: alpha must be in (0, 1)");
    if (!(st.level() > 0 && st.level() < 1)) problems.push_back("statistics: level must be in (0, 1)");
  }
  std::set<std::string> kappa_selection_names;
  for (const auto& k : experiment.kappa_selection()) {
    const std::string who = "kappa_selection '" + k.name() + "'";
    if (k.name().empty()) problems.push_back("a kappa_selection has no name");
    if (!kappa_selection_names.insert(k.name()).second) problems.push_back(who + " is listed twice");
    if (!env_keys.count(k.env())) problems.push_back(who + ": no transfer env has key '" + k.env() + "'");
    const proto::TransferMethod* method = nullptr;
    for (const auto& m : experiment.transfer_method()) {
      if (m.key() == k.method()) method = &m;
    }
    if (!method) problems.push_back(who + ": no transfer method has key '" + k.method() + "'");
    if (k.kappa_size() == 0) problems.push_back(who + " has no kappa to choose from");
    for (const double kappa : k.kappa()) {
      if (!std::isfinite(kappa) || kappa < 0) problems.push_back(who + ": kappa " + std::to_string(kappa) + " is not >= 0");
    }
    if (k.seed_size() == 0) problems.push_back(who + " has no seed");
    if (method && !k.encoder().empty()) {
      if (const std::string misfit = encoder_misfit(experiment, repo_root, method->bonus(), k.encoder()); !misfit.empty()) {
        problems.push_back(who + ": " + misfit);
      }
    }
  }
  std::set<int> tuning_seeds;
  for (const auto& k : experiment.kappa_selection()) tuning_seeds.insert(k.seed().begin(), k.seed().end());
  tuning_seeds.insert(experiment.beta_sweep().kappa_seed().begin(), experiment.beta_sweep().kappa_seed().end());
  std::set<int> confirmatory;
  for (const int s : experiment.confirmatory_seed()) {
    const std::string who = "confirmatory_seed " + std::to_string(s);
    if (!confirmatory.insert(s).second) problems.push_back(who + " is listed twice");
    if (s >= 1 && s <= experiment.seeds()) problems.push_back(who + " is an exploratory seed (1.." + std::to_string(experiment.seeds()) + ")");
    if (tuning_seeds.count(s)) problems.push_back(who + " is a tuning seed of a kappa selection or the beta sweep");
  }
  std::set<std::string> earlier_table_names;
  for (const auto& t : experiment.earlier_table1()) {
    const std::string who = "earlier_table1 '" + t.name() + "'";
    if (t.name().empty()) problems.push_back("an earlier_table1 has no name");
    if (!earlier_table_names.insert(t.name()).second) problems.push_back(who + " is listed twice");
    if (t.env_size() == 0) problems.push_back(who + " has no env");
    for (const auto& e : t.env()) {
      if (!env_keys.count(e)) problems.push_back(who + ": no transfer env has key '" + e + "'");
    }
    if (!t.name().empty() && !std::filesystem::is_directory(repo_root + "/results/jobs/" + t.name())) {
      problems.push_back(who + ": its jobs are not archived in results/jobs/" + t.name());
    }
  }
  if (experiment.has_ablation()) ablation_problems(experiment, env_keys, method_keys, repo_root, problems);
  std::set<std::string> comparison_names;
  for (const auto& c : experiment.comparison()) {
    if (!comparison_names.insert(c.name()).second) problems.push_back("comparison '" + c.name() + "' is listed twice");
    comparison_problems(c, repo_root, problems);
  }
  std::set<std::string> option_seed_names;
  for (const auto& o : experiment.option_seeds()) {
    const std::string who = "option_seeds '" + o.name() + "'";
    if (o.name().empty()) problems.push_back("an option_seeds study has no name");
    if (!option_seed_names.insert(o.name()).second) problems.push_back(who + " is listed twice");
    if (o.seed_size() == 0) problems.push_back(who + " has no seed");
    if (o.commit().empty()) {
      const auto c = checked_config(repo_root, o.config(), {o.set().begin(), o.set().end()}, who, problems);
      if (c && !c->method().has_options()) problems.push_back(who + ": " + o.config() + " is no option-discovery config");
    }
  }
  return problems;
}

}  // namespace irvic::config
