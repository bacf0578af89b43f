// JSON and CSV forms of the timeline IR (schema: docs/timeline-format.md).
#pragma once

#include <cstddef>
#include <string>

#include "mien/timeline/timeline.h"

namespace mien {

// Serialises `timeline` as the versioned JSON document "mien-timeline" v1.
std::string TimelineToJson(const Timeline& timeline, bool with_samples = true);

// How many samples a document of `document_bytes` may leave to the reader to compute from curves
// (channels without "samples"): 2^18 plus 4 per byte, so that what a reader makes stays in
// proportion to what it read (a written sample costs at least two bytes and takes eight).
inline double ComputedSampleLimit(size_t document_bytes) {
  return static_cast<double>(1 << 18) + 4.0 * static_cast<double>(document_bytes);
}

// How many values (rows x columns) a per-frame export (OpenFace, ARKit, Live Link) of a document of
// `document_bytes` may write: 2^22 plus 4 per byte, in proportion to what was read (a compiled
// timeline carries at least one sample of two bytes per frame and channel).
inline double ExportValueLimit(size_t document_bytes) {
  return static_cast<double>(1 << 22) + 4.0 * static_cast<double>(document_bytes);
}

// How many points (frames x vertices) `mien render` may deform and write for a document of
// `document_bytes`: 2^26 plus 2048 per byte, and never more than 2^30 (12 GiB of point cache).
// Compiled timelines (383-940 bytes a frame for the samples) may so drive 700,000 vertices a
// frame up to that cap, while 150 bytes of keyed curves reach 67 M points (800 MB), not 2^30.
inline double RenderPointLimit(size_t document_bytes) {
  const double scaled = static_cast<double>(1 << 26) + 2048.0 * static_cast<double>(document_bytes);
  return scaled < static_cast<double>(1 << 30) ? scaled : static_cast<double>(1 << 30);
}

// Parses a "mien-timeline" JSON document. On failure returns false and sets `error` to a message
// naming the offending member; `timeline` is then unspecified.
bool TimelineFromJson(const std::string& text, Timeline& timeline, std::string& error);

// CSV: header "time" then one column per (track, channel) in track order ("AU12_L", prefixed with
// "SPEAKER." when there are several tracks); one row per frame.
std::string TimelineToCsv(const Timeline& timeline);

}  // namespace mien
