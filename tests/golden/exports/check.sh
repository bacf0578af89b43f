#!/usr/bin/env bash
# Runs every command of samples/exports/README.md through the mien binary and compares each text
# output with the expected file here; the glTF outputs go through the Khronos validator when it is
# installed (tests/gltf/validate.js), and are checked for their magic and JSON header otherwise.
#   check.sh MIEN SOURCE_ROOT WORK_DIR [NODE VALIDATOR_PREFIX]
# MIEN_UPDATE_GOLDEN=1 copies the outputs over the expected files instead of comparing.
set -euo pipefail
mien="$1" root="$2" work="$3" node="${4:-}" validator="${5:-}"
expected="$root/tests/golden/exports"
rm -rf "$work"
mkdir -p "$work/out"
cd "$work"
mkdir -p samples && cp -r "$root/samples/exports" samples/  # commands run from a project-like root

run() { echo "+ mien $*" >&2; "$mien" "$@"; }
run compile samples/exports/scene.mien -o out/scene.json
run compile samples/exports/scene.mien --format csv -o out/scene.csv
run export out/scene.json --format openface --track BEN -o out/scene.openface.csv
run export out/scene.json --format bml -o out/scene.bml
run export out/scene.json --format arkit --track BEN -o out/scene.arkit.csv
run export out/scene.json --format arkit --track BEN -o out/scene.arkit.json
run export out/scene.json --format livelink --fps 30 --track BEN -o out/scene.livelink.csv
run export out/scene.json --format gltf --track BEN -o out/scene.gltf
run export out/scene.json --format glb --track BEN -o out/scene.glb
run diff out/scene.json out/scene.livelink.csv --track-a BEN >out/scene.diff.txt

status=0
for f in scene.csv scene.openface.csv scene.0.bml scene.1.bml scene.arkit.csv scene.arkit.json \
         scene.livelink.csv scene.diff.txt; do
  if [[ "${MIEN_UPDATE_GOLDEN:-}" == 1 ]]; then
    cp "out/$f" "$expected/$f"
  elif ! cmp -s "out/$f" "$expected/$f"; then
    echo "FAIL: out/$f differs from tests/golden/exports/$f (MIEN_UPDATE_GOLDEN=1 rewrites it):"
    diff -u "$expected/$f" "out/$f" | head -20 || true
    status=1
  fi
done
# The timeline JSON names its source; everything else in it is covered by scene.csv.
grep -q '"format": *"mien-timeline"' out/scene.json || { echo "FAIL: out/scene.json is not a mien-timeline"; status=1; }
# scene.mien's words come from its @timing file, and the timeline says so.
grep -q '"timing": *"file"' out/scene.json || { echo "FAIL: out/scene.json does not name its timing source \"file\""; status=1; }

[[ "$(head -c 4 out/scene.glb)" == glTF ]] || { echo "FAIL: out/scene.glb lacks the glTF magic"; status=1; }
grep -q '"targetNames"' out/scene.gltf || { echo "FAIL: out/scene.gltf has no extras.targetNames"; status=1; }
if [[ -n "$node" && -x "$node" ]]; then
  set +e
  "$node" "$root/tests/gltf/validate.js" "$validator" out/scene.gltf out/scene.glb
  rc=$?
  set -e
  if [[ $rc -eq 77 ]]; then echo "note: glTF validator not installed; structure checked only"
  elif [[ $rc -ne 0 ]]; then status=1; fi
fi
if [[ "${MIEN_UPDATE_GOLDEN:-}" == 1 ]]; then echo "rewrote tests/golden/exports/"
elif [[ $status -eq 0 ]]; then echo "every export of samples/exports/scene.mien matches"; fi
exit $status
