#include "tools/heatmap/expectations.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace irvic::heatmap {

namespace {

const std::vector<std::string>& figure_names() {
  static const std::vector<std::string> names{"K",
                                              "empowerment",
                                              "doorway_ratio",
                                              "doorway_ratio_exact",
                                              "doorway_percentile",
                                              "doorway_percentile_exact",
                                              "doorway_auc",
                                              "doorway_auc_low",
                                              "doorway_auc_exact",
                                              "options_reached"};
  return names;
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", x);
  return buf;
}

}  // namespace

Expectation parse_expectation(const std::string& text) {
  std::string names;
  for (const auto& n : figure_names()) names += (names.empty() ? "" : ", ") + n;
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--expect '" + text + "': " + why + "; write NAME>=VALUE or NAME<=VALUE with NAME one of " +
                                 names);
  };
  Expectation e;
  size_t op = text.find(">=");
  if (op == std::string::npos) {
    op = text.find("<=");
    e.at_least = false;
  }
  if (op == std::string::npos) throw bad("no >= or <=");
  e.name = text.substr(0, op);
  bool known = false;
  for (const auto& n : figure_names()) known = known || n == e.name;
  if (!known) throw bad("unknown figure '" + e.name + "'");
  const std::string value = text.substr(op + 2);
  size_t used = 0;
  try {
    e.bound = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (value.empty() || used != value.size() || !std::isfinite(e.bound)) throw bad("'" + value + "' is not a number");
  return e;
}

ExpectationVerdict check_expectations(const std::vector<Expectation>& expected,
                                      const std::map<std::string, double>& figures) {
  std::string met, missed;
  for (const auto& e : expected) {
    const auto it = figures.find(e.name);
    const bool have = it != figures.end() && std::isfinite(it->second);
    const bool ok = have && (e.at_least ? it->second >= e.bound : it->second <= e.bound);
    const std::string value = have ? format_number(it->second) : "n/a";
    const std::string op = ok ? (e.at_least ? " >= " : " <= ") : (e.at_least ? " < " : " > ");
    std::string& list = ok ? met : missed;
    list += (list.empty() ? "" : ", ") + e.name + " " + value + op + format_number(e.bound);
  }
  ExpectationVerdict v;
  v.met = missed.empty();
  v.line = v.met ? "in the expected range (" + met + ")"
                 : "outside the expected range: " + missed + (met.empty() ? "" : " (" + met + ")");
  return v;
}

}  // namespace irvic::heatmap
