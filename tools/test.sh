#!/usr/bin/env bash
# Builds everything and runs the whole test suite (unit, golden, runtime, validation on the shared
# face data when ../shared/data is there). Installs what is missing first.
#   ./tools/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
