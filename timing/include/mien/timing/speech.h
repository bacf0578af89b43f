// Offline speech through the espeak-ng library: word times for the script's own text at a chosen
// voice and rate, and the speech itself as mono 16-bit PCM (docs/timing.md, "espeak-ng").
// Part of mien_timing; SynthesizeSpeech exists when espeak-ng's headers were found (MIEN_HAVE_ESPEAK).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/base/file_io.h"
#include "mien/timeline/timeline.h"  // TimedWord
#include "mien/timing/timing.h"      // SpeechToken

namespace mien {

// Which espeak-ng voice speaks, how fast, and the silences Mien adds around espeak's own pauses.
struct SpeechVoice {
  std::string name = "en-us";  // An espeak-ng voice name or language ("en-us", "en-gb", "fr").
  int words_per_minute = 175;  // espeak-ng's rate; it accepts 80 to 450.
  double lead_in = 0.2;        // Silence before the first word (as the text model's lead_in).
  double turn_pause = 0.8;     // Silence between turns (speaker changes, blank lines).
  SourceRange name_range;      // Where the voice was chosen (@set speech.voice), for diagnostics.
  // False: SpeechSynthesis::samples stays empty (the times are the same), for a caller that needs
  // only the times and phones (an hour of speech is 150 MB of PCM).
  bool keep_samples = true;
};

// espeak-ng's rate limits in words per minute.
constexpr int kMinSpeechWpm = 80;
constexpr int kMaxSpeechWpm = 450;

// Longer scripts are not spoken (about an hour at 175 wpm, 150 MB of PCM): SpeechUnavailable.
constexpr size_t kMaxSpeechWords = 10000;
// By default (--speech auto) espeak-ng places the phones of a words-only timing file of at most
// this many words (about 25 minutes, 1.4 s of synthesis); past it the letter rules do (N0408), so
// that 1 MB of timing file is read in under 2 s. --speech espeak allows kMaxSpeechWords.
constexpr size_t kMaxFittedSpeechWords = 4000;

// Speech for a script: one time per Word token and the audio those times describe.
struct SpeechSynthesis {
  bool ok = false;                 // False when a diagnostic was emitted and nothing was synthesised.
  std::vector<TimedWord> words;    // One per Word token, in order; starts strictly increase, no overlap.
  std::vector<TimedPhone> phones;  // espeak-ng's PHONEME events (mnemonic names), pauses dropped.
  std::vector<int16_t> samples;    // Mono PCM, the whole take from t = 0.
  int sample_rate = 0;             // Samples per second (22050 for espeak-ng's voices).
  std::string engine;              // "espeak-ng 1.51" (library version), for reports.
};

// The text one turn is spoken from, with each word's place in it.
struct SpeechText {
  std::string text;             // UTF-8: the turn's words joined by spaces, punctuation kept.
  std::vector<int> word_index;  // Index among all Word tokens of the script, per word of the turn.
  std::vector<int> first_char;  // 1-based code-point offset of each word in `text` (espeak's text_position).
  std::vector<int> syllables;   // CountSyllables of each word, to share merged intervals.
};

// Splits the tokens at turn breaks and writes each turn as a text for the synthesiser: words
// separated by one space, each Pause token's punctuation attached to the word before it.
// Turns without words are dropped.
std::vector<SpeechText> BuildSpeechTexts(const std::vector<SpeechToken>& tokens);

// What the synthesiser reported for one turn: word starts by character position, clause ends.
struct SpeechEvents {
  struct WordEvent {
    int text_position = 0;  // 1-based code-point offset into SpeechText::text.
    int64_t sample = 0;     // Where the word starts in the turn's audio.
  };
  struct PhonemeEvent {
    int text_position = 0;  // 1-based code-point offset into SpeechText::text.
    int64_t sample = 0;     // Where the phoneme starts in the turn's audio.
    std::string name;       // espeak-ng's mnemonic, at most 8 bytes; "_" and "_:" are pauses.
  };
  std::vector<WordEvent> words;        // In the order reported.
  std::vector<int64_t> clause_ends;    // Samples where a clause or the sentence ends.
  std::vector<PhonemeEvent> phonemes;  // In the order reported.
};

// One phone of a turn in samples relative to the turn's start; `word` indexes the turn's words.
struct TurnPhone {
  std::string name;
  int64_t start = 0, end = 0;  // start < end.
  int word = -1;               // Index into SpeechText::word_index, -1 before the first word.
};

// The phones of one turn from its PHONEME events: each starts at its event and ends at the next
// phoneme event (pauses included), clause end or `audio_end`, whichever is first; pauses ("_",
// "_:", an empty name) are dropped, as are events out of order and phones cut to nothing by
// `audio_end`. A phone belongs to the word whose text holds its text_position.
std::vector<TurnPhone> TimeTurnPhones(const SpeechText& text, const SpeechEvents& events, int64_t audio_end);

// Times the words of one turn from its events and audio (samples relative to the turn's start):
// each event belongs to the word whose text holds its position (several events in one word
// keep the first; events out of order are dropped); a word without an event shares the interval
// of the timed word before it (or after it, at the turn's start) by syllables; an interval runs to
// the next timed word's start or the next clause end, then loses its leading and trailing silence.
// Silent runs shorter than `min_edge_silence` samples (stop closures) stay part of the word.
// Returns [start, end) in samples (fractional where a shared interval is split), one pair per word
// of `text`, with start < end <= next start.
std::vector<std::pair<double, double>> TimeTurnWords(const SpeechText& text, const SpeechEvents& events,
                                                     const std::vector<int16_t>& audio, int64_t min_edge_silence);

// Speaks the script's Word tokens with `voice` and times them and their phonemes: lead-in silence, then each turn
// as espeak-ng says it (its own pauses for punctuation, silence trimmed at the turn's end),
// turns separated by `voice.turn_pause`. An unknown voice gives SpeechVoiceUnknown; an
// espeak-ng that cannot start or fails, or more than kMaxSpeechWords words, give
// SpeechUnavailable; all leave `ok` false.
// Thread-safe: espeak-ng has global state, so calls are serialised; it is initialised once.
SpeechSynthesis SynthesizeSpeech(const std::vector<SpeechToken>& tokens, const SpeechVoice& voice,
                                 Diagnostics& diagnostics);

// A RIFF/WAVE file of mono 16-bit little-endian PCM at `sample_rate`: 44-byte header
// (fmt chunk of 16 bytes, data chunk of 2 bytes per sample) followed by the samples.
std::string EncodeWav(const std::vector<int16_t>& samples, int sample_rate);

// Writes EncodeWav(samples, sample_rate) to `path` through a temporary file in the same folder
// and a rename (a failure leaves any previous file untouched). False with `error` set on failure.
bool WriteWav(const std::string& path, const std::vector<int16_t>& samples, int sample_rate, std::string& error);

// A WAV written under a temporary name beside `path` (an OutputFile) and moved into place by
// Commit, so that another output can be written between the two steps and a failure there
// leaves no WAV behind. The temporary file is removed when the object goes away uncommitted.
class StagedWav {
 public:
  StagedWav() = default;
  StagedWav(const StagedWav&) = delete;
  StagedWav& operator=(const StagedWav&) = delete;
  ~StagedWav();
  // Writes the temporary file; false with `error` set (and nothing left on disk) on failure.
  bool Stage(const std::string& path, const std::vector<int16_t>& samples, int sample_rate, std::string& error);
  // Renames the staged file to its path; false with `error` set on failure (the file is removed).
  bool Commit(std::string& error);

 private:
  OutputFile out_;
  bool staged_ = false;
};

}  // namespace mien
