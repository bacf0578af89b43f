#include "mien/compiler/codegen.h"

#include <algorithm>
#include <map>
#include <string>
#include <unordered_map>

namespace mien {

Timeline Codegen(const Script& script, const std::vector<Instance>& instances, const std::vector<TimedWord>& words,
                 const ScriptSettings& settings, const SourceFile* file) {
  Timeline timeline;
  const std::string source_path = file ? file->path() : "";
  timeline.source = source_path;
  timeline.fps = settings.fps;
  timeline.blend = settings.blend;

  // Speakers keep their order of first appearance; the implicit "main" only if it was used.
  std::vector<bool> used(script.speakers.size(), false);
  for (size_t w = 0; w < script.word_turn.size(); ++w) {
    used[static_cast<size_t>(script.turn_speaker[static_cast<size_t>(script.word_turn[w])])] = true;
  }
  for (const Instance& inst : instances) used[static_cast<size_t>(inst.track)] = true;
  std::vector<int> track_of(script.speakers.size(), -1);
  for (size_t s = 0; s < script.speakers.size(); ++s) {
    if (!used[s]) continue;
    track_of[s] = static_cast<int>(timeline.tracks.size());
    Track track;
    track.speaker = script.speakers[s];
    timeline.tracks.push_back(std::move(track));
  }

  double duration = 0;
  for (size_t w = 0; w < words.size() && w < script.word_turn.size(); ++w) {
    int speaker = script.turn_speaker[static_cast<size_t>(script.word_turn[w])];
    timeline.tracks[static_cast<size_t>(track_of[static_cast<size_t>(speaker)])].words.push_back(words[w]);
    duration = std::max(duration, words[w].end);
  }

  std::vector<std::map<std::pair<int, Side>, Channel>> channels(timeline.tracks.size());
  for (const Instance& inst : instances) {
    size_t t = static_cast<size_t>(track_of[static_cast<size_t>(inst.track)]);
    Track& track = timeline.tracks[t];
    InstanceRecord record;
    record.expression = inst.item->label;
    const EmblemUse& use = *inst.emblem->use;
    record.emblem = use.refs.empty() ? "" : use.refs[0].text;
    for (size_t r = 1; r < use.refs.size(); ++r) record.emblem += "+" + use.refs[r].text;
    record.start = inst.start;
    record.attack_peak = inst.attack_peak;
    record.relax = inst.relax;
    record.end = inst.end;
    record.intensity = inst.intensity;
    if (file && inst.range.valid()) {
      LineColumn lc = file->Locate(use.range.begin);
      record.line = lc.line;
      record.column = lc.column;
    }
    for (const ChannelActivation& c : inst.channels) record.aus.push_back({c.au, c.side, c.intensity});
    int index = static_cast<int>(track.instances.size());
    for (const ChannelActivation& c : inst.channels) {
      Channel& channel = channels[t][{c.au, c.side}];
      channel.au = c.au;
      channel.side = c.side;
      Curve curve = ChannelCurve(inst, c);
      curve.instance = index;
      channel.curves.push_back(std::move(curve));
    }
    duration = std::max(duration, inst.end);
    track.instances.push_back(std::move(record));
  }
  for (size_t t = 0; t < timeline.tracks.size(); ++t) {
    for (auto& [key, channel] : channels[t]) timeline.tracks[t].channels.push_back(std::move(channel));
  }
  timeline.duration = duration;
  return timeline;  // Unsampled: writers sample each channel when they need frames (timeline.h).
}

namespace {

// The frames where a lip closure begins and ends its full weight (the closure window's flat top,
// where the mouth is exactly the closure viseme's shape): thinning keeps them as keys, so every
// closure keeps its exact value and time (docs/visemes.md).
std::vector<bool> ClosureFrames(const VisemeTable& table, const MouthCurves& mouth) {
  const size_t frames = mouth.weights.empty() ? 0 : mouth.weights[0].size();
  std::vector<bool> keep(frames, false);
  for (size_t v = 0; v < table.visemes.size(); ++v) {
    if (!table.visemes[v].closure) continue;
    const std::vector<double>& w = mouth.weights[v];
    auto full = [&](size_t i) { return w[i] >= 1 - 1e-12; };
    for (size_t i = 0; i < frames; ++i)
      if (full(i) && (i == 0 || !full(i - 1) || i + 1 == frames || !full(i + 1))) keep[i] = true;
  }
  return keep;
}

// The thinned keys of one dense curve and, in `values`, the curve's values at the frames from
// those keys, so that samples and curve agree exactly wherever the timeline is read.
std::vector<Key> ThinKeys(std::vector<double>& values, double fps, const std::vector<bool>& keep) {
  std::vector<Key> keys = SimplifyKeys(values, fps, kSpeechKeyTolerance, keep);
  EvaluateCurveAtFrames(keys, fps, values);  // At 1 fps nearly every frame is a key, for hours.
  return keys;
}

// Each track's phones, by the speaker of their word (phones without a word are left out).
std::vector<std::vector<TimedPhone>> PhonesPerTrack(const Script& script, const std::vector<TimedPhone>& phones,
                                                    const Timeline& timeline) {
  // By name through a map: a scan of the tracks per speaker was speakers x tracks (80,000
  // speakers of one word each).
  std::unordered_map<std::string, int> track_named;
  for (size_t t = 0; t < timeline.tracks.size(); ++t) track_named[timeline.tracks[t].speaker] = static_cast<int>(t);
  std::vector<int> track_of(script.speakers.size(), -1);
  for (size_t s = 0; s < script.speakers.size(); ++s)
    if (auto it = track_named.find(script.speakers[s]); it != track_named.end()) track_of[s] = it->second;
  std::vector<std::vector<TimedPhone>> per_track(timeline.tracks.size());
  for (const TimedPhone& p : phones) {
    if (p.word < 0 || static_cast<size_t>(p.word) >= script.word_turn.size()) continue;
    int speaker = script.turn_speaker[static_cast<size_t>(script.word_turn[static_cast<size_t>(p.word)])];
    int track = track_of[static_cast<size_t>(speaker)];
    if (track >= 0) per_track[static_cast<size_t>(track)].push_back(p);
  }
  return per_track;
}

}  // namespace

int SpeechChannelCount(const Script& script, const std::vector<TimedPhone>& phones, const VisemeTable& table,
                       const Timeline& timeline) {
  if (timeline.tracks.empty() || !(timeline.fps > 0) || timeline.frame_count() <= 0) return 0;
  int per_track = static_cast<int>(table.visemes.size());
  for (size_t p = 0; p < table.parameters.size(); ++p)
    if (table.AuOf(p) > 0) ++per_track;
  int count = 0;
  for (const std::vector<TimedPhone>& track : PhonesPerTrack(script, phones, timeline))
    if (!track.empty()) count += per_track;
  return count;
}

void AddSpeechChannels(const Script& script, const std::vector<TimedPhone>& phones, const std::string& alphabet,
                       const VisemeTable& table, Timeline& timeline) {
  if (timeline.tracks.empty() || !(timeline.fps > 0) || timeline.frame_count() <= 0) return;
  std::vector<std::vector<TimedPhone>> per_track = PhonesPerTrack(script, phones, timeline);
  for (size_t t = 0; t < timeline.tracks.size(); ++t) {
    if (per_track[t].empty()) continue;
    std::vector<VisemeSegment> segments = MakeVisemeSegments(table, per_track[t], alphabet, timeline.duration);
    MouthCurves mouth = Coarticulate(table, segments, timeline.duration, timeline.fps);
    Track& track = timeline.tracks[t];
    const std::vector<bool> keep = ClosureFrames(table, mouth);
    for (size_t p = 0; p < table.parameters.size(); ++p) {
      int au = table.AuOf(p);
      if (au <= 0) continue;  // ARKit weights are for exporters of visemes, not AU channels.
      Channel channel;
      channel.au = au;
      channel.curves.push_back(Curve{-1, ThinKeys(mouth.parameters[p], timeline.fps, keep)});
      channel.samples = std::move(mouth.parameters[p]);
      track.speech.push_back(std::move(channel));
    }
    std::sort(track.speech.begin(), track.speech.end(), [](const Channel& a, const Channel& b) { return a.au < b.au; });
    for (size_t v = 0; v < table.visemes.size(); ++v)
      track.visemes.push_back(VisemeCurve{table.visemes[v].name, ThinKeys(mouth.weights[v], timeline.fps, keep)});
  }
}

}  // namespace mien
