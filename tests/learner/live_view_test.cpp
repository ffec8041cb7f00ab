// The live view (learner/live/): the metrics history it follows, its
// Prometheus text, and its HTTP server's answers to good and bad requests.
#include <gtest/gtest.h>
#include <httplib.h>
#include <lzma.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "learner/live/live_server.h"
#include "learner/live/live_snapshot.h"
#include "learner/live/metrics_history.h"
#include "learner/live/prometheus_text.h"
#include "learner/live/run_catalog.h"

namespace fs = std::filesystem;
using namespace irvic::learner::live;

namespace {

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("irvic_live_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void append(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::app) << text; }

std::string row(int version, double steps, double ret) {
  return nlohmann::json{{"version", version}, {"env_steps", steps}, {"episode_return", ret}}.dump() + "\n";
}

LiveStats example_stats() {
  LiveStats s;
  s.run_name = "fourrooms \"a\"";
  s.version = 12;
  s.updates = 12;
  s.env_steps = 46080;
  s.total_env_steps = 1000000;
  s.steps_per_s_10s = 5000;
  s.dropped["too_old"] = 3;
  ActorThroughput a;
  a.actor_id = 7;
  a.hostname = "node-1";
  a.steps_per_s_10s = 2500;
  a.heartbeat_age_s = 0.25;
  s.actors.push_back(a);
  s.last_row = {{"update_ms", 25.0}, {"wait_ms", 4.0}, {"empowerment", 1.5}, {"options_reached", 9}};
  return s;
}

}  // namespace

TEST(MetricsHistoryTest, ReadsOnlyCompleteLinesAndKeepsEachVersionOnceAfterAResume) {
  const std::string dir = temp_dir("history");
  const std::string path = dir + "/metrics.jsonl";
  MetricsHistory h(path);
  h.refresh();  // no file yet: an empty history
  EXPECT_EQ(h.rows(), 0u);
  append(path, row(1, 100, 0.5) + row(2, 200, 0.6) + "{\"version\": 3, \"env_st");
  h.refresh();
  EXPECT_EQ(h.rows(), 2u);  // the partial line waits for its end
  append(path, "eps\": 300, \"episode_return\": 0.7}\n" + row(4, 400, 0.8));
  h.refresh();
  ASSERT_EQ(h.rows(), 4u);
  nlohmann::json after2 = h.since(2, 100);
  ASSERT_EQ(after2["rows"].size(), 2u);
  EXPECT_EQ(after2["last_version"], 4.0);
  const auto steps = std::find(after2["columns"].begin(), after2["columns"].end(), "env_steps") - after2["columns"].begin();
  EXPECT_EQ(after2["rows"][0][steps], 300.0);
  const auto generation = after2["generation"];
  // A resume from version 2 writes versions 3 and 4 again.
  append(path, row(3, 300, 0.1) + row(4, 400, 0.2) + row(5, 500, 0.3));
  h.refresh();
  EXPECT_EQ(h.rows(), 5u);
  EXPECT_NE(h.since(0, 100)["generation"], generation);
  EXPECT_DOUBLE_EQ(h.last("episode_return"), 0.3);
  // Paging: at most max_rows, and "more" says there are others.
  const nlohmann::json first = h.since(0, 2);
  EXPECT_EQ(first["rows"].size(), 2u);
  EXPECT_TRUE(first["more"].get<bool>());
  EXPECT_EQ(first["last_version"], 2.0);
  // Only the columns asked for, in that order; unknown names are left out.
  const nlohmann::json some = h.since(3, 100, {"episode_return", "no_such_column", "version"});
  EXPECT_EQ(some["columns"], nlohmann::json({"episode_return", "version"}));
  EXPECT_EQ(some["rows"][0], nlohmann::json({0.2, 4.0}));
}

TEST(MetricsHistoryTest, CountsAndSkipsLinesThatAreNotRowsAndReadsARewrittenFileAgain) {
  const std::string dir = temp_dir("malformed");
  const std::string path = dir + "/metrics.jsonl";
  append(path, row(1, 100, 0.5) + "not json\n" + "{\"no_version\": 1}\n" + row(2, 200, 0.6));
  MetricsHistory h(path);
  h.refresh();
  EXPECT_EQ(h.rows(), 2u);
  EXPECT_EQ(h.malformed_lines(), 2u);
  // A rewritten (shorter) file is read from its start.
  fs::remove(path);
  append(path, row(1, 100, 0.9));
  h.refresh();
  EXPECT_EQ(h.rows(), 1u);
  EXPECT_DOUBLE_EQ(h.last("episode_return"), 0.9);
}

TEST(MetricsHistoryTest, ReadsTheArchivedXzWhenARunHasNoMetricsJsonl) {
  const std::string dir = temp_dir("archive");
  std::string text;
  for (int v = 1; v <= 500; ++v) text += row(v, 100.0 * v, 0.001 * v);
  std::vector<uint8_t> xz(text.size() + 4096);
  size_t used = 0;
  ASSERT_EQ(lzma_easy_buffer_encode(6, LZMA_CHECK_CRC64, nullptr, reinterpret_cast<const uint8_t*>(text.data()),
                                    text.size(), xz.data(), &used, xz.size()),
            LZMA_OK);
  std::ofstream(dir + "/metrics.jsonl.xz", std::ios::binary).write(reinterpret_cast<const char*>(xz.data()), used);
  MetricsHistory h(dir + "/metrics.jsonl", dir + "/metrics.jsonl.xz");
  h.refresh();
  EXPECT_EQ(h.rows(), 500u);
  EXPECT_EQ(h.malformed_lines(), 0u);
  EXPECT_DOUBLE_EQ(h.last("episode_return"), 0.5);
  // A damaged archive keeps the rows before the damage and counts it.
  std::ofstream(dir + "/cut.jsonl.xz", std::ios::binary).write(reinterpret_cast<const char*>(xz.data()), used / 2);
  MetricsHistory cut(dir + "/none.jsonl", dir + "/cut.jsonl.xz");
  cut.refresh();
  EXPECT_LT(cut.rows(), 500u);
  EXPECT_EQ(cut.malformed_lines(), 1u);
  // The dashboard finds such a run.
  auto catalog = RunCatalog::of_folders({dir});
  ASSERT_EQ(catalog->size(), 1u);
  EXPECT_EQ(catalog->describe()[0]["rows"], 500);
}

TEST(PrometheusTextTest, ExportsCountersGaugesInBaseUnitsAndEscapedLabels) {
  const std::string text = prometheus_text(example_stats());
  const std::string run = "run=\"fourrooms \\\"a\\\"\"";
  EXPECT_NE(text.find("# TYPE irvic_env_steps_total counter\nirvic_env_steps_total{" + run + "} 46080\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("irvic_update_seconds{" + run + "} 0.025"), std::string::npos);
  EXPECT_NE(text.find("irvic_dropped_rollouts_total{" + run + ",reason=\"too_old\"} 3"), std::string::npos);
  EXPECT_NE(text.find("irvic_actor_env_steps_per_second{" + run + ",actor=\"7\",host=\"node-1\"} 2500"),
            std::string::npos);
  EXPECT_NE(text.find("irvic_run_metric{" + run + ",name=\"options_reached\"} 9"), std::string::npos);
  EXPECT_EQ(text.find("name=\"beta\""), std::string::npos);  // not in the row: not exported
  // Every line is a comment or `name{labels} value`, as the format asks.
  const std::regex sample(R"(^[a-z_]+\{([a-z_]+="([^"\\]|\\.)*",?)+\} [-+0-9.eEInfa]+$)");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) continue;
    EXPECT_TRUE(std::regex_match(line, sample)) << line;
  }
  EXPECT_EQ(escape_label_value("a\\b\"c\nd"), "a\\\\b\\\"c\\nd");
}

class LiveServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir("server");
    append(dir_ + "/metrics.jsonl", row(1, 100, 0.5) + row(2, 200, 0.6) + row(3, 300, 0.7));
    catalog_ = RunCatalog::of_learner(dir_, "test-run", &snapshot_);
    server_ = std::make_unique<LiveServer>(LiveServerOptions{}, *catalog_);
    const std::string url = server_->start();
    const std::smatch m = [&] {
      std::smatch out;
      std::regex_search(url, out, std::regex(R"(http://127\.0\.0\.1:(\d+)/)"));
      return out;
    }();
    ASSERT_EQ(m.size(), 2u) << url;
    port_ = std::stoi(m[1]);
  }
  httplib::Result get(const std::string& path) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    return c.Get(path.c_str());
  }
  std::string dir_;
  LiveSnapshot snapshot_;
  std::unique_ptr<RunCatalog> catalog_;
  std::unique_ptr<LiveServer> server_;
  int port_ = 0;
};

