#pragma once
// The live view's HTTP server (cpp-httplib, threads of its own):
//   /                         the page: learning curves, throughput, heatmap
//   /chart.js                 Debian's Chart.js (libjs-chart.js), served so no CDN is needed
//   /metrics                  Prometheus text of the learner's own run
//   /api/runs                 the runs served
//   /api/runs/N/metrics?since=V[&max_rows=R][&columns=a,b]  metrics rows after version V
//   /api/runs/N/live          the learner's throughput, queue and actors now
//   /api/runs/N/heatmap.png   the run's heatmap, when it has one
// Bad requests get a 4xx and a line saying what was wrong; a client that
// stops reading is dropped after 2 s and never holds the learner (32 threads
// serve, so a few stuck clients do not hold the others either).
#include <memory>
#include <string>

#include "learner/live/run_catalog.h"

namespace irvic::learner::live {

inline constexpr const char* kDebianChartJs = "/usr/share/javascript/chart.js/chart.min.js";

struct LiveServerOptions {
  std::string address = "127.0.0.1";
  int port = 0;  // 0: any free port
  std::string chart_js_path = kDebianChartJs;
};

class LiveServer {
 public:
  LiveServer(LiveServerOptions options, RunCatalog& catalog);
  ~LiveServer();
  // Binds (throws, saying why, if it cannot) and serves from a thread of its
  // own; returns the page's address, http://address:port/.
  std::string start();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irvic::learner::live
