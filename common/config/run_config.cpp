#include "common/config/run_config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/config/text_format.h"
#include "common/config/validation.h"
#include "common/methods/method_configs.h"

namespace irvic::config {
namespace {

namespace pb = google::protobuf;

class CollectErrors final : public pb::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string source) : source_(std::move(source)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (first_.empty()) {
      first_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}
  const std::string& first() const { return first_; }

 private:
  std::string source_;
  std::string first_;
};


// Fills every optional sub-message so that defaults show up in to_text().
void materialize(pb::Message& m) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->containing_oneof() && !r->HasField(m, f)) continue;
      materialize(*r->MutableMessage(&m, f));
    } else if (!r->HasField(m, f)) {
      // Set scalars to their default explicitly so the saved config is complete.
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_INT32: r->SetInt32(&m, f, f->default_value_int32()); break;
        case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(&m, f, f->default_value_int64()); break;
        case pb::FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(&m, f, f->default_value_uint32()); break;
        case pb::FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(&m, f, f->default_value_uint64()); break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(&m, f, f->default_value_float()); break;
        case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(&m, f, f->default_value_double()); break;
        case pb::FieldDescriptor::CPPTYPE_BOOL: r->SetBool(&m, f, f->default_value_bool()); break;
        case pb::FieldDescriptor::CPPTYPE_STRING: r->SetString(&m, f, f->default_value_string()); break;
        case pb::FieldDescriptor::CPPTYPE_ENUM: r->SetEnum(&m, f, f->default_value_enum()); break;
        default: break;
      }
    }
  }
}

}  // namespace

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  if (!f) throw ConfigError(path + ": cannot open the " + what);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void parse_text_format(const std::string& text, const std::string& source, pb::Message& message) {
  pb::TextFormat::Parser parser;
  CollectErrors errors(source);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &message)) {
    throw ConfigError(errors.first().empty() ? source + ": cannot parse it" : errors.first());
  }
}

RunConfig parse_run_config(const std::string& text, const std::string& source) {
  RunConfig config;
  parse_text_format(text, source, config);
  if (!config.has_method()) config.mutable_method()->mutable_goal();
  materialize(config);
  return config;
}

RunConfig load_run_config(const std::string& path) { return parse_run_config(read_text_file(path, "config file"), path); }

void apply_override(RunConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set expects field.path=value, got '" + assignment + "'");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  pb::Message* m = &config;
  size_t start = 0;
  for (;;) {
    const size_t dot = path.find('.', start);
    const std::string name = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const pb::FieldDescriptor* f = m->GetDescriptor()->FindFieldByName(name);
    if (f == nullptr) {
      throw ConfigError("unknown config field '" + path + "': " + m->GetDescriptor()->full_name() +
                        " has no field '" + name + "'");
    }
    if (f->is_repeated()) throw ConfigError("config field '" + path + "' is repeated; --set supports scalars only");
    if (dot == std::string::npos) {
      if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        throw ConfigError("config field '" + path + "' is a message; set one of its fields");
      }
      if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING) {
        m->GetReflection()->SetString(m, f, value);  // strings need no quotes on the command line
        break;
      }
      pb::LogSilencer quiet;  // the error below says it better than protobuf's log line
      if (!pb::TextFormat::ParseFieldValueFromString(value, f, m)) {
        throw ConfigError("invalid value '" + value + "' for config field '" + path + "' (" + f->cpp_type_name() +
                          ")");
      }
      break;
    }
    if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      throw ConfigError("config field '" + path.substr(0, dot) + "' is a scalar and has no field '" +
                        path.substr(dot + 1) + "'");
    }
    m = m->GetReflection()->MutableMessage(m, f);
    start = dot + 1;
  }
  materialize(config);
}

void apply_overrides(RunConfig& config, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) apply_override(config, a);
}

