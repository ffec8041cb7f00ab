#include "learner/evaluation_schedule.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/env/seed_streams.h"
#include "learner/line_files.h"
#include "learner/run_paths.h"

namespace irvic::learner {
namespace fs = std::filesystem;

bool better_validation(const EvaluationResult& candidate, const EvaluationResult& best) {
  return candidate.success_rate > best.success_rate ||
         (candidate.success_rate == best.success_rate && candidate.average_return > best.average_return);
}

std::unique_ptr<EvaluationSchedule> EvaluationSchedule::make(const proto::RunConfig& config, std::string run_dir,
                                                             std::function<double()> elapsed_s) {
  if (config.evaluation().interval_env_steps() == 0) return nullptr;
  return std::unique_ptr<EvaluationSchedule>(new EvaluationSchedule(config, std::move(run_dir), std::move(elapsed_s)));
}

EvaluationSchedule::EvaluationSchedule(const proto::RunConfig& config, std::string run_dir,
                                       std::function<double()> elapsed_s)
    : config_(config),
      run_dir_(std::move(run_dir)),
      elapsed_s_(std::move(elapsed_s)),
      validator_(config, env::LayoutSplit::Validation),
      tester_(config, env::LayoutSplit::Test),
      worker_([this] { work(); }) {}

EvaluationSchedule::~EvaluationSchedule() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return in_line_.empty() || failure_; });
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void EvaluationSchedule::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return stopping_ || (!in_line_.empty() && !failure_); });
    if (stopping_) return;
    const Validation& v = in_line_.front();  // deque: stays put while others are pushed behind it
    lock.unlock();
    std::exception_ptr failure;
    try {
      validate(v);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (failure) {
      failure_ = failure;
    } else {
      in_line_.pop_front();
    }
    changed_.notify_all();
  }
}

void EvaluationSchedule::wait_idle() const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return in_line_.empty() || failure_; });
  if (failure_) std::rethrow_exception(failure_);
}

void EvaluationSchedule::schedule_after(uint64_t env_steps) {
  const uint64_t interval = config_.evaluation().interval_env_steps();
  next_validation_steps_ = (env_steps / interval + 1) * interval;
}

size_t EvaluationSchedule::start_at(uint64_t env_steps) {
  schedule_after(env_steps);
  const std::string path = RunPaths(run_dir_).evaluation_csv();
  if (!fs::exists(path)) return 0;
  const std::vector<std::string> lines = complete_lines(path);
  std::vector<std::string> kept;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i == 0) {  // the header stays
      kept.push_back(lines[i]);
      continue;
    }
    uint64_t row_steps = 0;  // a row's first column is its env steps
    const std::string first = lines[i].substr(0, lines[i].find(','));
    try {
      row_steps = std::stoull(first);
    } catch (const std::exception&) {
      throw std::runtime_error(path + " line " + std::to_string(i + 1) + " is not an evaluation row ('" +
                               lines[i].substr(0, 40) + "'); move the file aside to resume");
    }
    if (row_steps <= env_steps) kept.push_back(lines[i]);
  }
  rewrite_lines(path, kept);
  return lines.size() - kept.size();
}

void EvaluationSchedule::append(const std::string& split, const std::string& parameters, uint64_t version,
                                uint64_t env_steps, double elapsed_s, const EvaluationResult& r) const {
  const std::string path = RunPaths(run_dir_).evaluation_csv();
  const bool fresh = !fs::exists(path);
  std::ofstream f(path, std::ios::app);
  if (fresh) {
    f << "env_steps,version,split,parameters,episodes,success_rate,average_return,episode_length,elapsed_s,"
         "rooms_reached\n";
  }
  f << env_steps << ',' << version << ',' << split << ',' << parameters << ',' << r.episodes << ',' << r.success_rate
    << ',' << r.average_return << ',' << r.episode_length << ',' << elapsed_s << ',' << r.rooms_reached << '\n';
}

void EvaluationSchedule::maybe_validate(const methods::ParameterView& current, uint64_t env_steps) {
  if (env_steps < next_validation_steps_) return;
  schedule_after(env_steps);
  Validation v;
  v.parameters.assign(current.flat, current.flat + current.size);
  v.view = current;
  v.view.flat = v.parameters.data();  // a vector's buffer stays put when the vector moves
  v.env_steps = env_steps;
  v.elapsed_s = elapsed_s_();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
    in_line_.push_back(std::move(v));
  }
  changed_.notify_all();
}

void EvaluationSchedule::validate(const Validation& v) {
  const EvaluationResult r = validator_.run(v.view, env::seed_streams::validation_actions(config_.seed(), v.env_steps));
  append("validation", "current", v.view.version, v.env_steps, v.elapsed_s, r);
  if (keep_) keep_(v.view.version, v.env_steps, v.parameters);
  spdlog::info("validation at {} env steps (v{}): success {:.3f}, return {:.3f}, rooms reached {:.2f} over {} episodes",
               v.env_steps, v.view.version, r.success_rate, r.average_return, r.rooms_reached, r.episodes);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!best_ || better_validation(r, best_->validation)) {
    best_ = wire::BestByValidation{v.view.version, v.env_steps, r, v.parameters};
  }
}

void EvaluationSchedule::final_test(const methods::ParameterView& current, uint64_t env_steps) {
  wait_idle();
  const uint64_t seed = final_test_seed(config_);
  const EvaluationResult final_r = tester_.run(current, seed);
  append("test", "final", current.version, env_steps, elapsed_s_(), final_r);
  auto result_json = [](const EvaluationResult& r) {
    return nlohmann::json{{"episodes", r.episodes},
                          {"success_rate", r.success_rate},
                          {"average_return", r.average_return},
                          {"episode_length", r.episode_length},
                          {"rooms_reached", r.rooms_reached}};
  };
  nlohmann::json json{{"run", config_.name()},
                      {"env_steps", env_steps},
                      {"elapsed_s", elapsed_s_()},
                      {"final", {{"version", current.version}, {"test", result_json(final_r)}}}};
  if (best_) {
    methods::ParameterView best = current;
    best.version = best_->version;
    best.flat = best_->parameters.data();
    const EvaluationResult best_r = tester_.run(best, seed);
    append("test", "best_validation", best_->version, best_->env_steps, elapsed_s_(), best_r);
    json["best"] = {{"rule", kBestRule},
                    {"version", best_->version},
                    {"env_steps", best_->env_steps},
                    {"validation", result_json(best_->validation)},
                    {"test", result_json(best_r)}};
  }
  const std::string path = RunPaths(run_dir_).evaluation_json();
  std::ofstream(path + ".tmp") << json.dump() << "\n";
  fs::rename(path + ".tmp", path);
  spdlog::info("test: final success {:.3f}, return {:.3f}; written to {}", final_r.success_rate,
               final_r.average_return, path);
}

std::optional<wire::BestByValidation> EvaluationSchedule::checkpoint_state() const {
  wait_idle();
  std::lock_guard<std::mutex> lock(mutex_);
  return best_;
}

void EvaluationSchedule::restore(const std::optional<wire::BestByValidation>& best, int64_t parameter_count) {
  if (!best || static_cast<int64_t>(best->parameters.size()) != parameter_count) return;
  std::lock_guard<std::mutex> lock(mutex_);
  best_ = best;
}

}  // namespace irvic::learner
