// The grammar of expressions: the rules that keep a script physically and socially plausible.
#pragma once

#include <set>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/compiler/instances.h"
#include "mien/compiler/settings.h"
#include "mien/compiler/structure.h"

namespace mien {

// The speech as the mouth will show it, for the rules that meet it (W0510, W0511).
struct SpeechForRules {
  struct Bilabial {
    double start = 0, end = 0;  // Seconds: the phone of a closure viseme (/p b m/).
    int speaker = 0;            // Index into Script::speakers.
    int word = -1;              // Index into RuleInput::words.
  };
  std::vector<Bilabial> bilabials;  // In time order per speaker.
  std::set<int> aus;                // The AUs the speech channels drive (the table's AU columns).
};

// What the rules look at: the placed instances and where their words sit.
struct RuleInput {
  const Script& script;
  const std::vector<Instance>& instances;
  const std::vector<TimedWord>& words;
  const std::vector<WordPosition>& positions;
  const Dictionary& dictionary;
  const ScriptSettings& settings;
  // The mouth of the speech; nullptr when the compile makes no speech channels (--no-visemes,
  // @set speech.visemes off, no phones), and then the speech rules say nothing.
  const SpeechForRules* speech = nullptr;
};

// Runs every rule (codes E0501-W0511, listed in diagnostic_kinds.def); severities follow the
// diagnostics policy, so disabled rules cost nothing visible.
void CheckGrammar(const RuleInput& input, Diagnostics& diagnostics);

}  // namespace mien
