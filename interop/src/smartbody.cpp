#include "mien/interop/smartbody.h"

#include <algorithm>

#include <fmt/format.h>

#include "mien/interop/bml.h"
#include "mien/interop/csv_table.h"

namespace mien::interop {

std::optional<SmartBodyVisemeNames> ParseSmartBodyVisemeNames(FileId file, Diagnostics& diagnostics) {
  CsvTable table;
  if (!ReadCsvTable(file, diagnostics, table)) return std::nullopt;
  if (!RequireColumns(table, {"viseme", "smartbody"}, "SmartBody viseme names", diagnostics)) return std::nullopt;
  const size_t viseme_col = static_cast<size_t>(table.Column("viseme"));
  const size_t name_col = static_cast<size_t>(table.Column("smartbody"));
  SmartBodyVisemeNames out;
  bool ok = true;
  for (const CsvRow& row : table.rows) {
    const CsvCell& viseme = row.cells[viseme_col];
    const CsvCell& name = row.cells[name_col];
    for (const CsvCell* cell : {&viseme, &name}) {
      if (cell->text.empty()) {
        diagnostics.Emit(DiagKind::InteropFileMalformed, {file, row.begin, row.end},
                         fmt::format("column '{}' is empty", cell == &viseme ? "viseme" : "smartbody"));
        ok = false;
      }
    }
    if (viseme.text.empty() || name.text.empty()) continue;
    if (!out.names.emplace(viseme.text, name.text).second) {
      diagnostics.Emit(DiagKind::InteropFileMalformed, {file, viseme.begin, viseme.end},
                       fmt::format("viseme '{}' is named twice", viseme.text));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

std::vector<LipsSegment> LipsSegments(const Timeline& timeline, int track_index) {
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  std::vector<LipsSegment> segments;
  if (track.visemes.empty()) return segments;
  const int frames = timeline.frame_count();
  // Each viseme's weight at every frame, its keys walked once.
  std::vector<std::vector<double>> weights(track.visemes.size(), std::vector<double>(static_cast<size_t>(frames)));
  for (size_t v = 0; v < track.visemes.size(); ++v)
    EvaluateCurveAtFrames(track.visemes[v].keys, timeline.fps, weights[v]);
  size_t current = track.visemes.size();
  for (int f = 0; f < frames; ++f) {
    size_t best = 0;
    for (size_t v = 1; v < weights.size(); ++v)
      if (weights[v][static_cast<size_t>(f)] > weights[best][static_cast<size_t>(f)]) best = v;
    const double w = std::clamp(weights[best][static_cast<size_t>(f)], 0.0, 1.0);
    if (best != current) {
      const double t = f / timeline.fps;
      if (!segments.empty()) segments.back().end = t;
      segments.push_back(LipsSegment{track.visemes[best].viseme, t, t, w});
      current = best;
    }
    segments.back().articulation = std::max(segments.back().articulation, w);
  }
  if (!segments.empty()) segments.back().end = std::max(segments.back().start, timeline.duration);
  return segments;
}

std::vector<std::string> UnnamedVisemes(const Track& track, const SmartBodyVisemeNames& names) {
  std::vector<std::string> out;
  for (const VisemeCurve& v : track.visemes)
    if (!names.names.count(v.viseme) && std::find(out.begin(), out.end(), v.viseme) == out.end())
      out.push_back(v.viseme);
  return out;
}

namespace {
// Seconds as SmartBody's files write them: at most three decimals, no trailing zeros ("0.38").
std::string Seconds(double t) {
  std::string s = fmt::format("{:.3f}", t);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}
}  // namespace

std::string ExportSmartBodySpeech(const Timeline& timeline, int track_index, const SmartBodyVisemeNames& names,
                                  const std::string& audio_ref) {
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  std::string out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<bml>\n";
  out += fmt::format("    <speech id=\"sp1\" start=\"0\" end=\"{}\">\n        <text>\n", Seconds(timeline.duration));
  for (size_t k = 0; k < track.words.size(); ++k) {
    const TimedWord& w = track.words[k];
    out += fmt::format("            <sync id=\"T{}\" time=\"{}\" />{}\n", 2 * k, Seconds(w.start), XmlEscape(w.text));
    out += fmt::format("            <sync id=\"T{}\" time=\"{}\" />\n", 2 * k + 1, Seconds(w.end));
  }
  out += "        </text>\n";
  out += fmt::format(
      "        <description level=\"1\" type=\"audio/x-wav\">\n            <file ref=\"{}\" />\n"
      "        </description>\n    </speech>\n",
      XmlEscape(audio_ref));
  for (const LipsSegment& s : LipsSegments(timeline, track_index)) {
    auto it = names.names.find(s.viseme);
    const std::string& name = it == names.names.end() ? s.viseme : it->second;
    const std::string start = Seconds(s.start), end = Seconds(s.end);
    out += fmt::format(
        "    <lips viseme=\"{}\" articulation=\"{}\" start=\"{}\" ready=\"{}\" relax=\"{}\" end=\"{}\" />\n",
        XmlEscape(name), Seconds(s.articulation), start, start, end, end);
  }
  out += "</bml>\n";
  return out;
}

}  // namespace mien::interop
