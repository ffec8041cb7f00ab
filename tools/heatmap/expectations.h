#pragma once
// Expected ranges for a heatmap's figures, checked after a run (the quick
// start says whether it landed in the verdict of results/log.md):
// "NAME>=VALUE" or "NAME<=VALUE", NAME one of the figures irvic-heatmap
// writes (K, empowerment, doorway_ratio, doorway_percentile and their _exact
// forms).
#include <map>
#include <string>
#include <vector>

namespace irvic::heatmap {

struct Expectation {
  std::string name;
  bool at_least = true;  // ">=" (else "<=")
  double bound = 0.0;
};

// Throws std::invalid_argument naming the accepted forms and figures.
Expectation parse_expectation(const std::string& text);

// One line: "in the expected range (K 11 >= 8, ...)" or "outside the
// expected range: doorway_ratio 1.70 < 2 (...)". A figure that is missing or
// not finite is outside.
struct ExpectationVerdict {
  bool met = true;
  std::string line;
};
ExpectationVerdict check_expectations(const std::vector<Expectation>& expected,
                                      const std::map<std::string, double>& figures);

}  // namespace irvic::heatmap
