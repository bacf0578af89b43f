#!/usr/bin/env bash
# Builds the whole project and its test suite with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer (plus libFuzzer's coverage instrumentation, so the same build tree
# then serves tools/ci/fuzz.sh) and runs every test under ASan, LeakSanitizer and UBSan: any
# report fails the test (-fno-sanitize-recover=all).
#
#   tools/ci/sanitize.sh                  # configure, build, ctest
#   tools/ci/sanitize.sh -R limits        # extra arguments go to ctest
#
# Environment: SANITIZE_BUILD_DIR (default build-fuzz, the fuzzers' tree), SANITIZE_JOBS
# (default 2).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="${SANITIZE_BUILD_DIR:-$ROOT/build-fuzz}"
JOBS="${SANITIZE_JOBS:-2}"

# clang with its sanitizer and libFuzzer runtimes (a Recommends of clang, so named here).
MIEN_EXTRA_PACKAGES="${MIEN_EXTRA_PACKAGES:-} clang libclang-rt-14-dev" source "$ROOT/tools/deps.sh"
command -v clang++ >/dev/null || { echo "sanitize.sh: clang++ not found (Debian: clang)" >&2; exit 2; }
echo "== configure ($BUILD)"
# Line tables only: readable reports, and full debug information would double the link time for
# no better report. Not -O0 for the suite's own files, though it halves their compile time: the
# header templates (Eigen, nlohmann::json) a test file instantiates at -O0 can be the copies the
# linker keeps for the libraries too, and the runtime's fitting tests then took 80-170 s each
# under ASan and a million-word JSON read timed out (2026-12-17). The suite's files get the
# default MIEN_TEST_CXX_FLAGS (-O1 with line tables).
cmake -S "$ROOT/tests/fuzz" -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
  -DMIEN_FUZZ_WITH_TESTS=ON -DMIEN_BUILD_RUNTIME=ON >/dev/null
echo "== build"
cmake --build "$BUILD" -j"$JOBS"

# detect_leaks: LeakSanitizer is on by default on Linux, said here so nobody turns it off by
# accident. strict_string_checks and detect_stack_use_after_return cost little and catch more.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Tests that run no C++ of ours run once, in tools/test.sh: the editor and preview tests (node and
# Chromium), clang-format, the layering check (Python) and the CMake package test (it installs and
# builds a consumer; nothing of it runs under a sanitizer).
ctest_args=(--output-on-failure -j"$JOBS" -E "^(editors\.|preview_|clang_format$|layering|cmake_package$)")
echo "== ctest"
ctest --test-dir "$BUILD" "${ctest_args[@]}" "$@"
