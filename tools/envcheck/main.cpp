// irvic-envcheck PATH...: replays MiniGrid conformance fixtures (files, or
// folders of *.json) against our env core. One line per file, then
// "N passed, M failed"; exit status 1 on any failure.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "tools/envcheck/fixture_check.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Checks our gridworlds against MiniGrid conformance fixtures (shared/fixtures/minigrid/FORMAT.md)"};
  std::vector<std::string> paths;
  bool quiet = false;
  app.add_option("paths", paths, "fixture files or folders of them")->required();
  app.add_flag("-q,--quiet", quiet, "print only failing files and the summary");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::recursive_directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".json") found.push_back(entry.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) std::cerr << "irvic-envcheck: no *.json files in " << p << "\n";
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);  // a missing file is reported as failed below
    }
  }
  if (files.empty()) {
    std::cerr << "irvic-envcheck: nothing to check\n";
    return 1;
  }

  int passed = 0;
  int failed = 0;
  for (const auto& file : files) {
    const auto r = irvic::tools::check_fixture_file(file);
    if (r.passed) {
      ++passed;
      if (!quiet) {
        std::cout << "PASS " << file << ": " << r.episodes << " episodes, " << r.steps << " steps, "
                  << r.generator_replays << " generator replays";
        if (r.generator_unrecorded > 0) std::cout << " (" << r.generator_unrecorded << " without recorded draws)";
        std::cout << "\n";
      }
    } else {
      ++failed;
      std::cout << "FAIL " << file << ": " << r.failure << "\n";
    }
  }
  std::cout << passed << " passed, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}
