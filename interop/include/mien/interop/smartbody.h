// SmartBody's speech file for recorded audio: what its audio-file speech voice reads beside each
// WAV (an utterance's .bml): the words' times as <sync> marks and the visemes as <lips>.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/timeline/timeline.h"

namespace mien::interop {

// Mien's visemes (stdlib/visemes.csv) by the names a SmartBody face definition gives its viseme
// poses (stdlib/smartbody_visemes.csv: "PP" -> "BMP", "sil" -> "_", ...).
struct SmartBodyVisemeNames {
  std::map<std::string, std::string> names;
};

// Reads a viseme names CSV (columns `viseme` and `smartbody`); nullopt with located diagnostics
// for a missing column, an empty name, or a viseme given twice.
std::optional<SmartBodyVisemeNames> ParseSmartBodyVisemeNames(FileId file, Diagnostics& diagnostics);

// One <lips> element: the viseme that weighs most over [start, end), and its largest weight there.
struct LipsSegment {
  std::string viseme;  // Mien's name.
  double start = 0, end = 0, articulation = 0;
};

// The visemes of `track` as contiguous segments over [0, duration]: at each frame i / fps the
// viseme of the largest weight (the first in the track's order on a tie), consecutive frames of
// one viseme merged. Empty when the track has no visemes.
std::vector<LipsSegment> LipsSegments(const Timeline& timeline, int track);

// The visemes of `track` that `names` does not name (each once, in the track's order).
std::vector<std::string> UnnamedVisemes(const Track& track, const SmartBodyVisemeNames& names);

// The utterance file: <bml><speech id="sp1"> with the words in <text>, <sync id="T2k"> at word k's
// start and <sync id="T2k+1"> at its end, and <description type="audio/x-wav"><file ref=AUDIO>;
// then one <lips viseme articulation start ready relax end> per LipsSegment (ready = start,
// relax = end, as SmartBody's own files), times in seconds from the audio's start.
std::string ExportSmartBodySpeech(const Timeline& timeline, int track, const SmartBodyVisemeNames& names,
                                  const std::string& audio_ref);

}  // namespace mien::interop
