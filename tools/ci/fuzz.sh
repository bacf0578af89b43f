#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang + ASan + UBSan into build-fuzz/ and runs
# each for a bounded time over a corpus seeded from the project's own files. Exits non-zero if any
# target finds a crash, a sanitizer report, a leak, a timeout or an out-of-memory; the inputs are
# left in build-fuzz/findings/. docs/robustness.md explains how to replay and minimise them.
#
#   tools/ci/fuzz.sh                 # every target, 60 s each, two at a time
#   FUZZ_SECONDS=600 tools/ci/fuzz.sh parse compile
#
# Environment: FUZZ_SECONDS (per target, default 60), FUZZ_JOBS (targets run at once, default 2),
# FUZZ_BUILD_DIR (default build-fuzz), FUZZ_RSS_MB (memory limit per target, default 1536),
# FUZZ_RUNTIME (ON/OFF: also fuzz the runtime's mesh and cache loaders; default: ON when
# runtime/ is there).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_PER_TARGET="${FUZZ_SECONDS:-60}"
JOBS="${FUZZ_JOBS:-2}"
RSS_MB="${FUZZ_RSS_MB:-1536}"
if [[ -z "${FUZZ_RUNTIME:-}" ]]; then
  if [[ -f "$ROOT/runtime/CMakeLists.txt" ]]; then FUZZ_RUNTIME=ON; else FUZZ_RUNTIME=OFF; fi
fi

# clang with its sanitizer and libFuzzer runtimes (a Recommends of clang, so named here).
MIEN_EXTRA_PACKAGES="${MIEN_EXTRA_PACKAGES:-} clang libclang-rt-14-dev" source "$ROOT/tools/deps.sh"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (Debian: clang-14)" >&2; exit 2; }
if ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz.sh: libFuzzer runtime not found (Debian: libclang-rt-14-dev)" >&2
  exit 2
fi

echo "== configure and build ($BUILD, runtime loaders: $FUZZ_RUNTIME)"
cmake -S "$ROOT/tests/fuzz" -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIEN_BUILD_RUNTIME="$FUZZ_RUNTIME" >/dev/null
TARGETS=("$@")
if [[ ${#TARGETS[@]} -eq 0 ]]; then
  mapfile -t TARGETS < <(sed -n 's/^MIEN_FUZZ_ALL_TARGETS:INTERNAL=//p' "$BUILD/CMakeCache.txt" | tr ';' '\n')
fi
# `mien` too: its `dict export` of the stdlib seeds the dictionary JSON reader.
cmake --build "$BUILD" -j2 --target "${TARGETS[@]/%/_fuzz}" mien

# ---- corpora: hand-written seeds from the tree plus project files copied in at run time
CORPUS="$BUILD/corpus"
FINDINGS="$BUILD/findings"
LOGS="$BUILD/logs"
mkdir -p "$CORPUS" "$FINDINGS" "$LOGS"
seed() {  # seed TARGET FILE...
  local dir="$CORPUS/$1"; shift
  mkdir -p "$dir"
  local f
  for f in "$@"; do [[ -f "$f" ]] && cp "$f" "$dir/$(basename "$(dirname "$f")")_$(basename "$f")"; done
  return 0
}
shopt -s nullglob globstar
for t in "${TARGETS[@]}"; do
  seed "$t" "$ROOT"/tests/fuzz/seeds/"$t"/* "$ROOT"/tests/fuzz/regressions/"$t"/*
  case "$t" in
    parse|compile|module)
      seed "$t" "$ROOT"/stdlib/*.mien "$ROOT"/samples/**/*.mien "$ROOT"/tests/golden/**/*.mien ;;
    timing)
      seed "$t" "$ROOT"/tests/data/timing/* ;;
    dictionary_json)
      # The whole stdlib as JSON (about 240 entries), the emotions module alone, and any
      # dictionary JSON checked into tests/.
      mkdir -p "$CORPUS/$t"
      ASAN_OPTIONS=detect_leaks=0 "$BUILD/mien/tools/mien/mien" dict export -o "$CORPUS/$t/stdlib_export.json" \
        --stdlib "$ROOT/stdlib"
      ASAN_OPTIONS=detect_leaks=0 "$BUILD/mien/tools/mien/mien" dict export -m stdlib.emotions \
        -o "$CORPUS/$t/emotions_export.json" --stdlib "$ROOT/stdlib" || true
      seed "$t" $(grep -rl --include='*.json' --exclude-dir=fuzz '"mien-dictionary"' "$ROOT/tests" || true) ;;
    timeline_json)
      seed "$t" $(grep -rl --include='*.json' --exclude-dir=fuzz '"mien-timeline"' "$ROOT/tests" || true) ;;
    obj|markers|pc2|model)
      seed "$t" "$ROOT"/tests/runtime/data/**/* ;;
    rig)
      seed "$t" "$ROOT"/tests/data/gltf/*.gltf ;;
  esac
done

# Script targets parse with ANTLR under ASan (about 50 inputs a second at 20 KB): short inputs
# find more per second. Structured formats need room for a few records.
max_len() {
  case "$1" in
    parse|compile|module) echo 4096 ;;
    *) echo 16384 ;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
run_one() {
  local t="$1"
  local log="$LOGS/$t.log"
  echo "-- fuzzing $t for ${SECONDS_PER_TARGET}s"
  # Each input has its own budget inside the target (tests/fuzz/targets/fuzz_target.h: CPU time
  # and memory scaled by its size, 2.41 s and 65 MB for a 4 KB script under the sanitizers).
  # Behind it, far tighter than OSS-Fuzz's 25 s and 2.5 GB: -timeout=5 for a hang the budget
  # cannot see (it measures after the call returns), -malloc_limit_mb=512 for one allocation,
  # -rss_limit_mb for the whole process (the ANTLR DFA cache grows over a long run).
  if "$BUILD/${t}_fuzz" -max_total_time="$SECONDS_PER_TARGET" -timeout=5 -rss_limit_mb="$RSS_MB" -malloc_limit_mb=512 \
       -max_len="$(max_len "$t")" -dict="$ROOT/tests/fuzz/mien.dict" -print_final_stats=1 \
       -artifact_prefix="$FINDINGS/$t-" "$CORPUS/$t" >"$log" 2>&1; then
    echo ok >"$LOGS/$t.status"
  else
    echo "FINDING" >"$LOGS/$t.status"
  fi
}

rm -f "$LOGS"/*.status
running=0
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [[ $running -ge $JOBS ]]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

# ---- summary
status=0
printf '\n%-16s %-8s %12s %10s\n' target result executions exec/s
for t in "${TARGETS[@]}"; do
  result="$(cat "$LOGS/$t.status" 2>/dev/null || echo missing)"
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$LOGS/$t.log" | tail -1)"
  speed="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$LOGS/$t.log" | tail -1)"
  printf '%-16s %-8s %12s %10s\n' "$t" "$result" "${runs:-?}" "${speed:-?}"
  if [[ "$result" != ok ]]; then
    status=1
    echo "   log: $LOGS/$t.log"
    grep -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|invariant violated' "$LOGS/$t.log" | sed 's/^/   /' || true
    ls "$FINDINGS/$t-"* 2>/dev/null | sed 's/^/   input: /' || true
  fi
done
exit $status
