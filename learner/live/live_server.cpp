#include "learner/live/live_server.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <chrono>
#include <thread>

#include "learner/live/live_page.h"
#include "learner/live/prometheus_text.h"
#include "learner/run_paths.h"

namespace irvic::learner::live {
namespace {

constexpr size_t kDefaultMaxRows = 5000;
constexpr size_t kMaxRowsLimit = 20000;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json live_json(const LiveStats& s) {
  nlohmann::json actors = nlohmann::json::array();
  for (const auto& a : s.actors) {
    actors.push_back({{"actor_id", a.actor_id},
                      {"hostname", a.hostname},
                      {"pid", a.pid},
                      {"num_envs", a.num_envs},
                      {"env_steps", a.env_steps},
                      {"steps_per_s", finite_or_null(a.steps_per_s_10s)},
                      {"heartbeat_age_s", finite_or_null(a.heartbeat_age_s)},
                      {"rollouts", a.rollouts}});
  }
  nlohmann::json last_row = nlohmann::json::object();
  for (const auto& [k, v] : s.last_row) last_row[k] = finite_or_null(v);
  return {{"run_name", s.run_name},
          {"version", s.version},
          {"updates", s.updates},
          {"env_steps", s.env_steps},
          {"total_env_steps", s.total_env_steps},
          {"elapsed_s", finite_or_null(s.elapsed_s)},
          {"steps_per_s_10s", finite_or_null(s.steps_per_s_10s)},
          {"steps_per_s_60s", finite_or_null(s.steps_per_s_60s)},
          {"updates_per_s_10s", finite_or_null(s.updates_per_s_10s)},
          {"policy_lag", {{"min", s.policy_lag_min}, {"mean", s.policy_lag_mean}, {"max", s.policy_lag_max}}},
          {"queue_rollouts", s.queue_rollouts},
          {"queue_envs", s.queue_envs},
          {"queue_capacity_envs", s.queue_capacity_envs},
          {"dropped", s.dropped},
          {"rejected", s.rejected},
          {"actors", std::move(actors)},
          {"last_row", std::move(last_row)}};
}

void text(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body + "\n", "text/plain; charset=utf-8");
}

// A whole decimal or floating number, nothing after it.
bool parse_number(const std::string& s, double* out) {
  if (s.empty() || s.size() > 32) return false;
  size_t used = 0;
  try {
    *out = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(*out);
}

}  // namespace

struct LiveServer::Impl {
  LiveServerOptions options;
  RunCatalog& catalog;
  httplib::Server server;
  std::thread thread;
  std::atomic<bool> listen_ended{false};
  std::string chart_js;

  Impl(LiveServerOptions o, RunCatalog& c) : options(std::move(o)), catalog(c) {}

  ServedRun* run_of(const httplib::Request& req, httplib::Response& res) {
    const std::string index = req.matches[1];
    ServedRun* run = index.size() <= 9 ? catalog.at(std::stoul(index)) : nullptr;
    if (!run) text(res, 404, "no run " + index + ": /api/runs lists the runs served");
    return run;
  }

