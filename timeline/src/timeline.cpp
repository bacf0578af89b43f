#include "mien/timeline/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <fmt/format.h>

namespace mien {

const char* SideSuffix(Side side) {
  switch (side) {
    case Side::Left: return "L";
    case Side::Right: return "R";
    case Side::None: return "";
  }
  return "";
}

std::string Channel::Name() const {
  std::string name = "AU" + std::to_string(au);
  if (side != Side::None) name += std::string("_") + SideSuffix(side);
  return name;
}

const Channel* Track::Find(int au, Side side) const {
  for (const Channel& channel : channels) {
    if (channel.au == au && channel.side == side) return &channel;
  }
  return nullptr;
}

int Timeline::frame_count() const {
  if (!(fps > 0) || !(duration >= 0)) return 0;
  // Checked before the conversion: a duration of 1e300 s once gave -2147483647 frames.
  const double frames = std::floor(duration * fps + 1e-9) + 1;
  return frames < static_cast<double>(std::numeric_limits<int>::max()) ? static_cast<int>(frames)
                                                                       : std::numeric_limits<int>::max();
}

std::string TimelineBoundsProblem(const Timeline& timeline) {
  if (!(timeline.fps > 0 && timeline.fps <= 1000))
    return fmt::format("'fps' is {}; it must be in (0, 1000]", timeline.fps);
  if (!(timeline.duration >= 0 && timeline.duration <= 24 * 3600))
    return fmt::format("'duration' is {} s; it must be in [0, 86400] seconds", timeline.duration);
  double channels = 0;
  for (const Track& track : timeline.tracks)
    channels += static_cast<double>(track.channels.size() + track.speech.size() + track.visemes.size());
  return SampleCountProblem(timeline.frame_count(), channels);
}

std::string SampleCountProblem(double frames, double channels) {
  if (frames * channels <= kMaxTimelineSamples) return "";
  return fmt::format("{} frames x {} channels is more than the limit of {} samples", frames, channels,
                     static_cast<long long>(kMaxTimelineSamples));
}

const char* BlendName(Blend blend) { return blend == Blend::Max ? "max" : "sum"; }

namespace {

// The eased value between two consecutive keys at t, k0.time <= t < k1.time.
double EaseBetween(const Key& k0, const Key& k1, double t) {
  double span = k1.time - k0.time;
  if (span <= 0) return k1.value;
  double u = (t - k0.time) / span;
  double s = u * u * (3.0 - 2.0 * u);
  return k0.value + (k1.value - k0.value) * s;
}

// The curve's value at t, given `next`, the index of its first key later than t (upper_bound):
// the rules of EvaluateCurve, shared by the search and the frame walk.
double ValueAt(const std::vector<Key>& keys, size_t next, double t) {
  if (keys.empty() || t < keys.front().time || t > keys.back().time) return 0.0;
  if (next == keys.size()) return keys.back().value;
  if (next == 0) return keys.front().value;
  return EaseBetween(keys[next - 1], keys[next], t);
}

}  // namespace

double EvaluateCurve(const Curve& curve, double t) {
  const std::vector<Key>& keys = curve.keys;
  auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const Key& k) { return x < k.time; });
  return ValueAt(keys, static_cast<size_t>(it - keys.begin()), t);
}

void EvaluateCurveAtFrames(const std::vector<Key>& keys, double fps, std::vector<double>& values) {
  size_t next = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double t = static_cast<double>(i) / fps;
    while (next < keys.size() && !(t < keys[next].time)) ++next;
    values[i] = ValueAt(keys, next, t);
  }
}

