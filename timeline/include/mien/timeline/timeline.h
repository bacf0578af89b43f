// The AU-timeline IR: the one contract between the compiler and everything downstream
// (runtime, exporters). Kept small and stable; its JSON form is documented in docs/timeline-format.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mien {

// Which side of the face an AU channel drives. `None` is for AUs without sides (jaw, head, gaze).
enum class Side { None, Left, Right };

// "L", "R" or "" for Side::None.
const char* SideSuffix(Side side);

// One keyframe of a channel's curve: value (intensity in [0,1]) at time (seconds).
struct Key {
  double time = 0;
  double value = 0;
};

// One instance's contribution to a channel. Keys are sorted by time; between two keys the value
// follows the smoothstep easing v0 + (v1 - v0) * u^2 (3 - 2u), u the normalised time; 0 outside.
struct Curve {
  int instance = -1;  // Index into Track::instances.
  std::vector<Key> keys;
};

// How a channel's curves combine where they overlap.
enum class Blend {
  Max,  // Per-AU maximum, as Greta merges face signals: never exceeds the strongest instance.
  Sum,  // Saturating sum: min(1, sum of curves).
};
const char* BlendName(Blend blend);

// The curves of one AU on one side.
struct Channel {
  int au = 0;
  Side side = Side::None;
  std::vector<Curve> curves;
  // Values sampled at the timeline's fps, frame i at time i / fps, size Timeline::frame_count();
  // or empty: the compiler leaves them to the writers (SampledValues), since frames x channels
  // doubles of a long script cost more to fill than everything else the compiler does.
  std::vector<double> samples;

  // "AU12_L", "AU12_R" or "AU26".
  std::string Name() const;
};

// A spoken word with its time interval, as the timing pass placed it.
struct TimedWord {
  std::string text;
  double start = 0;
  double end = 0;
};

// One occurrence of an expression with its four BML sync points (seconds).
struct InstanceRecord {
  std::string expression;  // Canonical dictionary name, or "AU1+AU2" for raw AU emblems.
  std::string emblem;      // The emblem as written.
  double start = 0, attack_peak = 0, relax = 0, end = 0;
  double intensity = 1;
  int line = 0, column = 0;  // Where the emblem was written (1-based).
  struct AuActivation {
    int au = 0;
    Side side = Side::None;
    double intensity = 0;  // Peak value this instance drives the channel to.
  };
  std::vector<AuActivation> aus;
};

// One viseme's weight over time (docs/visemes.md): keys in [0,1], the same easing as Curve.
struct VisemeCurve {
  std::string viseme;  // A viseme of the stdlib's visemes.csv ("sil", "PP", "aa", ...).
  std::vector<Key> keys;
};

// Everything one speaker does: their words, instances and AU channels. The expression channels
// (`channels`) and the speech channels (`speech`, `visemes`) are kept apart so that tools can show
// or drop either; every consumer that shows the face reads them combined (CombineSpeech).
struct Track {
  std::string speaker;
  std::vector<TimedWord> words;
  std::vector<InstanceRecord> instances;
  std::vector<Channel> channels;  // Sorted by (au, side).
  // The mouth AUs the speech drives, sorted by au, Side::None, one curve each (instance -1).
  std::vector<Channel> speech;
  std::vector<VisemeCurve> visemes;  // Each viseme's weight; the weights of a moment sum to 1.

  // The channel for (au, side), or nullptr.
  const Channel* Find(int au, Side side) const;
};

// A compiled script: all tracks on one clock.
struct Timeline {
  // 2 added the tracks' speech channels ("speech", "visemes"); version 1 documents still read.
  static constexpr int kFormatVersion = 2;
  std::string source;  // Script path as given to the compiler.
  std::string timing;  // What timed the words: "text", "espeak" or "file"; empty if not known.
  double fps = 30;
  double duration = 0;  // Seconds; the end of the last word or instance.
  Blend blend = Blend::Max;
  std::vector<Track> tracks;

  // Number of samples per channel: floor(duration * fps) + 1; 0 for a non-positive or NaN fps
  // or duration, and at most INT_MAX for one past every bound (TimelineBoundsProblem).
  int frame_count() const;
};

// The largest frames x channels (over all tracks) a timeline may hold: every reader refuses more
// before it allocates the samples (2^26 doubles, 512 MiB).
constexpr double kMaxTimelineSamples = 1 << 26;

