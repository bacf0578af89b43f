#include "mien/interop/diff.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include <fmt/format.h>

namespace mien::interop {

namespace {

// Sums of squares and counts of one part, made into a PartError at the end.
struct PartSums {
  double sq = 0, max_abs = 0;
  long long n = 0;
  int channels = 0;
  void Add(double d) {
    sq += d * d;
    max_abs = std::max(max_abs, d);
    ++n;
  }
  PartError Error() const {
    PartError e;
    e.samples = n;
    e.rms = n ? std::sqrt(sq / static_cast<double>(n)) : 0;
    e.max_abs = max_abs;
    e.channels = channels;
    return e;
  }
};

}  // namespace

TimelineDiff DiffTimelines(const Timeline& input_a, int track_a, const Timeline& input_b, int track_b) {
  // The speech that splits the error: A's, else B's; read before CombineSpeech folds it away.
  const Track& speech_a = input_a.tracks[static_cast<size_t>(track_a)];
  const Track& speech_b = input_b.tracks[static_cast<size_t>(track_b)];
  const Track* speech = !speech_a.visemes.empty() ? &speech_a : !speech_b.visemes.empty() ? &speech_b : nullptr;
  std::set<int> speech_aus;
  if (speech)
    for (const Channel& c : speech->speech) speech_aus.insert(c.au);
  // The faces are compared as shown: speech and expressions combined (docs/visemes.md).
  Timeline storage_a, storage_b;
  const Timeline& a = CombineSpeech(input_a, storage_a);
  const Timeline& b = CombineSpeech(input_b, storage_b);
  const Track& ta = a.tracks[static_cast<size_t>(track_a)];
  const Track& tb = b.tracks[static_cast<size_t>(track_b)];
  TimelineDiff diff;
  diff.fps = std::max(a.fps, b.fps);
  diff.frames = static_cast<int>(std::floor(std::max(a.duration, b.duration) * diff.fps + 1e-9)) + 1;
  std::map<std::pair<int, int>, std::pair<const Channel*, const Channel*>> all;
  for (const Channel& c : ta.channels) all[{c.au, static_cast<int>(c.side)}].first = &c;
  for (const Channel& c : tb.channels) all[{c.au, static_cast<int>(c.side)}].second = &c;
  // An AU that one side has without a side (the speech's AU16) and the other by side (a capture's
  // or an export's AU16_L and AU16_R) is the same movement on both halves of the face: the
  // unsided channel is compared with each side, not reported as missing from both.
  const int none = static_cast<int>(Side::None), left = static_cast<int>(Side::Left),
            right = static_cast<int>(Side::Right);
  for (auto it = all.begin(); it != all.end();) {
    const auto [au, side] = it->first;
    const auto [ca, cb] = it->second;
    const bool has_sides = all.count({au, left}) || all.count({au, right});
    if (side != none || !has_sides || (ca && cb)) {
      ++it;
      continue;
    }
    for (int s : {left, right}) {
      auto& slot = all[{au, s}];  // Inserting into a std::map keeps `it` valid.
      const Channel*& same_timeline = ca ? slot.first : slot.second;
      if (!same_timeline) same_timeline = ca ? ca : cb;
    }
    it = all.erase(it);
  }
  diff.speech_from = speech == &speech_a ? 'A' : speech ? 'B' : 0;
  std::vector<double> activity(static_cast<size_t>(diff.frames), 0.0);
  if (speech) SpeechActivityAtFrames(*speech, diff.fps, activity);
  std::vector<char> speaking(activity.size());
  for (size_t f = 0; f < activity.size(); ++f) diff.speaking_frames += speaking[f] = activity[f] >= 0.5;
  PartSums speech_part, expression_part;
  double total_sq = 0;
  long long total_n = 0;
  for (const auto& [key, pair] : all) {
    ChannelError e;
    e.name = Channel{key.first, static_cast<Side>(key.second), {}, {}}.Name();
    e.in_a = pair.first != nullptr;
    e.in_b = pair.second != nullptr;
    double sq = 0;
    const long long speech_before = speech_part.n, expression_before = expression_part.n;
    const bool speech_au = speech_aus.count(key.first) > 0;
    for (int f = 0; f < diff.frames; ++f) {
      double t = f / diff.fps;
      double va = pair.first ? EvaluateChannel(*pair.first, t, a.blend) : 0;
      double vb = pair.second ? EvaluateChannel(*pair.second, t, b.blend) : 0;
      double d = std::fabs(va - vb);
      sq += d * d;
      e.max_abs = std::max(e.max_abs, d);
      (speech_au && speaking[static_cast<size_t>(f)] ? speech_part : expression_part).Add(d);
    }
    speech_part.channels += speech_part.n > speech_before;
    expression_part.channels += expression_part.n > expression_before;
    e.rms = std::sqrt(sq / diff.frames);
    total_sq += sq;
    total_n += diff.frames;
    diff.max_abs = std::max(diff.max_abs, e.max_abs);
    diff.channels.push_back(e);
  }
  diff.rms = total_n ? std::sqrt(total_sq / static_cast<double>(total_n)) : 0;
  diff.speech = speech_part.Error();
  diff.expression = expression_part.Error();
  return diff;
}

namespace {
const char* Presence(const ChannelError& e) { return e.in_a && e.in_b ? "both" : e.in_a ? "A only" : "B only"; }

// What a part's table row says after its figures.
std::string PartNote(const TimelineDiff& diff, const PartError& part, bool is_speech) {
  const std::string channels = fmt::format("{} channel{}", part.channels, part.channels == 1 ? "" : "s");
  if (!is_speech) return diff.speech_from ? channels + ", the rest of the time" : channels;
  if (!diff.speech_from) return "no speech in either timeline";
  return fmt::format("{} while {}'s speech owns the mouth ({} of {} frames)", channels, diff.speech_from,
                     diff.speaking_frames, diff.frames);
}

std::string PartRow(const char* name, const TimelineDiff& diff, const PartError& part, bool is_speech) {
  if (!part.samples) return fmt::format("{:<10} {:>9} {:>9}  {}\n", name, "-", "-", PartNote(diff, part, is_speech));
  return fmt::format("{:<10} {:>9.6f} {:>9.6f}  {}\n", name, part.rms, part.max_abs, PartNote(diff, part, is_speech));
}

std::string PartCsv(const char* name, const PartError& part) {
  if (!part.samples) return fmt::format("{},,,1,1\n", name);
  return fmt::format("{},{:.6f},{:.6f},1,1\n", name, part.rms, part.max_abs);
}
}  // namespace

std::string FormatDiffTable(const TimelineDiff& diff) {
  std::string out = fmt::format("{} frames at {:g} fps\n{:<10} {:>9} {:>9}  {}\n", diff.frames, diff.fps, "channel",
                                "rms", "max", "in");
  for (const ChannelError& e : diff.channels)
    out += fmt::format("{:<10} {:>9.6f} {:>9.6f}  {}\n", e.name, e.rms, e.max_abs, Presence(e));
  out += PartRow("speech", diff, diff.speech, true);
  out += PartRow("expression", diff, diff.expression, false);
  out += fmt::format("{:<10} {:>9.6f} {:>9.6f}  {} channel{}\n", "overall", diff.rms, diff.max_abs,
                     diff.channels.size(), diff.channels.size() == 1 ? "" : "s");
  return out;
}

std::string FormatDiffCsv(const TimelineDiff& diff) {
  std::string out = "channel,rms,max_abs,in_a,in_b\n";
  for (const ChannelError& e : diff.channels)
    out += fmt::format("{},{:.6f},{:.6f},{},{}\n", e.name, e.rms, e.max_abs, e.in_a ? 1 : 0, e.in_b ? 1 : 0);
  out += PartCsv("speech", diff.speech) + PartCsv("expression", diff.expression);
  out += fmt::format("overall,{:.6f},{:.6f},1,1\n", diff.rms, diff.max_abs);
  return out;
}

}  // namespace mien::interop
