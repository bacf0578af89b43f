// The preview bundle (docs/preview-bundle.md, "mien-preview-bundle" version 1): a timeline on a
// face as the JSON document the preview page draws. The morph weights are the runtime's own
// (mien/runtime/animate.h: UnitDrive over the face's AuModel, as `mien render` drives it), so
// the page shows what the renderer renders.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/runtime/animate.h"
#include "mien/timeline/timeline.h"

namespace mien::preview {

// [begin, end) UTF-8 byte offsets into the script's text.
using ByteRange = std::pair<uint32_t, uint32_t>;

// Where a track's words and instances were written: one entry per Track::words and per
// Track::instances (nullopt where unknown); empty vectors when the script is not known.
struct TrackSources {
  std::vector<std::optional<ByteRange>> words;
  std::vector<std::optional<ByteRange>> emblems;
};

// Everything a bundle is made of. `timeline` and `face` must be set and outlive the call.
struct BundleInput {
  const Timeline* timeline = nullptr;
  const runtime::Face* face = nullptr;
  // Part of each triangle (ids into part_roles, the roles of docs/preview-bundle.md's mesh table),
  // one per triangle of the fan triangulation of face.mesh.faces; empty: all skin.
  std::vector<std::string> part_roles;
  std::vector<uint8_t> triangle_parts;
  std::string title;        // The page's heading; empty: the script's file.
  bool has_script = false;  // Whether script_file/script_text are given.
  std::string script_file, script_text;
  std::vector<TrackSources> sources;  // Per timeline track, or empty.
  std::string diagnostics_json;       // RenderJson's array of the compile's diagnostics, or empty.
  std::string wav;                    // The speech as a WAV file, or empty for none.
  std::string inspect_json;           // MakeInspect's object (mien/preview/inspect.h), or empty.
};

// What MakeBundle produced, for the command's summary line.
struct BundleSummary {
  int frames = 0;
  int morphs = 0;
  size_t bytes = 0;
};

// The largest bundle written: 64 MiB of JSON (the default head's bundle is about 3 MB; a page far
// larger than that is slow to open in a browser). Checked from the sizes before anything is
// encoded (docs/limits.md).
constexpr double kMaxBundleBytes = double(64 << 20);

// A morph vertex moving less than this many millimetres is left out of its sparse target: the
// default head's sampled shapes move nearly every vertex by about 0.01 mm, which no still can show.
constexpr double kMorphThresholdMm = 0.05;

// The roles and per-triangle parts of the default head (runtime/head: ICT-FaceKit), in the
// triangle order MakeBundle writes for `mesh` (the built-in face's mesh). False with `error` when
// the built-in head cannot be decoded.
bool DefaultHeadParts(const runtime::Mesh& mesh, std::vector<std::string>& roles, std::vector<uint8_t>& triangle_parts,
                      std::string& error);

// Writes the bundle JSON of `input` into `json`. One morph target per model unit that any track
// drives (UnitField at intensity 1: exact for the linear and sampled units, the chord of the
// turn for rotation units such as the jaw), weights per frame from UnitDrive::Evaluate. Channels
// no unit answers to get AuNotInModel warnings naming `face->name`. Refuses a bundle larger than
// kMaxBundleBytes with OutputTooLarge for `output_name` before encoding it. False on error.
bool MakeBundle(const BundleInput& input, const std::string& output_name, std::string& json, BundleSummary& summary,
                Diagnostics& diagnostics);

}  // namespace mien::preview
