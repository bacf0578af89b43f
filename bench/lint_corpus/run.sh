#!/usr/bin/env bash
# Lint benchmark: 1,000 generated scripts linted (a) by one `mien lint` process and (b) by a CMake
# project with mien_add_scripts(LINT), built cold with Ninja -j JOBS (after its configure step).
# Prints both wall times and their ratio, measured in the same run.
#   bench/lint_corpus/run.sh [MIEN_BUILD_DIR] [WORK_DIR] [JOBS] [COUNT]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
work=${2:-$build/bench/lint_corpus}
jobs=${3:-2}
count=${4:-1000}
mien=$build/tools/mien/mien
[ -x "$mien" ] || { echo "run.sh: no $mien; build the mien target first" >&2; exit 1; }
command -v ninja >/dev/null || { echo "run.sh: ninja is missing" >&2; exit 1; }

now() { date +%s.%N; }
corpus=$work/corpus
mkdir -p "$work"
python3 "$here/generate.py" "$root/stdlib" "$corpus" --count "$count"
files=("$corpus"/scene_*.mien)
bytes=$(cat "${files[@]}" | wc -c)
echo "corpus: ${#files[@]} scripts, $bytes bytes in $corpus"

# Word times from the text model: a build with espeak-ng would otherwise synthesise every line's
# speech, and the benchmark is about the compiler and the process model, not the synthesiser.
lint_args=(--color never)
if "$mien" lint --help 2>/dev/null | grep -q -- "--speech"; then lint_args+=(--speech text); fi
echo "lint arguments: ${lint_args[*]}"

# (a) One process over every file. lint exits 1 only on errors; the corpus has warnings only.
start=$(now)
"$mien" lint "${lint_args[@]}" "${files[@]}" 2>"$work/one_process.txt" || {
  echo "run.sh: mien lint reported errors:" >&2; tail -5 "$work/one_process.txt" >&2; exit 1; }
end=$(now)
one=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
echo "one process: $(tail -1 "$work/one_process.txt")"

# (b) The CMake/Ninja integration, cold: fresh configure (not timed), then the build (timed).
rm -rf "$work/ninja"
cmake -S "$here" -B "$work/ninja" -G Ninja -DMien_DIR="$build" -DMIEN_CORPUS_DIR="$corpus" -DMIEN_LINT_OPTIONS="$(IFS=\;; echo "${lint_args[*]}")" >"$work/configure.txt"
start=$(now)
ninja -C "$work/ninja" -j "$jobs" >"$work/ninja.txt" 2>&1 || { tail -20 "$work/ninja.txt" >&2; exit 1; }
end=$(now)
par=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
stamps=$(find "$work/ninja/stamps" -name '*.lint' | wc -l)
[ "$stamps" -eq "${#files[@]}" ] || { echo "run.sh: $stamps lint stamps for ${#files[@]} scripts" >&2; exit 1; }

n=${#files[@]}
awk -v one="$one" -v par="$par" -v n="$n" -v jobs="$jobs" 'BEGIN {
  printf "one mien lint process:        %8.2f s  (%.1f ms per script)\n", one, one * 1000 / n
  printf "ninja -j%d, %d processes:   %8.2f s  (%.1f ms per script)\n", jobs, n, par, par * 1000 / n
  printf "ratio ninja / one process:    %8.2f\n", par / one
}'
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