// The bounds every reader holds a timeline to (the timeline JSON reader, and through it export,
// render and diff): fps in (0, 1000], duration in [0, 86400] s, frames x channels at most
// kMaxTimelineSamples. "" when `timeline` is within them, else the first bound it breaks, as a
// clause ("'duration' is 1e+07 s; it must be in [0, 86400] seconds"). A writer checks it first, so
// that it never writes what the readers refuse.
std::string TimelineBoundsProblem(const Timeline& timeline);
// The frames x channels part of those bounds, for a caller that counts channels before making
// them: "" within kMaxTimelineSamples, else the clause ("6000001 frames x 12 channels is more than
// the limit of 67108864 samples").
std::string SampleCountProblem(double frames, double channels);

// Index of the track `spec` names: a speaker name first, then a 0-based index; an empty spec is
// track 0. -1 when none matches (or the timeline has no track).
int FindTrack(const Timeline& timeline, const std::string& spec);

// Value of one curve at time t, by the easing documented on Curve.
double EvaluateCurve(const Curve& curve, double t);
// EvaluateCurve of a curve with `keys` at every frame time i / fps, i = 0 .. values.size() - 1,
// written into `values`: the same values, with the keys walked once in time order instead of
// searched per frame.
void EvaluateCurveAtFrames(const std::vector<Key>& keys, double fps, std::vector<double>& values);
// How far the speech channels' thinned keys may stray from the dense curve they replace, in
// intensity: half of an 8-bit step (1/510), so a consumer that quantises to 8 bits (a PNG, a
// byte weight) rounds the thinned and the dense value at most one step apart, and one step of
// OpenFace's CSV (AU_r to two decimals on its 0-5 scale, 0.002). ARKit and glTF weights are floats.
constexpr double kSpeechKeyTolerance = 1.0 / 510;

// Keys at frame times (frame i at i / fps) that reproduce `values` within `tolerance` at every
// frame under the smoothstep easing of Curve: Douglas-Peucker (Ramer 1972; Douglas & Peucker
// 1973) over (time, value), with the distance measured vertically against the eased segment
// rather than the chord, since the easing is what consumers evaluate. The first and last frame
// and every frame with keep[i] (a lip closure's ends) are keys with their exact time and value;
// so are the ends of pieces of at most 256 frames, which bound the work to 256 evaluations per
// frame. `keep` is empty or values.size() long; fps > 0; an empty `values` gives no keys.
std::vector<Key> SimplifyKeys(const std::vector<double>& values, double fps, double tolerance,
                              const std::vector<bool>& keep = {});

// Value of a channel at time t: its curves combined by `blend`.
double EvaluateChannel(const Channel& channel, double t, Blend blend);

// One channel's values at every frame of `timeline` (frame i at time i / fps), from its curves.
std::vector<double> SampleChannel(const Timeline& timeline, const Channel& channel);
// The channel's stored samples when it has them for every frame, else SampleChannel into `scratch`.
const std::vector<double>& SampledValues(const Timeline& timeline, const Channel& channel,
                                         std::vector<double>& scratch);
// Fills every channel's samples at the timeline's fps.
void SampleTimeline(Timeline& timeline);

// How much the speech owns the mouth at t: 1 - the weight of the viseme "sil" (0 when the track
// has no visemes), clamped to [0,1].
double SpeechActivity(const Track& track, double t);
// SpeechActivity at every frame time i / fps, i = 0 .. values.size() - 1, written into `values`
// (the rest viseme's keys walked once).
void SpeechActivityAtFrames(const Track& track, double fps, std::vector<double>& values);

// The one combination rule of speech and expressions (docs/visemes.md, "Speech and expressions"):
// an AU the speech drives (a channel of `track.speech`) is e * (1 - a) + s * a, with e the
// expression value (the channel of that side, or the unsided one, combined by `blend`), s the
// speech value and a = SpeechActivity: the visemes own the jaw and lip shape while the face speaks,
// and a lip closure (a = 1 on /p b m/) wins over an expression that opens the mouth. AUs the speech
// does not drive (a smile's AU12, the brows) are the expression's alone.
double CombinedValue(const Track& track, int au, Side side, double t, Blend blend);

// `timeline` with the speech folded into each track's channels by CombinedValue, for consumers
// that read channels (render, glTF, ARKit / Live Link, OpenFace, BML): each AU the speech drives
// gets combined channels (one keyed curve, a key per frame, and its samples; both sides when the
// expression drives the AU by side), the others are kept as they are; `speech` and `visemes` are
// emptied. Returns `timeline` itself (no copy) when no track has speech channels, else `storage`
// filled.
const Timeline& CombineSpeech(const Timeline& timeline, Timeline& storage);

// Parses "AU12_L" / "AU26" into (au, side); false if malformed.
bool ParseChannelName(const std::string& name, int& au, Side& side);

}  // namespace mien
