// SynthesizeSpeech over espeak-ng's synchronous API, opened with dlopen on first use.
#include <dlfcn.h>
#include <espeak-ng/speak_lib.h>
#include <pthread.h>
#include <sys/mman.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <type_traits>

#include <fmt/format.h>

#include "mien/timing/speech.h"

namespace mien {
namespace {

// The espeak-ng functions Mien calls. The library is opened on first use rather than linked:
// it pulls in some thirty others (PulseAudio, ALSA, X11, codecs) that every `mien` process would
// otherwise map and relocate at start, speech or not (docs/performance.md); and a `mien` on a
// machine without espeak-ng still runs, timing words by the text model (W0406).
struct EspeakApi {
  decltype(&espeak_Initialize) Initialize = nullptr;
  decltype(&espeak_SetSynthCallback) SetSynthCallback = nullptr;
  decltype(&espeak_SetVoiceByName) SetVoiceByName = nullptr;
  decltype(&espeak_SetVoiceByProperties) SetVoiceByProperties = nullptr;
  decltype(&espeak_ListVoices) ListVoices = nullptr;
  decltype(&espeak_SetParameter) SetParameter = nullptr;
  decltype(&espeak_Synth) Synth = nullptr;
  decltype(&espeak_Info) Info = nullptr;
};

// $MIEN_ESPEAK_LIBRARY names another build of the library (a path or a soname).
const char* EspeakLibraryName() {
  const char* name = std::getenv("MIEN_ESPEAK_LIBRARY");
  return name && *name ? name : MIEN_ESPEAK_SONAME;
}

// The library's functions, loaded once per process; nullptr with `error` when it cannot be loaded.
const EspeakApi* LoadEspeak(std::string& error) {
  static EspeakApi api;
  static std::string load_error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    const char* name = EspeakLibraryName();
    void* library = dlopen(name, RTLD_NOW | RTLD_LOCAL);  // Never closed: its thread outlives any caller.
    const char* missing = nullptr;
    auto bind = [&](auto& function, const char* symbol) {
      function =
          library ? reinterpret_cast<std::remove_reference_t<decltype(function)>>(dlsym(library, symbol)) : nullptr;
      if (library && !function && !missing) missing = symbol;
    };
    bind(api.Initialize, "espeak_Initialize");
    bind(api.SetSynthCallback, "espeak_SetSynthCallback");
    bind(api.SetVoiceByName, "espeak_SetVoiceByName");
    bind(api.SetVoiceByProperties, "espeak_SetVoiceByProperties");
    bind(api.ListVoices, "espeak_ListVoices");
    bind(api.SetParameter, "espeak_SetParameter");
    bind(api.Synth, "espeak_Synth");
    bind(api.Info, "espeak_Info");
    if (!library) {
      load_error = fmt::format("espeak-ng could not start: cannot load {} (install libespeak-ng1)", name);
    } else if (missing) {
      load_error = fmt::format("espeak-ng could not start: {} has no function {}", name, missing);
    }
  }
  if (!load_error.empty()) {
    error = load_error;
    return nullptr;
  }
  return &api;
}

// espeak-ng keeps its voice, rate and callback in globals: one synthesis at a time.
std::mutex& EspeakMutex() {
  static std::mutex mutex;
  return mutex;
}

// What the callback collects for one espeak_Synth call; set while the mutex is held.
struct Collector {
  std::vector<int16_t> audio;
  SpeechEvents events;
  int sample_rate = 22050;
  bool out_of_memory = false;
};
Collector* g_collector = nullptr;

int Collect(short* wav, int count, espeak_EVENT* events) {
  Collector* c = g_collector;
  if (!c) return 1;  // Nobody is listening: ask espeak-ng to stop.
  // No exception may cross espeak-ng's C frames: a full memory stops the synthesis instead.
  try {
    if (wav && count > 0) c->audio.insert(c->audio.end(), wav, wav + count);
    for (espeak_EVENT* e = events; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
      int64_t sample = static_cast<int64_t>(e->audio_position) * c->sample_rate / 1000;
      if (e->type == espeakEVENT_WORD) c->events.words.push_back({e->text_position, sample});
      // The name fills all 8 bytes of id.string without a terminating zero when it needs them.
      else if (e->type == espeakEVENT_PHONEME)
        c->events.phonemes.push_back({e->text_position, sample, std::string(e->id.string, strnlen(e->id.string, 8))});
      else if (e->type == espeakEVENT_END || e->type == espeakEVENT_MSG_TERMINATED)
        c->events.clause_ends.push_back(sample);
    }
  } catch (const std::bad_alloc&) {
    c->out_of_memory = true;
    return 1;
  }
  return 0;
}

void* NoWork(void*) { return nullptr; }

// espeak-ng starts a thread and loads its data when it initialises, and abort()s (a failed
// assert in fifo_init) when the thread cannot be created, e.g. under an address-space limit.
// Check first that a thread and room for the data fit, so that case is a diagnostic instead.
bool RoomToStart() {
  constexpr size_t kRoom = size_t{32} << 20;  // Its 8 MB thread stack and a few MB of voice data, twice over.
  void* room = mmap(nullptr, kRoom, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (room == MAP_FAILED) return false;
  pthread_t thread;
  bool ok = pthread_create(&thread, nullptr, NoWork, nullptr) == 0;
  if (ok) pthread_join(thread, nullptr);
  munmap(room, kRoom);
  return ok;
}

// espeak_Initialize once per process; its sample rate, or 0 with `error` when it cannot start.
int Initialise(const EspeakApi& espeak, std::string& error) {
  static int sample_rate = -2;
  if (sample_rate == -2) {
    if (!RoomToStart()) {
      error = "espeak-ng could not start: not enough memory for its thread and data";
      return 0;  // Not remembered: it may fit later.
    }
    // DONT_EXIT: a missing espeak-ng-data must be an error here, not exit() inside the library.
    // PHONEME_EVENTS: the mouth follows the phonemes of the very synthesis that makes the audio.
    sample_rate = espeak.Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                    espeakINITIALIZE_DONT_EXIT | espeakINITIALIZE_PHONEME_EVENTS);
    if (sample_rate > 0) espeak.SetSynthCallback(Collect);
  }
  if (sample_rate <= 0) {
    error = "espeak-ng could not start (is espeak-ng-data installed, or ESPEAK_DATA_PATH set?)";
    return 0;
  }
  return sample_rate;
}

bool SameText(const char* a, const std::string& b) {
  if (!a || std::strlen(a) != b.size()) return false;
  for (size_t i = 0; i < b.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// espeak_SetVoiceByName matches voice names and file names ("en-us" is the file en-US), but
// many voices are known by their language only ("en-gb" is the file "en"): try both.
bool SelectVoice(const EspeakApi& espeak, const std::string& name) {
  if (espeak.SetVoiceByName(name.c_str()) == EE_OK) return true;
  const espeak_VOICE** voices = espeak.ListVoices(nullptr);
  for (int i = 0; voices && voices[i]; ++i) {
    // `languages` is a list of (priority byte, name, NUL), ended by a zero priority.
    for (const char* p = voices[i]->languages; p && *p; p += std::strlen(p + 1) + 2) {
      if (SameText(p + 1, name) || SameText(voices[i]->name, name)) {
        espeak_VOICE spec{};
        spec.languages = p + 1;
        return espeak.SetVoiceByProperties(&spec) == EE_OK;
      }
    }
  }
  return false;
}

int64_t Seconds(double s, int rate) { return static_cast<int64_t>(std::llround(std::max(0.0, s) * rate)); }

}  // namespace

SpeechSynthesis SynthesizeSpeech(const std::vector<SpeechToken>& tokens, const SpeechVoice& voice,
                                 Diagnostics& diagnostics) {
  SpeechSynthesis out;
  size_t word_count = 0;
  for (const SpeechToken& t : tokens) word_count += t.kind == SpeechToken::Kind::Word;
  if (word_count > kMaxSpeechWords) {
    diagnostics.Emit(DiagKind::SpeechUnavailable, tokens.empty() ? SourceRange{} : tokens.front().range,
                     fmt::format("the script has {} words, more than the {} espeak-ng speaks in one take", word_count,
                                 kMaxSpeechWords));
    return out;
  }
  std::lock_guard<std::mutex> lock(EspeakMutex());
  std::string error;
  const EspeakApi* espeak = LoadEspeak(error);
  const int rate = espeak ? Initialise(*espeak, error) : 0;
  if (rate == 0) {
    diagnostics.Emit(DiagKind::SpeechUnavailable, voice.name_range, error);
    return out;
  }
  out.sample_rate = rate;
  out.engine = std::string("espeak-ng ") + espeak->Info(nullptr);
  if (voice.name.empty() || !SelectVoice(*espeak, voice.name)) {
    diagnostics.Emit(DiagKind::SpeechVoiceUnknown, voice.name_range,
                     fmt::format("espeak-ng has no voice '{}'; voices are named by language, e.g. en-us, en-gb, fr, de",
                                 voice.name));
    return out;
  }
  const int wpm = std::clamp(voice.words_per_minute, kMinSpeechWpm, kMaxSpeechWpm);
  espeak->SetParameter(espeakRATE, wpm, 0);

  for (const SpeechToken& t : tokens)
    if (t.kind == SpeechToken::Kind::Word) out.words.push_back(TimedWord{t.text, 0, 0});
  out.phones.reserve(word_count * 4);
  // The take's length in samples so far (out.samples.size() when they are kept).
  size_t take = static_cast<size_t>(Seconds(voice.lead_in, rate));
  if (voice.keep_samples) out.samples.assign(take, 0);
  const int64_t min_edge_silence = rate / 20;  // 50 ms: longer than a stop closure, shorter than a pause.
  std::vector<SpeechText> turns = BuildSpeechTexts(tokens);
  std::vector<int16_t> audio;  // One turn's samples; its memory serves every turn.
  for (size_t i = 0; i < turns.size(); ++i) {
    const SpeechText& turn = turns[i];
    Collector collector;
    collector.sample_rate = rate;
    audio.clear();
    collector.audio.swap(audio);
    g_collector = &collector;
    espeak_ERROR status =
        espeak->Synth(turn.text.c_str(), turn.text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
    g_collector = nullptr;
    if (status != EE_OK || collector.out_of_memory) {
      diagnostics.Emit(DiagKind::SpeechUnavailable, SourceRange{},
                       collector.out_of_memory
                           ? fmt::format("espeak-ng's speech for turn {} does not fit in memory", i + 1)
                           : fmt::format("espeak-ng failed on turn {} (error {})", i + 1, static_cast<int>(status)));
      out.words.clear();
      out.phones.clear();
      out.samples.clear();
      return out;
    }
    std::sort(collector.events.clause_ends.begin(), collector.events.clause_ends.end());
    std::vector<std::pair<double, double>> times =
        TimeTurnWords(turn, collector.events, collector.audio, min_edge_silence);
    // The turn's trailing pause is replaced by turn_pause (or nothing, at the end of the take).
    size_t keep = collector.audio.size();
    while (keep > 0 && collector.audio[keep - 1] == 0) --keep;
    keep = std::max(keep, static_cast<size_t>(std::ceil(times.empty() ? 0.0 : times.back().second)));
    keep = std::min(keep, collector.audio.size());
    if (i > 0) {
      const size_t pause = static_cast<size_t>(Seconds(voice.turn_pause, rate));
      if (voice.keep_samples) out.samples.insert(out.samples.end(), pause, 0);
      take += pause;
    }
    const double offset = static_cast<double>(take);
    for (size_t k = 0; k < times.size(); ++k) {
      TimedWord& w = out.words[static_cast<size_t>(turn.word_index[k])];
      w.start = (offset + times[k].first) / rate;
      w.end = (offset + std::min(times[k].second, static_cast<double>(keep))) / rate;
    }
    for (const TurnPhone& p : TimeTurnPhones(turn, collector.events, static_cast<int64_t>(keep))) {
      int word = p.word >= 0 ? turn.word_index[static_cast<size_t>(p.word)] : -1;
      out.phones.push_back(TimedPhone{p.name, (offset + static_cast<double>(p.start)) / rate,
                                      (offset + static_cast<double>(p.end)) / rate, word});
    }
    if (voice.keep_samples)
      out.samples.insert(out.samples.end(), collector.audio.begin(), collector.audio.begin() + static_cast<long>(keep));
    take += keep;
    collector.audio.swap(audio);
  }
  out.ok = true;
  return out;
}

}  // namespace mien