std::vector<Key> SimplifyKeys(const std::vector<double>& values, double fps, double tolerance,
                              const std::vector<bool>& keep) {
  const size_t n = values.size();
  std::vector<bool> key(n, false);
  if (n == 0) return {};
  constexpr size_t kPiece = 256;
  key[0] = key[n - 1] = true;
  for (size_t i = 0; i < n; ++i) key[i] = key[i] || i % kPiece == 0 || (i < keep.size() && keep[i]);
  // Each stretch between two forced keys is split at its worst frame until every frame is within
  // the tolerance of the eased segment through its ends (an explicit stack: no recursion depth).
  std::vector<std::pair<size_t, size_t>> todo;
  for (size_t a = 0; a + 1 < n;) {
    size_t b = a + 1;
    while (!key[b]) ++b;
    todo.emplace_back(a, b);
    a = b;
  }
  while (!todo.empty()) {
    auto [a, b] = todo.back();
    todo.pop_back();
    if (b - a < 2) continue;
    double worst = -1;
    size_t at = a;
    const double span = static_cast<double>(b - a);
    for (size_t k = a + 1; k < b; ++k) {
      const double u = static_cast<double>(k - a) / span;
      const double eased = values[a] + (values[b] - values[a]) * u * u * (3.0 - 2.0 * u);
      const double error = std::abs(values[k] - eased);
      if (error > worst) worst = error, at = k;
    }
    if (!(worst > tolerance)) continue;
    key[at] = true;
    todo.emplace_back(a, at);
    todo.emplace_back(at, b);
  }
  std::vector<Key> keys;
  for (size_t i = 0; i < n; ++i)
    if (key[i]) keys.push_back(Key{static_cast<double>(i) / fps, values[i]});
  return keys;
}

double EvaluateChannel(const Channel& channel, double t, Blend blend) {
  double value = 0.0;
  for (const Curve& curve : channel.curves) {
    double v = EvaluateCurve(curve, t);
    value = blend == Blend::Max ? std::max(value, v) : value + v;
  }
  return std::min(value, 1.0);
}

std::vector<double> SampleChannel(const Timeline& timeline, const Channel& channel) {
  const int frames = timeline.frame_count();
  const double fps = timeline.fps;
  // Each curve touches only the frames inside its keys, so a long script costs time in
  // proportion to its curves' lengths, not to frames x curves.
  std::vector<double> samples(static_cast<size_t>(frames), 0.0);
  for (const Curve& curve : channel.curves) {
    if (curve.keys.empty()) continue;
    int first = std::max(0, static_cast<int>(std::ceil(curve.keys.front().time * fps - 1e-9)));
    int last = std::min(frames - 1, static_cast<int>(std::floor(curve.keys.back().time * fps + 1e-9)));
    for (int i = first; i <= last; ++i) {
      double v = EvaluateCurve(curve, i / fps);
      double& s = samples[static_cast<size_t>(i)];
      s = timeline.blend == Blend::Max ? std::max(s, v) : std::min(1.0, s + v);
    }
  }
  return samples;
}

const std::vector<double>& SampledValues(const Timeline& timeline, const Channel& channel,
                                         std::vector<double>& scratch) {
  if (channel.samples.size() == static_cast<size_t>(timeline.frame_count())) return channel.samples;
  scratch = SampleChannel(timeline, channel);
  return scratch;
}

void SampleTimeline(Timeline& timeline) {
  for (Track& track : timeline.tracks)
    for (Channel& channel : track.channels) channel.samples = SampleChannel(timeline, channel);
}

namespace {

// The rule itself (docs/visemes.md): expression e, speech s, speech activity a.
double Combine(double e, double s, double a) { return std::clamp(e * (1 - a) + s * a, 0.0, 1.0); }

const Channel* SpeechChannel(const Track& track, int au) {
  for (const Channel& c : track.speech)
    if (c.au == au) return &c;
  return nullptr;
}

const VisemeCurve* Silence(const Track& track) {
  for (const VisemeCurve& v : track.visemes)
    if (v.viseme == "sil") return &v;
  return nullptr;
}

double ExpressionValue(const Track& track, int au, Side side, double t, Blend blend) {
  double e = 0;
  for (const Channel& c : track.channels)
    if (c.au == au && (side == Side::None || c.side == side || c.side == Side::None))
      e = std::max(e, EvaluateChannel(c, t, blend));
  return e;
}

}  // namespace

double SpeechActivity(const Track& track, double t) {
  if (track.visemes.empty()) return 0;
  const VisemeCurve* sil = Silence(track);
  if (!sil) return 1;  // Speech without a rest shape: the speech always owns the mouth.
  Curve curve;
  curve.keys = sil->keys;
  return std::clamp(1 - EvaluateCurve(curve, t), 0.0, 1.0);
}

void SpeechActivityAtFrames(const Track& track, double fps, std::vector<double>& values) {
  const VisemeCurve* sil = track.visemes.empty() ? nullptr : Silence(track);
  if (!sil) {
    std::fill(values.begin(), values.end(), track.visemes.empty() ? 0.0 : 1.0);
    return;
  }
  EvaluateCurveAtFrames(sil->keys, fps, values);
  for (double& v : values) v = std::clamp(1 - v, 0.0, 1.0);
}

