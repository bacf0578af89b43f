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

// Parses a "mien-timeline" JSON document. On failure returns false and sets `error` to a message
// naming the offending member; `timeline` is then unspecified.
bool TimelineFromJson(const std::string& text, Timeline& timeline, std::string& error);

// CSV: header "time" then one column per (track, channel) in track order ("AU12_L", prefixed with
// "SPEAKER." when there are several tracks); one row per frame.
std::string TimelineToCsv(const Timeline& timeline);

}  // namespace mien
