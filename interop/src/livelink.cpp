#include "mien/interop/livelink.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/interop/csv_table.h"

namespace mien::interop {
namespace {

const char* const kRotationColumns[] = {"HeadYaw",     "HeadPitch",   "HeadRoll",      "LeftEyeYaw",  "LeftEyePitch",
                                        "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
static_assert(2 + kArkitShapeCount + std::size(kRotationColumns) == kLiveLinkColumns);

std::array<double, kArkitShapeCount> ShapesAt(const Timeline& timeline, const Track& track, const ArkitMapping& mapping,
                                              double t) {
  return ApplyArkitMapping(
      mapping, track, [&](const Channel& c) { return std::clamp(EvaluateChannel(c, t, timeline.blend), 0.0, 1.0); });
}

// Channel keys of an imported capture, per (au, side).
using ChannelKeys = std::map<std::pair<int, int>, std::vector<Key>>;

// One frame's AU values, inverted from its 52 shape weights, into `values`.
void AddShapeFrame(const ArkitMapping& mapping, const std::array<double, kArkitShapeCount>& shapes,
                   std::map<std::pair<int, int>, double>& values) {
  for (const AuValue& a : InvertArkitMapping(mapping, shapes)) values[{a.au, static_cast<int>(a.side)}] = a.value;
}

// The channels that are non-zero somewhere become the timeline's one track.
void KeepMovingChannels(const ChannelKeys& channels, Timeline& timeline) {
  for (const auto& [key, keys] : channels) {
    bool any = std::any_of(keys.begin(), keys.end(), [](const Key& k) { return k.value != 0; });
    if (any) AddKeyedChannel(timeline.tracks[0], key.first, static_cast<Side>(key.second), keys);
  }
  FinishImportedTimeline(timeline);
}

// Column of each of the 52 shapes in `table`'s header (any spelling), or reports the missing ones.
bool FindShapeColumns(const CsvTable& table, const char* what, Diagnostics& diagnostics, std::vector<int>& shape_col) {
  shape_col.assign(kArkitShapeCount, -1);
  for (size_t c = 0; c < table.header.cells.size(); ++c) {
    int s = FindArkitShape(table.header.cells[c].text);
    if (s >= 0) shape_col[static_cast<size_t>(s)] = static_cast<int>(c);
  }
  std::string missing;
  int missing_count = 0;
  for (int s = 0; s < kArkitShapeCount; ++s)
    if (shape_col[static_cast<size_t>(s)] < 0) {
      if (missing_count++ < 3)
        missing += (missing.empty() ? "'" : ", '") + std::string(LiveLinkShapeOrder()[static_cast<size_t>(s)]) + "'";
    }
  if (missing_count == 0) return true;
  diagnostics.Emit(DiagKind::InteropFileMalformed, {table.file, table.header.begin, table.header.end},
                   fmt::format("{} header lacks {} of the 52 blendshape columns ({}{})", what, missing_count, missing,
                               missing_count > 3 ? ", ..." : ""));
  return false;
}

// Reads the 52 shape cells of `row`; false (reported) when one is not a number.
bool ReadShapes(const CsvTable& table, const CsvRow& row, const std::vector<int>& shape_col, Diagnostics& diagnostics,
                std::array<double, kArkitShapeCount>& shapes) {
  for (int s = 0; s < kArkitShapeCount; ++s) {
    std::optional<double> v = NumberCell(table, row, shape_col[static_cast<size_t>(s)], diagnostics);
    if (!v) return false;
    shapes[static_cast<size_t>(s)] = *v;
  }
  return true;
}

std::string W(double v) {
  std::string s = fmt::format("{:.6f}", v);
  return s == "-0.000000" ? "0.000000" : s;
}

}  // namespace

std::string ExportArkitCsv(const Timeline& input, int track_index, const ArkitMapping& mapping) {
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  std::string out = "frame,time";
  for (int i = 0; i < kArkitShapeCount; ++i) out += "," + ArkitName(i);
  out += "\n";
  for (int f = 0; f < timeline.frame_count(); ++f) {
    double t = f / timeline.fps;
    out += fmt::format("{},{:.6f}", f, t);
    for (double w : ShapesAt(timeline, track, mapping, t)) out += "," + W(w);
    out += "\n";
  }
  return out;
}

std::string ExportArkitJson(const Timeline& input, int track_index, const ArkitMapping& mapping) {
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  nlohmann::json doc;
  doc["format"] = "mien-arkit";
  doc["version"] = 1;
  doc["speaker"] = track.speaker;
  doc["fps"] = timeline.fps;
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < kArkitShapeCount; ++i) names.push_back(ArkitName(i));
  doc["names"] = names;
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 0; f < timeline.frame_count(); ++f) {
    double t = f / timeline.fps;
    nlohmann::json weights = nlohmann::json::array();
    for (double w : ShapesAt(timeline, track, mapping, t)) weights.push_back(std::round(w * 1e6) / 1e6);
    frames.push_back({{"time", t}, {"weights", weights}});
  }
  doc["frames"] = frames;
  return doc.dump() + "\n";
}