TEST_F(LiveServerTest, ServesThePageTheRunsTheHistoryAndPrometheusText) {
  auto page = get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("irvic live view"), std::string::npos);
  auto runs = get("/api/runs");
  ASSERT_TRUE(runs);
  const auto j = nlohmann::json::parse(runs->body);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["name"], "test-run");
  EXPECT_EQ(j[0]["rows"], 3);
  auto rows = get("/api/runs/0/metrics?since=1");
  ASSERT_TRUE(rows);
  EXPECT_EQ(nlohmann::json::parse(rows->body)["rows"].size(), 2u);
  // Before the learner's first numbers /metrics says so; after, it has them.
  EXPECT_EQ(get("/metrics")->status, 503);
  snapshot_.publish(example_stats());
  auto metrics = get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find("irvic_env_steps_total"), std::string::npos);
  EXPECT_EQ(metrics->get_header_value("Content-Type"), kPrometheusContentType);
  auto live = get("/api/runs/0/live");
  ASSERT_TRUE(live);
  EXPECT_EQ(nlohmann::json::parse(live->body)["actors"].size(), 1u);
}

TEST_F(LiveServerTest, BadRequestsGetA4xxSayingWhy) {
  for (const char* path : {"/nothing/here", "/api/runs/9/metrics", "/api/runs/0/heatmap.png",
                           "/api/runs/99999999999999/metrics"}) {
    auto r = get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_FALSE(r->body.empty()) << path;
  }
  for (const char* path : {"/api/runs/0/metrics?since=abc", "/api/runs/0/metrics?since=-1",
                           "/api/runs/0/metrics?since=1e400", "/api/runs/0/metrics?since=3x",
                           "/api/runs/0/metrics?max_rows=0", "/api/runs/0/metrics?max_rows=2.5"}) {
    auto r = get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 400) << path;
  }
  auto huge = get("/api/runs/0/metrics?since=" + std::string(1 << 20, '1'));
  ASSERT_TRUE(huge);
  EXPECT_GE(huge->status, 400);
  EXPECT_LT(huge->status, 500);
  EXPECT_EQ(get("/api/runs/0/metrics")->status, 200);  // and it still serves
}

TEST_F(LiveServerTest, ClientsThatNeverReadHoldNeitherThePublisherNorOtherClients) {
  std::vector<int> stuck;
  const std::string request = "GET /chart.js HTTP/1.1\r\nHost: x\r\n\r\n";
  for (int i = 0; i < 20; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    if (i % 2 == 0) {
      ASSERT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
    }
    stuck.push_back(fd);  // half ask and never read, half never ask
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) snapshot_.publish(example_stats());
  const double publish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(publish_s, 5.0);  // blocked, it would never end; 2,000 swaps take milliseconds
  // A new client is answered while they are stuck: threads are left for it.
  const auto t1 = std::chrono::steady_clock::now();
  auto r = get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 1.5);
  for (int fd : stuck) ::close(fd);
}
