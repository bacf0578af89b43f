// Per-AU error between two timelines (mien diff).
#pragma once

#include <string>
#include <vector>

#include "mien/timeline/timeline.h"

namespace mien::interop {

struct ChannelError {
  std::string name;  // "AU12_L"
  double rms = 0, max_abs = 0;
  bool in_a = false, in_b = false;
};

// The error over a set of (channel, frame) samples.
struct PartError {
  double rms = 0, max_abs = 0;
  long long samples = 0;  // 0: the part is empty (rms and max_abs are 0).
  int channels = 0;       // Channels with at least one sample in the part.
};

struct TimelineDiff {
  double fps = 0;                      // The finer of the two rates.
  int frames = 0;                      // Frames compared: 0 .. floor(max duration x fps).
  std::vector<ChannelError> channels;  // Every (au, side) in either track, sorted.
  double rms = 0, max_abs = 0;         // Over all channels and frames.
  // The speech's part and the expressions' (docs/interop.md, "mien diff"): a sample is the
  // speech's when its AU is one the speech drives and the speech owns the mouth then (speech
  // activity at least 0.5), else the expressions'. The speech is A's track's, or B's when A's has
  // none; `speech_from` is 'A', 'B', or 0 when neither track has speech (all is expression).
  PartError speech, expression;
  char speech_from = 0;
  int speaking_frames = 0;  // Frames at which the speech owns the mouth.
};

// Compares track `track_a` of `a` with `track_b` of `b` at every frame of the finer rate over the
// longer duration, evaluating each channel of the faces as shown (CombineSpeech; absent channels
// are 0), and splits the error into the speech's part and the expressions'.
TimelineDiff DiffTimelines(const Timeline& a, int track_a, const Timeline& b, int track_b);

// The table printed by mien diff: one row per channel, then "speech", "expression" and "overall".
std::string FormatDiffTable(const TimelineDiff& diff);
// Same as CSV: channel,rms,max_abs,in_a,in_b, then the "speech", "expression" and "overall" rows
// (an empty part has empty rms and max_abs).
std::string FormatDiffCsv(const TimelineDiff& diff);

}  // namespace mien::interop
