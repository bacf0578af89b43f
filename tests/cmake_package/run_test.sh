#!/usr/bin/env bash
# The Mien CMake package end to end: install Mien from this build into a temporary prefix, build
# the consumer project (consumer/) against the prefix and against the build tree (Mien_DIR), and
# check what each edit rebuilds: exactly the scripts that read the edited file, nothing otherwise.
#   run_test.sh CMAKE NINJA MIEN_BUILD_DIR MIEN_SOURCE_DIR WORK_DIR [CONFIG]
set -euo pipefail

cmake_exe=$1 ninja_exe=$2 mien_build=$3 mien_source=$4 work=$5 config=${6:-}
failures=0

fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
die() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

echo "== cmake --install $mien_build --prefix $prefix"
"$cmake_exe" --install "$mien_build" --prefix "$prefix" ${config:+--config "$config"} >"$work/install.log" ||
  die "cmake --install failed: $(cat "$work/install.log")"
for f in bin/mien share/mien/stdlib/stdlib.mien share/mien/stdlib/facs.mien share/mien/stdlib/arkit_mapping.csv \
         lib/cmake/Mien/MienConfig.cmake lib/cmake/Mien/MienConfigVersion.cmake lib/cmake/Mien/MienScripts.cmake \
         lib/cmake/Mien/MienTargets.cmake; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
[ -x "$prefix/bin/mien" ] || die "$prefix/bin/mien is not an executable"

# Which stdlib the installed mien reads: --stdlib, then $MIEN_STDLIB, then its own installed one
# (ahead of the source tree it was built from, which still exists here).
cp -R "$prefix/share/mien/stdlib" "$work/env-stdlib"
cp -R "$prefix/share/mien/stdlib" "$work/option-stdlib"
printf 'ANNA: Nice to see you [smile] again!\n' >"$work/probe.mien"
stdlib_read() { sed -n 's|^  \(.*\)/emotions.mien.*|\1|p' "$work/probe.d"; }
"$prefix/bin/mien" compile "$work/probe.mien" -o "$work/probe.json" --depfile "$work/probe.d" --no-samples ||
  die "the installed mien cannot compile a one-line script"
[ "$(stdlib_read)" = "$prefix/share/mien/stdlib" ] || fail "the installed mien read the stdlib in '$(stdlib_read)', not its own"
MIEN_STDLIB="$work/env-stdlib" "$prefix/bin/mien" compile "$work/probe.mien" -o "$work/probe.json" --depfile "$work/probe.d" --no-samples ||
  fail "mien compile with MIEN_STDLIB failed"
[ "$(stdlib_read)" = "$work/env-stdlib" ] || fail "with MIEN_STDLIB the installed mien read '$(stdlib_read)'"
MIEN_STDLIB="$work/env-stdlib" "$prefix/bin/mien" compile "$work/probe.mien" -o "$work/probe.json" --depfile "$work/probe.d" \
  --no-samples --stdlib "$work/option-stdlib" || fail "mien compile with --stdlib failed"
[ "$(stdlib_read)" = "$work/option-stdlib" ] || fail "--stdlib did not win over MIEN_STDLIB: '$(stdlib_read)'"

# The outputs ninja builds: the descriptions after "[k/N] ", sorted, one a line.
built() { sed -n 's/^\[[0-9]*\/[0-9]*\] //p' | LC_ALL=C sort; }

# expect_rebuild DIR WHAT EXPECTED...: `ninja -n` plans exactly EXPECTED, a real build runs
# exactly EXPECTED, and afterwards there is no work to do.
expect_rebuild() {
  local dir=$1 what=$2
  shift 2
  local expected planned ran
  expected=$(printf '%s\n' "$@" | sed '/^$/d' | LC_ALL=C sort)
  planned=$("$ninja_exe" -C "$dir" -n | built)
  [ "$planned" = "$expected" ] ||
    fail "$what: ninja -n plans"$'\n'"${planned:-<nothing>}"$'\n'"expected"$'\n'"${expected:-<nothing>}"$'\n'"$("$ninja_exe" -C "$dir" -n -d explain 2>&1 | head -40)"
  ran=$("$ninja_exe" -C "$dir" 2>&1) || fail "$what: the build failed: $ran"
  ran=$(printf '%s\n' "$ran" | built)
  [ "$ran" = "$expected" ] || fail "$what: ninja ran"$'\n'"${ran:-<nothing>}"$'\n'"expected"$'\n'"${expected:-<nothing>}"
  local again
  again=$("$ninja_exe" -C "$dir" -n)
  [[ "$again" == *"ninja: no work to do."* ]] || fail "$what: a second build still has work: $again"
}

