// Codegen: placed instances to the AU-timeline IR, sampled at the chosen frame rate.
#pragma once

#include <string>
#include <vector>

#include "mien/compiler/instances.h"
#include "mien/compiler/settings.h"
#include "mien/timeline/timeline.h"
#include "mien/timing/visemes.h"

namespace mien {

// Builds one track per speaker that speaks or emotes. Each instance adds one curve per channel
// with keys (start, 0), (attackPeak, v), (relax, v), (end, 0), v = AU intensity x emblem intensity;
// curves combine by `settings.blend` and are sampled at `settings.fps`. `file` (may be null) is the
// script, for the source path and each instance's line and column.
Timeline Codegen(const Script& script, const std::vector<Instance>& instances, const std::vector<TimedWord>& words,
                 const ScriptSettings& settings, const SourceFile* file);

// Adds the speech channels (docs/visemes.md) to `timeline`'s tracks: each track's phones (by
// their word's speaker) through `table` and Cohen-Massaro coarticulation, sampled at the timeline's
// fps: one Track::speech channel per AU column of the table (keys at each frame where the value
// changes) and one Track::visemes curve per viseme. Phones without a word are left out.
void AddSpeechChannels(const Script& script, const std::vector<TimedPhone>& phones, const std::string& alphabet,
                       const VisemeTable& table, Timeline& timeline);
// How many channels AddSpeechChannels would add (speech channels and viseme curves), so that a
// caller can check the timeline's bounds before that frames x channels work.
int SpeechChannelCount(const Script& script, const std::vector<TimedPhone>& phones, const VisemeTable& table,
                       const Timeline& timeline);

}  // namespace mien