double MaxAuValue(const Track& track, int au, double t, Blend blend) {
  double v = 0;
  for (const Channel& c : track.channels)
    if (c.au == au) v = std::max(v, EvaluateChannel(c, t, blend));
  return std::clamp(v, 0.0, 1.0);
}

HeadTurn HeadTurnAt(const Track& track, double t, Blend blend, const LiveLinkAngles& angles) {
  auto v = [&](int au) { return MaxAuValue(track, au, t, blend); };
  return {(v(51) - v(52)) * angles.head_yaw, (v(54) - v(53)) * angles.head_pitch, (v(55) - v(56)) * angles.head_roll};
}

long long LiveLinkFrameCount(const Timeline& timeline, int fps) {
  return static_cast<long long>(std::floor(timeline.duration * fps + 1e-9)) + 1;
}

std::string LiveLinkTimecode(long long frame, int fps) {
  long long seconds = frame / fps;
  return fmt::format("{:02d}:{:02d}:{:02d}:{:02d}.000", seconds / 3600, seconds / 60 % 60, seconds % 60, frame % fps);
}

std::string ExportLiveLinkCsv(const Timeline& input, int track_index, const ArkitMapping& mapping, int fps,
                              const LiveLinkAngles& a) {
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  std::string out = "Timecode,BlendShapeCount";
  for (const char* name : LiveLinkShapeOrder()) out += std::string(",") + name;
  for (const char* name : kRotationColumns) out += std::string(",") + name;
  out += "\n";
  const long long frames = LiveLinkFrameCount(timeline, fps);
  for (long long f = 0; f < frames; ++f) {
    double t = static_cast<double>(f) / fps;
    out += LiveLinkTimecode(f, fps) + ",61";
    for (double w : ShapesAt(timeline, track, mapping, t)) out += "," + W(w);
    auto v = [&](int au) { return MaxAuValue(track, au, t, timeline.blend); };
    double eye_yaw = (v(61) - v(62)) * a.eye_yaw, eye_pitch = (v(64) - v(63)) * a.eye_pitch;
    const HeadTurn head = HeadTurnAt(track, t, timeline.blend, a);
    double rot[9] = {head.yaw, head.pitch, head.roll, eye_yaw, eye_pitch, 0, eye_yaw, eye_pitch, 0};
    for (double r : rot) out += "," + W(r);
    out += "\n";
  }
  return out;
}

std::optional<Timeline> ImportLiveLinkCsv(FileId file, const ArkitMapping& mapping, Diagnostics& diagnostics,
                                          const LiveLinkImportOptions& options) {
  CsvTable table;
  bool ok = ReadCsvTable(file, diagnostics, table);
  if (table.header.cells.empty()) return std::nullopt;
  std::vector<std::string> required = {"Timecode"};
  for (const char* r : kRotationColumns) required.push_back(r);
  if (!RequireColumns(table, required, "Live Link Face", diagnostics)) return std::nullopt;
  std::vector<int> shape_col;
  if (!FindShapeColumns(table, "Live Link Face", diagnostics, shape_col)) return std::nullopt;
  int tc_col = table.Column("Timecode");
  struct Row {
    long long seconds;
    double frame;  // Frame number plus fraction within the second.
    std::array<double, kArkitShapeCount> shapes;
    double rot[9];
  };
  std::vector<Row> rows;
  double max_frame = 0;
  for (const CsvRow& row : table.rows) {
    const CsvCell& tc = row.cells[static_cast<size_t>(tc_col)];
    int hh, mm, ss, ff, used = 0;
    double frac = 0;
    bool good = std::sscanf(tc.text.c_str(), "%d:%d:%d:%d%n", &hh, &mm, &ss, &ff, &used) == 4;
    if (good && used < static_cast<int>(tc.text.size())) {
      int more = 0;
      good = tc.text[static_cast<size_t>(used)] == '.' &&
             std::sscanf(tc.text.c_str() + used, "%lf%n", &frac, &more) == 1 &&
             used + more == static_cast<int>(tc.text.size());
    }
    if (!good || hh < 0 || mm < 0 || mm > 59 || ss < 0 || ss > 59 || ff < 0 || ff > 119) {
      diagnostics.Emit(DiagKind::InteropFileMalformed, {file, tc.begin, tc.end},
                       fmt::format("timecode '{}' is not HH:MM:SS:FF.fff", tc.text));
      ok = false;
      continue;
    }
    Row r{(hh * 60LL + mm) * 60 + ss, ff + frac, {}, {}};
    max_frame = std::max(max_frame, static_cast<double>(ff));
    bool cells_ok = ReadShapes(table, row, shape_col, diagnostics, r.shapes);
    for (int k = 0; k < 9 && cells_ok; ++k) {
      std::optional<double> v = NumberCell(table, row, table.Column(kRotationColumns[k]), diagnostics);
      if (!v) cells_ok = false;
      else r.rot[k] = *v;
    }
    if (!cells_ok) {
      ok = false;
      continue;
    }
    rows.push_back(r);
  }
  if (!ok) return std::nullopt;
  if (rows.empty()) {
    diagnostics.Emit(DiagKind::InteropFileMalformed, {file, table.header.begin, table.header.end},
                     "Live Link Face file has no data rows");
    return std::nullopt;
  }
  int fps = options.fps;
  if (fps <= 0) {
    bool long_clip = rows.back().seconds - rows.front().seconds >= 1;
    fps = max_frame >= 30 || !long_clip ? 60 : 30;
  }
  Timeline timeline;
  timeline.source = diagnostics.sources().file(file).path();
  timeline.fps = fps;
  timeline.tracks.emplace_back();
  double t0 = rows.front().seconds + rows.front().frame / fps;
  ChannelKeys channels;
  std::vector<double> times;
  double last = -1;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    double t = r.seconds + r.frame / fps - t0;
    // Subframe fractions are the same on every row of a steady recording: snap onto the grid.
    if (std::fabs(t * fps - std::round(t * fps)) < 0.01) t = std::round(t * fps) / fps;
    if (t <= last) {
      const CsvCell& tc = table.rows[i].cells[static_cast<size_t>(tc_col)];
      diagnostics.Emit(DiagKind::InteropFileMalformed, {file, tc.begin, tc.end},
                       fmt::format("timecode '{}' does not increase on the previous row's", tc.text));
      return std::nullopt;
    }
    last = t;
    std::map<std::pair<int, int>, double> values;
    AddShapeFrame(mapping, r.shapes, values);
    const LiveLinkAngles& an = options.angles;
    double eye_yaw = (r.rot[3] + r.rot[6]) / 2, eye_pitch = (r.rot[4] + r.rot[7]) / 2;
    auto put = [&](int au, double v) {
      double& slot = values[{au, static_cast<int>(Side::None)}];
      slot = std::max(slot, std::clamp(v, 0.0, 1.0));
    };
    put(51, r.rot[0] / an.head_yaw);
    put(52, -r.rot[0] / an.head_yaw);
    put(53, -r.rot[1] / an.head_pitch);
    put(54, r.rot[1] / an.head_pitch);
    put(55, r.rot[2] / an.head_roll);
    put(56, -r.rot[2] / an.head_roll);
    put(61, eye_yaw / an.eye_yaw);
    put(62, -eye_yaw / an.eye_yaw);
    put(63, -eye_pitch / an.eye_pitch);
    put(64, eye_pitch / an.eye_pitch);
    for (auto& [key, v] : values) channels[key].push_back({t, v});
    timeline.duration = t;
  }
  KeepMovingChannels(channels, timeline);
  return timeline;
}