# bump FILE OUTPUT: make FILE newer than OUTPUT even on a file system with coarse timestamps.
bump() {
  touch "$1"
  if [ ! "$1" -nt "$2" ]; then
    sleep 1
    touch "$1"
  fi
}

# check_timeline FILE: a "mien-timeline" JSON document with at least one track.
check_timeline() {
  "$cmake_exe" -DFILE="$1" -P "$mien_source/tests/cmake_package/check_timeline.cmake" || fail "$1 is not a valid timeline"
}

c() { echo "Compiling Mien script scenes/$1.mien to scenes/$1.json"; }
l() { echo "Linting Mien script scenes/$1.mien (scenes/$1.lint)"; }
csv="Compiling Mien script scenes/greeting.mien to csv/scenes/greeting.csv"

# run_consumer NAME MIEN STDLIB CONFIGURE_ARGS...: configure, build and edit a copy of the
# consumer against one Mien (MIEN: its executable, STDLIB: the stdlib it should read).
run_consumer() {
  local name=$1 mien=$2 stdlib=$3
  shift 3
  local src=$work/$name/src bin=$work/$name/build
  mkdir -p "$work/$name"
  cp -R "$mien_source/tests/cmake_package/consumer" "$src"
  echo "== $name: configure and build"
  "$cmake_exe" -S "$src" -B "$bin" -G Ninja -DCMAKE_MAKE_PROGRAM="$ninja_exe" "$@" >"$work/$name/configure.log" 2>&1 ||
    die "$name: configure failed: $(cat "$work/$name/configure.log")"
  grep -q "mien_add_scripts: 4 timelines" "$work/$name/configure.log" || fail "$name: OUT_VAR did not list 4 timelines"
  expect_rebuild "$bin" "$name: first build" \
    "$(c greeting)" "$(c ship)" "$(c wince)" "$(c aligned)" "$csv" \
    "$(l greeting)" "$(l ship)" "$(l wince)" "$(l aligned)"

  # Outputs: valid timelines, identical to what mien writes when run by hand with the same arguments.
  local s args
  for s in greeting ship wince aligned; do
    check_timeline "$bin/scenes/$s.json"
    args=(-I "$src/modules")
    [ "$s" = aligned ] && args+=(--timing "$src/timing/scenes/aligned.words.json")
    "$mien" compile "$src/scenes/$s.mien" -o "$work/$name/$s.json" --format json "${args[@]}" ||
      fail "$name: mien compile $s.mien by hand failed"
    cmp -s "$bin/scenes/$s.json" "$work/$name/$s.json" || fail "$name: scenes/$s.json differs from mien compile by hand"
    [ -f "$bin/scenes/$s.lint" ] || fail "$name: no lint stamp scenes/$s.lint"
  done
  "$mien" compile "$src/scenes/greeting.mien" -o "$work/$name/greeting.csv" --format csv --fps 10 -I "$src/modules"
  cmp -s "$bin/csv/scenes/greeting.csv" "$work/$name/greeting.csv" || fail "$name: csv/scenes/greeting.csv differs from mien compile by hand"
  [[ "$(head -1 "$bin/csv/scenes/greeting.csv")" == time,* ]] || fail "$name: greeting.csv has no 'time,...' header"

  # Depfiles: the modules and timing files each script read, from the expected stdlib.
  grep -qF "$stdlib/emotions.mien" "$bin/scenes/greeting.json.d" || fail "$name: greeting.json.d does not list $stdlib/emotions.mien"
  grep -qF "$src/scenes/greeting.words.json" "$bin/scenes/greeting.json.d" || fail "$name: greeting.json.d does not list its @timing file"
  grep -qF "$src/modules/crew/gestures.mien" "$bin/scenes/ship.json.d" || fail "$name: ship.json.d does not list modules/crew/gestures.mien"
  grep -qF "$src/timing/scenes/aligned.words.json" "$bin/scenes/aligned.json.d" || fail "$name: aligned.json.d does not list its TIMING_DIR file"
  if grep -qF "emotions.mien" "$bin/scenes/wince.json.d"; then fail "$name: wince.json.d lists emotions.mien, which it does not import"; fi

  expect_rebuild "$bin" "$name: nothing changed"

  bump "$src/modules/crew/gestures.mien" "$bin/scenes/ship.json"
  # Lint stamps follow the modules too (mien lint --depfile).
  expect_rebuild "$bin" "$name: touched modules/crew/gestures.mien" "$(c ship)" "$(c wince)" "$(l ship)" "$(l wince)"

  bump "$src/scenes/ship.mien" "$bin/scenes/ship.json"
  expect_rebuild "$bin" "$name: touched scenes/ship.mien" "$(c ship)" "$(l ship)"

  # An edited @timing file changes the one timeline that reads it.
  cp "$bin/scenes/greeting.json" "$work/$name/greeting.before.json"
  sed -i 's/"start": 0.30/"start": 0.20/' "$src/scenes/greeting.words.json"
  bump "$src/scenes/greeting.words.json" "$bin/scenes/greeting.json"
  expect_rebuild "$bin" "$name: edited scenes/greeting.words.json" "$(c greeting)" "$csv" "$(l greeting)"
  if cmp -s "$bin/scenes/greeting.json" "$work/$name/greeting.before.json"; then
    fail "$name: greeting.json did not change with its timing file"
  fi

  # A TIMING_DIR file is known to CMake too, so the lint stamp follows it.
  sed -i 's/"start": 0.35/"start": 0.25/' "$src/timing/scenes/aligned.words.json"
  bump "$src/timing/scenes/aligned.words.json" "$bin/scenes/aligned.json"
  expect_rebuild "$bin" "$name: edited timing/scenes/aligned.words.json" "$(c aligned)" "$(l aligned)"

  # An error fails the build with the diagnostic; the next build retries; fixing it rebuilds.
  cp "$src/scenes/wince.mien" "$work/$name/wince.mien"
  echo "SAM: Hello [smlie] there." >>"$src/scenes/wince.mien"
  local out
  if out=$("$ninja_exe" -C "$bin" 2>&1); then
    fail "$name: a script with an unknown emblem built"
  fi
  [[ "$out" == *"error: unknown emblem 'smlie'"*"[E0201]"* ]] || fail "$name: the failed build does not show E0201: $out"
  [[ "$("$ninja_exe" -C "$bin" -n)" == *"$(c wince)"* ]] || fail "$name: after a failure wince.json is not rebuilt"
  cp "$work/$name/wince.mien" "$src/scenes/wince.mien"
  expect_rebuild "$bin" "$name: fixed scenes/wince.mien" "$(c wince)" "$(l wince)"
}