void validate(const RunConfig& c) {
  try {
    env_spec(c).validate();
  } catch (const std::invalid_argument& e) {
    bad("env", e.what());
  }
  const auto& layouts = c.env().layouts();
  require(layouts.train_size() > 0, "env.layouts.train_size", "must be positive");
  require(!(layouts.fresh_train_layouts() && layouts.fixed()), "env.layouts.fresh_train_layouts",
          "cannot be combined with env.layouts.fixed (one layout for every episode)");
  require(layouts.validation_size() > 0, "env.layouts.validation_size", "must be positive");
  require(layouts.test_size() > 0, "env.layouts.test_size", "must be positive");

  const auto& a = c.a2c();
  require(a.batch_envs() > 0, "a2c.batch_envs", "must be positive, got " + std::to_string(a.batch_envs()));
  require(a.rollout_steps() > 0, "a2c.rollout_steps", "must be positive, got " + std::to_string(a.rollout_steps()));
  require_unit(a.gamma(), "a2c.gamma", false);
  require_unit(a.gae_lambda(), "a2c.gae_lambda", false);
  require(std::isfinite(a.value_loss_coef()) && a.value_loss_coef() >= 0, "a2c.value_loss_coef", "must be >= 0");
  require_finite_positive(a.lr(), "a2c.lr");
  require_unit(a.rmsprop_alpha(), "a2c.rmsprop_alpha", false);
  require_finite_positive(a.rmsprop_eps(), "a2c.rmsprop_eps");
  require_finite_positive(a.max_grad_norm(), "a2c.max_grad_norm");
  require(std::isfinite(a.entropy_reward_alpha()) && a.entropy_reward_alpha() >= 0, "a2c.entropy_reward_alpha",
          "must be >= 0");
  require(std::isfinite(a.entropy_loss_coef()) && a.entropy_loss_coef() >= 0, "a2c.entropy_loss_coef",
          "must be >= 0");
  require(std::isfinite(a.importance_clip()) && a.importance_clip() >= 0, "a2c.importance_clip", "must be >= 0");
  require(std::isfinite(a.trace_clip()) && a.trace_clip() > 0, "a2c.trace_clip", "must be > 0");
  require(a.off_policy_correction() != proto::A2CConfig::VTRACE || a.importance_clip() > 0, "a2c.importance_clip",
          "must be > 0 with off_policy_correction VTRACE (it is V-trace's rho-bar)");

  methods::validate_method_config(c);

  const auto& r = c.runtime();
  require(!r.learner_url().empty(), "runtime.learner_url", "must not be empty");
  require(r.envs_per_actor() > 0 && r.envs_per_actor() <= kMaxEnvsPerActor, "runtime.envs_per_actor",
          "must be in [1, " + std::to_string(kMaxEnvsPerActor) + "] (the learner refuses bigger actors)");
  require(r.max_policy_lag() >= 0, "runtime.max_policy_lag", "must be >= 0");
  require(r.credits_per_actor() > 0, "runtime.credits_per_actor", "must be positive");
  require(r.total_env_steps() > 0, "runtime.total_env_steps", "must be positive");
  require_finite_positive(r.checkpoint_interval_s(), "runtime.checkpoint_interval_s");
  require(r.keep_checkpoints() > 0, "runtime.keep_checkpoints", "must be positive");
  require_finite_positive(r.heartbeat_interval_s(), "runtime.heartbeat_interval_s");
  require(r.actor_timeout_s() > r.heartbeat_interval_s(), "runtime.actor_timeout_s",
          "must exceed runtime.heartbeat_interval_s");
  require(r.max_message_bytes() >= 1024, "runtime.max_message_bytes", "must be at least 1024");
  require_finite_positive(r.progress_interval_s(), "runtime.progress_interval_s");
  require(r.episode_window() > 0, "runtime.episode_window", "must be positive");
  require(r.min_actors() >= 1, "runtime.min_actors", "must be at least 1");
  require(r.max_actors() >= r.min_actors() && r.max_actors() <= 65536, "runtime.max_actors",
          "must be in [runtime.min_actors, 65536]");
  require(r.max_pending_actors() >= 1, "runtime.max_pending_actors", "must be at least 1");
  const auto& dp = r.data_parallel();
  require(dp.world_size() >= 1 && dp.world_size() <= kMaxLearners, "runtime.data_parallel.world_size",
          "must be in [1, " + std::to_string(kMaxLearners) + "]");
  require(dp.rank() >= 0 && dp.rank() < dp.world_size(), "runtime.data_parallel.rank",
          "must be in [0, world_size): each learner of a data-parallel run sets its own");
  require_finite_positive(dp.timeout_s(), "runtime.data_parallel.timeout_s");
  const auto& live = r.live_view();
  require(live.port() >= 0 && live.port() <= 65535, "runtime.live_view.port", "must be in [0, 65535] (0: any free port)");
  require(!live.enabled() || !live.address().empty(), "runtime.live_view.address",
          "must name an address to bind (127.0.0.1 for this host only), or set runtime.live_view.enabled=false");
  if (dp.world_size() > 1) {
    store_host_port(dp.store_address());
    require(!dp.interface_address().empty(), "runtime.data_parallel.interface_address",
            "must name an address of this host that the other learners reach");
    require(methods::goal_driven(c), "runtime.data_parallel.world_size",
            "data-parallel learners train the goal A2C and InfoBot only: option discovery's curriculum and beta "
            "schedule read per-update statistics of one learner's batch; use world_size 1");
  }
  require(c.evaluation().episodes() >= 1 && c.evaluation().episodes() <= 4096, "evaluation.episodes",
          "must be in [1, 4096]");
  require(c.evaluation().interval_env_steps() == 0 || methods::goal_driven(c),
          "evaluation.interval_env_steps", "held-out evaluation needs a goal-driven method (goal or infobot)");
}

