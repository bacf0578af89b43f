// The grammar of expressions meets speech: a mouth expression that the visemes must override.
//   W0510 lips-closed-over-speech: the lips held pressed, tightened or sucked in (AU23, AU24, AU28)
//         over spoken words: no one speaks with pressed lips, and the speech moves the lips there.
//   W0511 mouth-open-over-bilabial: the mouth held wide open (AU27, or AU26 at its maximum) over a
//         /p b m/, where the lips must close for the speech (docs/visemes.md, "Speech and
//         expressions"). Parted lips (AU25) and a jaw dropped less than fully are how a mouth that
//         laughs or smiles while it speaks looks: the speech closes it for a bilabial and nobody
//         sees a fight, so they are not flagged (laughter, relief, happiness_open over dialogue).
#include <fmt/format.h>

#include "rules/rule_families.h"

namespace mien::rules {
namespace {

// An AU counts as held at a moment from this intensity: between FACS's trace (A, 0.2 on Mien's
// scale) and slight (B, 0.4), below which a closed or open mouth is a trace a viewer hardly reads.
constexpr double kHeld = 0.3;
// A jaw drop reads as a mouth held open against the speech only at FACS's maximum (E, 1.0; 0.9
// and up): a laugh's D-level drop over words is what a laughing speaker's mouth does.
constexpr double kJawDropHeld = 0.9;

int SpeakerOfWord(const Script& script, size_t word) {
  if (word >= script.word_turn.size()) return -1;
  const size_t turn = static_cast<size_t>(script.word_turn[word]);
  return turn < script.turn_speaker.size() ? script.turn_speaker[turn] : -1;
}

const char* ClosedVerb(int au) {
  switch (au) {
    case 23: return "tightened";
    case 24: return "pressed";
    default: return "sucked in";
  }
}

void CheckClosedOverWords(const RuleInput& input, const Instance& inst, Diagnostics& diagnostics) {
  for (const ChannelActivation& c : inst.channels) {
    if (c.au != 23 && c.au != 24 && c.au != 28) continue;
    std::vector<size_t> held;
    double most = 0;
    for (size_t w = 0; w < input.words.size(); ++w) {
      const TimedWord& word = input.words[w];
      if (SpeakerOfWord(input.script, w) != inst.track || word.end > inst.end || word.start < inst.start) continue;
      const double v = ChannelValueAt(inst, c, 0.5 * (word.start + word.end));
      if (v >= kHeld) held.push_back(w), most = std::max(most, v);
    }
    if (held.size() < 2) continue;  // One word said through a press is an effect; more is a held mouth.
    const bool speech_au = input.speech->aus.count(c.au) > 0;
    diagnostics.Emit(
        DiagKind::LipsClosedOverSpeech, inst.range,
        fmt::format(
            "'{}' keeps the lips {} (AU{} at {:.2f}) over {} spoken words, '{}' to '{}'; {}", NameOf(inst),
            ClosedVerb(c.au), c.au, most, held.size(), input.words[held.front()].text, input.words[held.back()].text,
            speech_au ? fmt::format("the visemes own AU{} while the face speaks, so it shows only in the pauses", c.au)
                      : fmt::format("AU{} stays on while the visemes open and close the mouth", c.au)));
    return;  // One warning per instance.
  }
}

void CheckOpenOverBilabials(const RuleInput& input, const Instance& inst, Diagnostics& diagnostics) {
  for (const ChannelActivation& c : inst.channels) {
    if (c.au != 26 && c.au != 27) continue;
    const double held = c.au == 26 ? kJawDropHeld : kHeld;
    const SpeechForRules::Bilabial* first = nullptr;
    int count = 0;
    double most = 0;
    for (const SpeechForRules::Bilabial& b : input.speech->bilabials) {
      if (b.speaker != inst.track || b.end < inst.start || b.start > inst.end) continue;
      const double v = ChannelValueAt(inst, c, 0.5 * (b.start + b.end));
      if (v < held) continue;
      if (!first) first = &b;
      ++count;
      most = std::max(most, v);
    }
    if (!first) continue;
    const std::string word = first->word >= 0 && static_cast<size_t>(first->word) < input.words.size()
                                 ? fmt::format(" in '{}'", input.words[static_cast<size_t>(first->word)].text)
                                 : "";
    diagnostics.Emit(
        DiagKind::MouthOpenOverBilabial, inst.range,
        fmt::format("'{}' holds the mouth open (AU{} at {:.2f}) over {} (/p b m/), the first at {:.2f}s{}; "
                    "the lips close there for the speech, so the open mouth is interrupted",
                    NameOf(inst), c.au, most, count == 1 ? "a bilabial" : fmt::format("{} bilabials", count),
                    first->start, word));
    return;
  }
}

}  // namespace

void CheckSpeechMouth(const RuleInput& input, Diagnostics& diagnostics) {
  if (!input.speech) return;
  for (const Instance& inst : input.instances) {
    CheckClosedOverWords(input, inst, diagnostics);
    CheckOpenOverBilabials(input, inst, diagnostics);
  }
}

}  // namespace mien::rules
