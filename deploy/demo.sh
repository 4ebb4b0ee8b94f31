#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and runs the demo.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DFROGGER_BUILD_TESTS=OFF
cmake --build build/release -j "$(nproc)" --target frogger
./build/release/client/cli/frogger robots
