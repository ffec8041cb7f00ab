#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# runs a random agent on MultiRoom-N6-S25 drawn in ASCII, with steps/s.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
exec build/bin/irvic-envdemo --env MultiRoom-N6-S25 "$@"
