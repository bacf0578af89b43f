#!/usr/bin/env bash
# SmartBody's audio-file voice reads Mien's speech file: tests/data/interop/smartbody/
# read_like_smartbody.py repeats its reader (SOURCE.md there). First the reader on the real file
# of SmartBody's own test data, then on `mien export --format smartbody` of "Mama may buy a map.":
# every <lips> is well formed and contiguous over the timeline, its names are the default face
# definition's, a BMP covers each of the six /m b p/ inside its word, the word syncs are the
# timeline's word times, and the file names the WAV that `mien compile` wrote.
#   smartbody_reads_export.sh MIEN SOURCE_ROOT WORK_DIR
set -euo pipefail
mien="$1" root="$2" work="$3"
data="$root/tests/data/interop/smartbody"
rm -rf "$work" && mkdir -p "$work" && cd "$work"

python3 "$data/read_like_smartbody.py" "$data/yes.bml" >yes.json
python3 - yes.json <<'PY'
import json, sys
got = json.load(open(sys.argv[1]))
assert got["problems"] == [], got["problems"]
assert got["audio"] == "yes.wav", got["audio"]
assert got["syncs"] == {"sp1:T0": 0.38, "sp1:T1": 0.85}, got["syncs"]
assert [v[0] for v in got["visemes"][::2]] == ["_", "OO", "Ih", "Z", "_"], got["visemes"]
assert got["visemes"][2] == ["OO", 1.0, 0.38] and got["visemes"][3] == ["OO", 0.0, 0.5], got["visemes"]
PY

printf 'Mama may buy a map.\n' >mama.mien
# espeak-ng's phones when the build has them (the WAV is written too), else the letter rules.
"$mien" compile mama.mien -o mama.json 2>/dev/null || "$mien" compile mama.mien -o mama.json --speech text
"$mien" export mama.json --format smartbody -o mama.bml
python3 "$data/read_like_smartbody.py" mama.bml >mama.read.json
python3 - mama.json mama.read.json "$root/stdlib/smartbody_visemes.csv" <<'PY'
import csv, json, sys
timeline = json.load(open(sys.argv[1]))
got = json.load(open(sys.argv[2]))
names = {row["smartbody"] for row in csv.DictReader(l for l in open(sys.argv[3]) if not l.startswith("#"))}
assert got["problems"] == [], got["problems"]
assert got["audio"] == "mama.wav", got["audio"]
track = timeline["tracks"][0]
words = track["words"]
want = {}
for k, w in enumerate(words):
    want[f"sp1:T{2 * k}"] = round(w["start"], 3)
    want[f"sp1:T{2 * k + 1}"] = round(w["end"], 3)
assert got["syncs"] == want, (got["syncs"], want)
lips = [(got["visemes"][i][0], got["visemes"][i][1], got["visemes"][i][2], got["visemes"][i + 1][2])
        for i in range(0, len(got["visemes"]), 2)]
assert {l[0] for l in lips} <= names, {l[0] for l in lips} - names
assert lips[0][2] == 0 and abs(lips[-1][3] - round(timeline["duration"], 3)) < 1e-9, (lips[0], lips[-1], timeline["duration"])
for a, b in zip(lips, lips[1:]):
    assert a[3] == b[2], ("not contiguous", a, b)
    assert a[0] != b[0], ("the same viseme twice in a row", a, b)
assert all(0 < l[1] <= 1 for l in lips), lips
# The six bilabials: Ma-ma (2), may, buy, map (m and p), each a BMP inside its own word.
bilabial_words = ["Mama", "Mama", "may", "buy", "map.", "map."]
bmp = [l for l in lips if l[0] == "BMP"]
assert len(bmp) == 6, bmp
def word_at(t):
    for w in words:
        if w["start"] - 1e-3 <= t <= w["end"] + 1e-3:
            return w["text"]
    return None
inside = [word_at((b[2] + b[3]) / 2) for b in bmp]
assert [w.rstrip(".").lower() for w in inside] == [w.rstrip(".").lower() for w in bilabial_words], inside
assert all(b[1] > 0.9 for b in bmp), bmp  # the lips close fully
print(f"SmartBody's reader takes {len(lips)} <lips> and {len(want)} syncs; BMP at",
      ", ".join(f"{b[2]:.3f}-{b[3]:.3f}" for b in bmp))
PY
