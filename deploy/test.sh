#!/usr/bin/env bash
# The test command: installs dependencies if missing, builds, runs every test
# through CTest (unit, fixture conformance, integration).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
fixtures_opts=()
if [ "${CI:-}" = "true" ]; then fixtures_opts=(-DIRVIC_REQUIRE_FIXTURES=ON); fi
bash deploy/build.sh "${fixtures_opts[@]}"
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 1200