  void routes() {
    server.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(kLivePage, "text/html; charset=utf-8");
    });
    server.Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
      if (chart_js.empty()) {
        text(res, 503, "Chart.js is not installed at " + options.chart_js_path + ": apt-get install libjs-chart.js (deploy/setup.sh)");
        return;
      }
      res.set_content(chart_js, "application/javascript");
    });
    server.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
      ServedRun* run = catalog.live_run();
      if (!run) {
        text(res, 404, "this server shows run directories only; scrape a learner's own address (its run dir's live_view file)");
        return;
      }
      const auto stats = run->snapshot->latest();
      if (!stats) {
        text(res, 503, "the learner has not published its first numbers yet: try again in a second");
        return;
      }
      res.set_content(prometheus_text(*stats), kPrometheusContentType);
    });
    server.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(catalog.describe().dump(), "application/json");
    });
    server.Get(R"(/api/runs/(\d+)/metrics)", [this](const httplib::Request& req, httplib::Response& res) {
      ServedRun* run = run_of(req, res);
      if (!run) return;
      double since = 0.0;
      if (req.has_param("since") && (!parse_number(req.get_param_value("since"), &since) || since < 0)) {
        text(res, 400, "since must be a parameter version, a number >= 0 (the last_version of the previous answer)");
        return;
      }
      double max_rows = static_cast<double>(kDefaultMaxRows);
      if (req.has_param("max_rows") && (!parse_number(req.get_param_value("max_rows"), &max_rows) || max_rows < 1 ||
                                        max_rows > static_cast<double>(kMaxRowsLimit) || max_rows != std::floor(max_rows))) {
        text(res, 400, "max_rows must be a whole number in [1, " + std::to_string(kMaxRowsLimit) + "]");
        return;
      }
      std::vector<std::string> only;
      if (req.has_param("columns")) {
        std::istringstream names(req.get_param_value("columns"));
        for (std::string name; std::getline(names, name, ',');) {
          if (!name.empty()) only.push_back(name);
        }
      }
      run->history.refresh();
      res.set_content(run->history.since(since, static_cast<size_t>(max_rows), only).dump(), "application/json");
    });
    server.Get(R"(/api/runs/(\d+)/live)", [this](const httplib::Request& req, httplib::Response& res) {
      ServedRun* run = run_of(req, res);
      if (!run) return;
      const auto stats = run->snapshot ? run->snapshot->latest() : nullptr;
      if (!stats) {
        text(res, 404, "no live numbers for run " + run->name + ": only a learner serves its own");
        return;
      }
      res.set_content(live_json(*stats).dump(), "application/json");
    });
    server.Get(R"(/api/runs/(\d+)/heatmap.png)", [this](const httplib::Request& req, httplib::Response& res) {
      ServedRun* run = run_of(req, res);
      if (!run) return;
      const std::string png = read_file(RunPaths(run->dir).heatmap_png());
      if (png.empty()) {
        text(res, 404, "run " + run->name + " has no heatmap.png (irvic-heatmap and tools/plot_heatmap.py draw it)");
        return;
      }
      res.set_content(png, "image/png");
    });
    server.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
      std::string what = "unknown error";
      try {
        std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      spdlog::warn("live view: {} {} failed: {}", req.method, req.path, what);
      text(res, 500, "the live view failed on this request: " + what);
    });
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.body.empty()) text(res, res.status, "status " + std::to_string(res.status) + ": see / for the page, /api/runs for the runs");
    });
  }
};

LiveServer::LiveServer(LiveServerOptions options, RunCatalog& catalog)
    : impl_(std::make_unique<Impl>(std::move(options), catalog)) {}

LiveServer::~LiveServer() { stop(); }

std::string LiveServer::start() {
  Impl& m = *impl_;
  m.chart_js = read_file(m.options.chart_js_path);
  if (m.chart_js.empty()) {
    spdlog::warn("live view: no Chart.js at {}, the page shows no curves: apt-get install libjs-chart.js (deploy/setup.sh)",
                 m.options.chart_js_path);
  }
  m.routes();
  // 32 threads: 20 clients that never read (the test's and the benchmark's)
  // still leave threads for the page and Prometheus. A client that stops
  // reading or sending is dropped quickly; requests are small.
  m.server.new_task_queue = [] { return new httplib::ThreadPool(32); };
  m.server.set_read_timeout(2, 0);
  m.server.set_write_timeout(2, 0);
  m.server.set_keep_alive_timeout(2);
  m.server.set_payload_max_length(64 * 1024);
  int port = m.options.port;
  if (port == 0) {
    port = m.server.bind_to_any_port(m.options.address);
  } else if (!m.server.bind_to_port(m.options.address, port)) {
    port = -1;
  }
  if (port <= 0) {
    throw std::runtime_error("live view: cannot listen on " + m.options.address + ":" +
                             std::to_string(m.options.port) +
                             " (in use, or not an address of this host): set runtime.live_view.port=0 for any free "
                             "port, another runtime.live_view.address, or runtime.live_view.enabled=false");
  }
  m.thread = std::thread([&m] {
    m.server.listen_after_bind();
    m.listen_ended = true;
  });
  // Until it runs, a stop would not reach the listening loop.
  while (!m.server.is_running() && !m.listen_ended) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (m.listen_ended) {
    m.thread.join();
    throw std::runtime_error("live view: the server on " + m.options.address + ":" + std::to_string(port) +
                             " stopped at once; set runtime.live_view.enabled=false to run without it");
  }
  const bool ipv6 = m.options.address.find(':') != std::string::npos;
  return "http://" + (ipv6 ? "[" + m.options.address + "]" : m.options.address) + ":" + std::to_string(port) + "/";
}

void LiveServer::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->server.stop();
  impl_->thread.join();
}

}  // namespace irvic::learner::live
