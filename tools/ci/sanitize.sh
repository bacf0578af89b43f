#!/usr/bin/env bash
# Builds the whole project with g++ and -DMIEN_SANITIZE=address,undefined into build-asan/ and runs
# every test under AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer (any report
# fails the test: the top-level CMakeLists.txt adds -fno-sanitize-recover=all).
#
#   tools/ci/sanitize.sh                  # configure, build, ctest
#   tools/ci/sanitize.sh -R limits        # extra arguments go to ctest
#
# Environment: SANITIZE_BUILD_DIR (default build-asan), SANITIZE_JOBS (default 2),
# SANITIZE_SKIP_OPEN=1 leaves out tests of reported, unfixed findings (label open-finding).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="${SANITIZE_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${SANITIZE_JOBS:-2}"

echo "== configure ($BUILD)"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMIEN_SANITIZE=address,undefined -DMIEN_BUILD_BENCH=OFF -DMIEN_BUILD_TESTS=ON >/dev/null
echo "== build"
cmake --build "$BUILD" -j"$JOBS"

# detect_leaks: LeakSanitizer is on by default on Linux, said here so nobody turns it off by
# accident. strict_string_checks and detect_stack_use_after_return cost little and catch more.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest_args=(--output-on-failure -j"$JOBS")
if [[ "${SANITIZE_SKIP_OPEN:-0}" == 1 ]]; then ctest_args+=(-LE open-finding); fi
echo "== ctest"
ctest --test-dir "$BUILD" "${ctest_args[@]}" "$@"
