// The timing pass: from the script's words to word times, by the text speech model or by a user's
// word-timing file aligned to the script.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/timeline/timeline.h"  // TimedWord

namespace mien {

// One unit of spoken text as the script front end sees it, in reading order across all speakers.
struct SpeechToken {
  enum class Kind {
    Word,        // A spoken word ("don't", "U.N.", "42").
    Pause,       // Punctuation that makes a pause: , ; : . ! ? ... and dashes.
    TurnBreak,   // The speaker changes, or a blank line: a longer pause.
  };
  Kind kind = Kind::Word;
  std::string text;    // The word, or the punctuation characters.
  SourceRange range;   // Where it was written.
};

// The text speech model's settings (script header @rate / @set timing.*).
struct SpeechRate {
  double syllables_per_second = 4.5;  // Conversational English is about 4-5.
  double comma_pause = 0.25;          // , ; : and dashes
  double sentence_pause = 0.5;        // . ! ? and ellipsis
  double turn_pause = 0.8;            // Between speakers or paragraphs.
  double lead_in = 0.2;               // Silence before the first word.
};

// Estimated syllable count of an English word (at least 1 for any word with a letter or digit).
int CountSyllables(const std::string& word);

// Times every Word token by the text model: each word lasts syllables / rate, pauses add silence.
// Returns one TimedWord per Word token, in order.
std::vector<TimedWord> TimeByTextModel(const std::vector<SpeechToken>& tokens, const SpeechRate& rate);

// Reader limits: larger files or more words give a diagnostic instead of an allocation.
constexpr std::size_t kMaxTimingFileBytes = std::size_t{64} << 20;  // 64 MiB
constexpr std::size_t kMaxTimingWords = 1000000;

// True when both times of `word` are finite. Readers mark words the aligner could not time
// (Gentle "not-found-in-audio", WhisperX words without start/end) with NaN start and end, so
// AlignWords still sees their text and interpolates their times.
bool IsTimed(const TimedWord& word);

// A word-timing file read into words with times (formats: docs/timing.md).
struct WordTimingFile {
  std::string format;            // "textgrid", "json-words", "gentle", "whisperx", "mfa-json", "webvtt", "srt".
  std::vector<TimedWord> words;  // In time order; silences dropped; untimed words (NaN) in file order.
};

// Converts file bytes to UTF-8: a UTF-16 LE or BE text with BOM is transcoded, a UTF-8 BOM is
// dropped, anything else is returned unchanged. False (with `error` set) on broken UTF-16.
bool DecodeTimingBytes(const std::string& bytes, std::string& utf8, std::string& error);

// Reads a timing file; the format is detected from content (then extension). Emits
// TimingFileError diagnostics with line and column and returns false on malformed input.
// `sources` receives the file so diagnostics can point into it.
bool LoadWordTimingFile(const std::string& path, SourceManager& sources, Diagnostics& diagnostics,
                        WordTimingFile& out);
// Same, for text already in memory registered as `file` in `diagnostics.sources()`; the text must
// be UTF-8 (pass it through DecodeTimingBytes first; a UTF-16 text gives a diagnostic).
bool ParseWordTimingText(FileId file, Diagnostics& diagnostics, WordTimingFile& out);

// Result of aligning script words to a timing file's words.
struct WordAlignment {
  std::vector<TimedWord> times;     // One per script Word token, in order.
  std::vector<int> missing;         // Indices into `times` of script words with no match, or matched
                                    // to an untimed file word (times interpolated).
  std::vector<int> extra;           // Indices into `timed` of timing-file words matched to nothing.
};

// Aligns script words to timed words robustly: case, punctuation and apostrophes are ignored,
// missing and extra words are tolerated (edit-distance alignment), unmatched script words get
// times interpolated between their matched neighbours (or extrapolated by the text model's rate).
WordAlignment AlignWords(const std::vector<SpeechToken>& tokens, const std::vector<TimedWord>& timed,
                         const SpeechRate& rate);

}  // namespace mien