double CombinedValue(const Track& track, int au, Side side, double t, Blend blend) {
  double e = ExpressionValue(track, au, side, t, blend);
  const Channel* speech = SpeechChannel(track, au);
  if (!speech) return e;
  return Combine(e, EvaluateChannel(*speech, t, Blend::Max), SpeechActivity(track, t));
}

const Timeline& CombineSpeech(const Timeline& timeline, Timeline& storage) {
  bool any = false;
  for (const Track& track : timeline.tracks) any = any || !track.speech.empty() || !track.visemes.empty();
  if (!any) return timeline;
  storage = timeline;
  const int frames = timeline.frame_count();
  const double fps = timeline.fps;
  for (Track& track : storage.tracks) {
    if (track.speech.empty() && track.visemes.empty()) continue;
    std::vector<double> activity(static_cast<size_t>(frames));
    SpeechActivityAtFrames(track, fps, activity);
    std::vector<Channel> out;
    for (Channel& c : track.channels)
      if (!SpeechChannel(track, c.au)) out.push_back(std::move(c));
    std::vector<double> scratch;
    for (const Channel& speech : track.speech) {
      std::vector<double> s = SampleChannel(timeline, speech);
      bool sided = false;
      for (const Channel& c : timeline.tracks[static_cast<size_t>(&track - storage.tracks.data())].channels)
        sided = sided || (c.au == speech.au && c.side != Side::None);
      std::vector<Side> sides = sided ? std::vector<Side>{Side::Left, Side::Right} : std::vector<Side>{Side::None};
      const Track& original = timeline.tracks[static_cast<size_t>(&track - storage.tracks.data())];
      for (Side side : sides) {
        // The expression's value of this side: its own channel or the unsided one, the larger.
        std::vector<double> e(static_cast<size_t>(frames), 0.0);
        for (const Channel& c : original.channels) {
          if (c.au != speech.au || !(c.side == side || c.side == Side::None)) continue;
          const std::vector<double>& v = SampledValues(timeline, c, scratch);
          for (size_t f = 0; f < e.size(); ++f) e[f] = std::max(e[f], v[f]);
        }
        Channel combined;
        combined.au = speech.au;
        combined.side = side;
        Curve curve;
        curve.keys.reserve(static_cast<size_t>(frames));
        combined.samples.resize(static_cast<size_t>(frames));
        for (int f = 0; f < frames; ++f) {
          const size_t i = static_cast<size_t>(f);
          combined.samples[i] = Combine(e[i], s[i], activity[i]);
          curve.keys.push_back(Key{f / fps, combined.samples[i]});
        }
        combined.curves.push_back(std::move(curve));
        out.push_back(std::move(combined));
      }
    }
    std::sort(out.begin(), out.end(), [](const Channel& a, const Channel& b) {
      return a.au != b.au ? a.au < b.au : static_cast<int>(a.side) < static_cast<int>(b.side);
    });
    track.channels = std::move(out);
    track.speech.clear();
    track.visemes.clear();
  }
  return storage;
}

bool ParseChannelName(const std::string& name, int& au, Side& side) {
  if (name.size() < 3 || name.compare(0, 2, "AU") != 0) return false;
  size_t i = 2;
  int value = 0;
  size_t digits = 0;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) && digits < 3) {
    value = value * 10 + (name[i] - '0');
    ++i;
    ++digits;
  }
  if (digits == 0) return false;
  if (i == name.size()) {
    au = value;
    side = Side::None;
    return true;
  }
  if (i + 2 == name.size() && name[i] == '_' && (name[i + 1] == 'L' || name[i + 1] == 'R')) {
    au = value;
    side = name[i + 1] == 'L' ? Side::Left : Side::Right;
    return true;
  }
  return false;
}

int FindTrack(const Timeline& timeline, const std::string& spec) {
  if (spec.empty()) return timeline.tracks.empty() ? -1 : 0;
  for (size_t i = 0; i < timeline.tracks.size(); ++i)
    if (timeline.tracks[i].speaker == spec) return static_cast<int>(i);
  if (spec.size() <= 6 && std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); })) {
    int index = std::stoi(spec);
    if (index < static_cast<int>(timeline.tracks.size())) return index;
  }
  return -1;
}

}  // namespace mien