std::pair<std::string, int> store_host_port(const std::string& address) {
  const size_t colon = address.rfind(':');
  int port = -1;
  if (colon != std::string::npos && colon > 0 && colon + 1 < address.size()) {
    try {
      size_t used = 0;
      port = std::stoi(address.substr(colon + 1), &used);
      if (used != address.size() - colon - 1) port = -1;
    } catch (const std::exception&) {
      port = -1;
    }
  }
  require(port >= 1 && port <= 65535, "runtime.data_parallel.store_address",
          "must be host:port with a port in [1, 65535], got '" + address + "'");
  return {address.substr(0, colon), port};
}

std::string to_text(const RunConfig& config) {
  RunConfig full = config;
  materialize(full);
  std::string out;
  pb::TextFormat::Printer printer;
  printer.PrintToString(full, &out);
  return out;
}

void save_run_config(const RunConfig& config, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw ConfigError(path + ": cannot write the config");
    f << "# Effective run config (defaults spelled out). Rerun with --config this file.\n" << to_text(config);
    if (!f) throw ConfigError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw ConfigError(path + ": cannot rename " + tmp);
}

env::EnvSpec env_spec(const RunConfig& config) {
  const auto& e = config.env();
  env::EnvSpec spec;
  try {
    spec = env::env_spec_from_name(e.name());
    spec.spawn = env::spawn_from_name(e.spawn());
  } catch (const std::invalid_argument& ex) {
    throw ConfigError(std::string("config field env: ") + ex.what());
  }
  if (e.view_size() != 0) spec.view_size = e.view_size();
  spec.max_steps = e.max_steps();
  spec.doors_open = e.doors_open();
  spec.goal = e.goal();
  spec.start_direction = e.start_direction();
  spec.random_cutoff_prob = e.random_cutoff_prob();
  return spec;
}

env::LayoutChoice layout_choice(const RunConfig& config) {
  const auto& l = config.env().layouts();
  env::LayoutChoice choice;
  choice.mode = l.fixed() ? env::LayoutChoice::Mode::Fixed : env::LayoutChoice::Mode::Split;
  choice.fixed_seed = l.fixed_seed();
  choice.split = env::LayoutSplit::Train;
  choice.train_size = l.train_size();
  choice.validation_size = l.validation_size();
  choice.test_size = l.test_size();
  choice.fresh = l.fresh_train_layouts() && !l.fixed();
  return choice;
}

env::LayoutChoice evaluation_layout_choice(const RunConfig& config, env::LayoutSplit split) {
  env::LayoutChoice choice = layout_choice(config);
  if (choice.mode == env::LayoutChoice::Mode::Split) {
    choice.split = split;
    choice.sequential = true;
    choice.fresh = false;
  }
  return choice;
}

}  // namespace irvic::config
