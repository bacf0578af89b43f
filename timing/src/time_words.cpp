// TimeWords: the one place that decides what times a script's words (a word-timing file,
// espeak-ng or the text model) and reports what happened.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <unordered_map>

#include <fmt/format.h>

#include "mien/timing/timing.h"
#ifdef MIEN_HAVE_ESPEAK
#include "mien/timing/speech.h"
#endif

namespace mien {
namespace {

// LetterPhones spread over each word's interval. A script says the same words again and again:
// each distinct word is spelled out once.
std::vector<TimedPhone> PhonesFromLetters(const std::vector<TimedWord>& words) {
  std::vector<TimedPhone> phones;
  std::unordered_map<std::string, std::vector<std::string>> spelled;
  for (size_t k = 0; k < words.size() && phones.size() < kMaxTimingPhones; ++k) {
    auto it = spelled.find(words[k].text);
    if (it == spelled.end()) it = spelled.emplace(words[k].text, LetterPhones(words[k].text)).first;
    std::vector<TimedPhone> spread = SpreadPhones(it->second, words[k].start, words[k].end, static_cast<int>(k));
    phones.insert(phones.end(), std::make_move_iterator(spread.begin()), std::make_move_iterator(spread.end()));
  }
  if (phones.size() > kMaxTimingPhones) phones.resize(kMaxTimingPhones);
  return phones;
}

// Gives each of a file's phones the script word whose interval holds its middle, or -1.
void AssignWords(std::vector<TimedPhone>& phones, const std::vector<TimedWord>& words) {
  size_t k = 0;  // Both are in time order: one pass.
  for (TimedPhone& p : phones) {
    double middle = 0.5 * (p.start + p.end);
    while (k < words.size() && words[k].end <= middle) ++k;
    p.word = k < words.size() && words[k].start <= middle ? static_cast<int>(k) : -1;
  }
}

// Each word's phones from `spoken` (timed against `spoken_words`) moved linearly into the word's
// interval in `words`; a word without phones there keeps none (one alphabet per speech).
std::vector<TimedPhone> FitPhones(const std::vector<TimedPhone>& spoken, const std::vector<TimedWord>& spoken_words,
                                  const std::vector<TimedWord>& words) {
  std::vector<std::vector<const TimedPhone*>> per_word(words.size());
  for (const TimedPhone& p : spoken)
    if (p.word >= 0 && static_cast<size_t>(p.word) < words.size()) per_word[static_cast<size_t>(p.word)].push_back(&p);
  std::vector<TimedPhone> out;
  for (size_t k = 0; k < words.size(); ++k) {
    const double to_start = words[k].start, to_end = words[k].end;
    if (per_word[k].empty()) continue;
    // espeak-ng's first phone may start before the word's trimmed start: clamp into the interval.
    const double from_start = std::min(spoken_words[k].start, per_word[k].front()->start);
    const double from_end = std::max(spoken_words[k].end, per_word[k].back()->end);
    const double scale = (to_end - to_start) / (from_end - from_start);
    for (const TimedPhone* p : per_word[k]) {
      double a = std::clamp(to_start + (p->start - from_start) * scale, to_start, to_end);
      double b = std::clamp(to_start + (p->end - from_start) * scale, to_start, to_end);
      if (b > a) out.push_back(TimedPhone{p->name, a, b, static_cast<int>(k)});
    }
  }
  return out;
}

// Times the words by espeak-ng or, when that is not wanted or not possible, by the text model.
TimedSpeech TimeBySpeech(const std::vector<SpeechToken>& tokens, const TimingRequest& request,
                         Diagnostics& diagnostics) {
  TimedSpeech out;
  out.source = "text";
  out.phone_alphabet = kPhonesArpabet;
  if (request.source == SpeechSource::Text) {
    out.words = TimeByTextModel(tokens, request.rate);
    out.phones = PhonesFromLetters(out.words);
    return out;
  }
#ifdef MIEN_HAVE_ESPEAK
  bool has_words = false;
  for (const SpeechToken& t : tokens) has_words = has_words || t.kind == SpeechToken::Kind::Word;
  if (!has_words) return out;
  SpeechVoice voice;
  voice.name = request.voice;
  voice.name_range = request.voice_range;
  voice.words_per_minute = request.words_per_minute;
  voice.lead_in = std::isfinite(request.rate.lead_in) ? request.rate.lead_in : SpeechRate{}.lead_in;
  voice.turn_pause = std::isfinite(request.rate.turn_pause) ? request.rate.turn_pause : SpeechRate{}.turn_pause;
  // Auto falls back to the text model when espeak-ng cannot start, with a warning instead of its error.
  Diagnostics speech_diagnostics(diagnostics.sources());
  SpeechSynthesis speech = SynthesizeSpeech(tokens, voice, speech_diagnostics);
  for (const Diagnostic& d : speech_diagnostics.all()) {
    bool fallback = request.source == SpeechSource::Auto && d.kind == DiagKind::SpeechUnavailable;
    Diagnostic& copy =
        fallback ? diagnostics.Emit(DiagKind::SpeechFallback, d.range, d.message + "; the text model timed the words")
                 : diagnostics.Emit(d.kind, d.range, d.message);
    copy.path = d.path;
  }
  if (!speech.ok) {
    out.words = TimeByTextModel(tokens, request.rate);
    out.phones = PhonesFromLetters(out.words);
    return out;
  }
  out.source = "espeak";
  out.audio = std::move(speech.samples);
  out.sample_rate = speech.sample_rate;
  out.words = std::move(speech.words);
  out.phones = std::move(speech.phones);
  out.phone_alphabet = kPhonesEspeak;
  return out;
#else
  if (request.source == SpeechSource::Espeak)
    diagnostics.Emit(DiagKind::SpeechUnavailable, SourceRange{},
                     "this build of mien has no espeak-ng (install libespeak-ng-dev and rebuild); use --speech text");
  out.words = TimeByTextModel(tokens, request.rate);
  out.phones = PhonesFromLetters(out.words);
  return out;
#endif
}

}  // namespace

TimedSpeech TimeWords(const std::vector<SpeechToken>& tokens, const TimingRequest& request, SourceManager& sources,
                      Diagnostics& diagnostics) {
  if (request.timing_file.empty()) return TimeBySpeech(tokens, request, diagnostics);
  TimedSpeech out;
  out.source = "file";
  const std::string& path = request.timing_file;
  const std::string name = std::filesystem::path(path).filename().string();
  out.files_read.push_back(path);
  WordTimingFile file;
  if (!LoadWordTimingFile(path, sources, diagnostics, file)) {
    out.words = TimeByTextModel(tokens, request.rate);
    out.phones = PhonesFromLetters(out.words);
    out.phone_alphabet = kPhonesArpabet;
    return out;
  }
  WordAlignment alignment = AlignWords(tokens, file.words, request.rate);
  if (!alignment.missing.empty()) {
    std::vector<const SpeechToken*> word_tokens;
    for (const SpeechToken& t : tokens)
      if (t.kind == SpeechToken::Kind::Word) word_tokens.push_back(&t);
    const SpeechToken* first = word_tokens[static_cast<size_t>(alignment.missing.front())];
    std::string list;
    for (size_t i = 0; i < alignment.missing.size() && i < 5; ++i)
      list += (i ? ", " : "") + ("'" + word_tokens[static_cast<size_t>(alignment.missing[i])]->text + "'");
    if (alignment.missing.size() > 5) list += fmt::format(" and {} more", alignment.missing.size() - 5);
    diagnostics.Emit(DiagKind::TimingWordMissing, first->range,
                     fmt::format("{} script word{} not found in {} ({}); {} interpolated", alignment.missing.size(),
                                 alignment.missing.size() == 1 ? " is" : "s are", name, list,
                                 alignment.missing.size() == 1 ? "its time is" : "their times are"));
  }
  if (!alignment.extra.empty()) {
    diagnostics.Emit(DiagKind::TimingExtraWords, request.timing_range.valid() ? request.timing_range : SourceRange{},
                     fmt::format("{} has {} word{} the script does not", name, alignment.extra.size(),
                                 alignment.extra.size() == 1 ? "" : "s"));
  }
  out.words = std::move(alignment.times);
  if (!file.phones.empty()) {
    out.phones = std::move(file.phones);
    out.phone_alphabet = file.phone_alphabet;
    AssignWords(out.phones, out.words);
    return out;
  }
  // A words-only file: the phonemes espeak-ng says for the script, fitted into the file's words.
  out.phone_alphabet = kPhonesArpabet;
#ifdef MIEN_HAVE_ESPEAK
  if (request.source != SpeechSource::Text) {
    const bool asked = request.source == SpeechSource::Espeak;
    const size_t most = asked ? kMaxSpeechWords : kMaxFittedSpeechWords;
    if (out.words.size() > most) {
      diagnostics.Emit(DiagKind::PhonesByLetters, request.timing_range.valid() ? request.timing_range : SourceRange{},
                       fmt::format("{} times {} words, more than the {} whose phones espeak-ng places{}; the letter "
                                   "rules placed them",
                                   name, out.words.size(), most,
                                   asked ? std::string(" (in one take)")
                                         : fmt::format(" by default (--speech espeak: {})", kMaxSpeechWords)));
    } else {
      SpeechVoice voice;
      voice.name = request.voice;
      voice.words_per_minute = request.words_per_minute;
      voice.keep_samples = false;                  // Only the phones are fitted into the file's words.
      Diagnostics ignored(diagnostics.sources());  // Without espeak-ng the letters place the phones.
      SpeechSynthesis speech = SynthesizeSpeech(tokens, voice, ignored);
      if (speech.ok && speech.words.size() == out.words.size()) {
        out.phones = FitPhones(speech.phones, speech.words, out.words);
        out.phone_alphabet = kPhonesEspeak;
        return out;
      }
    }
  }
#endif
  out.phones = PhonesFromLetters(out.words);
  return out;
}

const char* SpeechSourceName(SpeechSource source) {
  switch (source) {
    case SpeechSource::Auto: return "auto";
    case SpeechSource::Text: return "text";
    case SpeechSource::Espeak: return "espeak";
  }
  return "auto";
}

bool ParseSpeechSource(const std::string& name, SpeechSource& source) {
  for (SpeechSource s : {SpeechSource::Auto, SpeechSource::Text, SpeechSource::Espeak}) {
    if (name == SpeechSourceName(s)) {
      source = s;
      return true;
    }
  }
  return false;
}

bool SpeechBuiltIn() {
#ifdef MIEN_HAVE_ESPEAK
  return true;
#else
  return false;
#endif
}

}  // namespace mien