run_consumer installed "$prefix/bin/mien" "$prefix/share/mien/stdlib" -DCMAKE_PREFIX_PATH="$prefix"
# The installed stdlib is the installed mien's: touching one of its modules rebuilds the scripts
# that load the whole stdlib (not wince.mien), and a new mien rebuilds everything.
bin=$work/installed/build
bump "$prefix/share/mien/stdlib/emotions.mien" "$bin/scenes/ship.json"
expect_rebuild "$bin" "installed: touched share/mien/stdlib/emotions.mien" "$(c greeting)" "$(c ship)" "$(c aligned)" "$csv" \
  "$(l greeting)" "$(l ship)" "$(l aligned)"
bump "$prefix/bin/mien" "$bin/scenes/ship.json"
expect_rebuild "$bin" "installed: touched bin/mien" \
  "$(c greeting)" "$(c ship)" "$(c wince)" "$(c aligned)" "$csv" "$(l greeting)" "$(l ship)" "$(l wince)" "$(l aligned)"

# The build tree as a package: its mien and the source stdlib.
run_consumer build-tree "$mien_build/tools/mien/mien" "$mien_source/stdlib" -DMien_DIR="$mien_build"

# find_package honours the version file: 0.1 is accepted (above), 1.0 is not.
mkdir -p "$work/version"
cat >"$work/version/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.20)
project(V NONE)
find_package(Mien 1.0 REQUIRED)
EOF
if "$cmake_exe" -S "$work/version" -B "$work/version/build" -DCMAKE_PREFIX_PATH="$prefix" >"$work/version/log" 2>&1; then
  fail "find_package(Mien 1.0) accepted version 0.1"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all checks passed"
