#pragma once
// A running learner's LiveStats in Prometheus' text exposition format
// (version 0.0.4): counters and gauges named irvic_*, labelled with the run's
// name, in base units (seconds, not milliseconds).
#include <string>

#include "learner/live/live_stats.h"

namespace irvic::learner::live {

// The content type Prometheus expects of this text.
inline constexpr const char* kPrometheusContentType = "text/plain; version=0.0.4; charset=utf-8";

std::string prometheus_text(const LiveStats& stats);

// A label value with \, " and newlines escaped as the format asks.
std::string escape_label_value(const std::string& value);

}  // namespace irvic::learner::live