std::optional<Timeline> ImportArkitCsv(FileId file, const ArkitMapping& mapping, Diagnostics& diagnostics) {
  CsvTable table;
  bool ok = ReadCsvTable(file, diagnostics, table);
  if (table.header.cells.empty()) return std::nullopt;
  if (!RequireColumns(table, {"time"}, "ARKit weights", diagnostics)) return std::nullopt;
  std::vector<int> shape_col;
  if (!FindShapeColumns(table, "ARKit weights", diagnostics, shape_col)) return std::nullopt;
  int time_col = table.Column("time");
  std::vector<double> times;
  std::vector<std::array<double, kArkitShapeCount>> frames;
  for (const CsvRow& row : table.rows) {
    std::optional<double> t = NumberCell(table, row, time_col, diagnostics);
    std::array<double, kArkitShapeCount> shapes{};
    if (!t || !ReadShapes(table, row, shape_col, diagnostics, shapes)) {
      ok = false;
      continue;
    }
    const CsvCell& cell = row.cells[static_cast<size_t>(time_col)];
    if (!times.empty() && *t <= times.back()) {
      diagnostics.Emit(DiagKind::InteropFileMalformed, {file, cell.begin, cell.end},
                       fmt::format("time {} does not increase on the previous row's", cell.text));
      return std::nullopt;
    }
    times.push_back(*t);
    frames.push_back(shapes);
  }
  if (!ok) return std::nullopt;
  if (times.empty()) {
    diagnostics.Emit(DiagKind::InteropFileMalformed, {file, table.header.begin, table.header.end},
                     "ARKit weights file has no data rows");
    return std::nullopt;
  }
  Timeline timeline;
  timeline.source = diagnostics.sources().file(file).path();
  // The file has times but no rate: the median step gives it (whole frames per second).
  double fps = 30;
  if (times.size() >= 2) {
    std::vector<double> steps;
    for (size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    fps = std::clamp(std::round(1 / steps[steps.size() / 2]), 1.0, 1000.0);
  }
  timeline.fps = fps;
  timeline.tracks.emplace_back();
  ChannelKeys channels;
  for (size_t i = 0; i < times.size(); ++i) {
    double t = times[i] - times.front();
    std::map<std::pair<int, int>, double> values;
    AddShapeFrame(mapping, frames[i], values);
    for (auto& [key, v] : values) channels[key].push_back({t, v});
    timeline.duration = t;
  }
  KeepMovingChannels(channels, timeline);
  return timeline;
}

}  // namespace mien::interop
