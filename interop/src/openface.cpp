#include "mien/interop/openface.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "mien/interop/csv_table.h"

namespace mien::interop {

const std::vector<int>& OpenFaceIntensityAus() {
  static const std::vector<int> aus = {1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45};
  return aus;
}

namespace {

bool HasSides(int au) { return au != 17 && au != 23 && au != 25 && au != 26 && au != 45; }

}  // namespace

std::vector<std::string> OpenFaceColumns() {
  std::vector<std::string> columns = {"frame", "face_id", "timestamp", "confidence", "success"};
  for (const char* g : {"gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z", "gaze_angle_x",
                        "gaze_angle_y", "pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"})
    columns.push_back(g);
  const std::vector<int>& aus = OpenFaceIntensityAus();
  for (int au : aus) columns.push_back(fmt::format("AU{:02d}_r", au));
  for (int au : aus) {
    if (au == 45) columns.push_back("AU28_c");  // Presence columns are sorted: AU28 sits between AU26 and AU45.
    columns.push_back(fmt::format("AU{:02d}_c", au));
  }
  return columns;
}

std::vector<std::string> OpenFaceUnmappedChannels(const Track& track) {
  const std::vector<int>& aus = OpenFaceIntensityAus();
  std::vector<std::string> out;
  for (const Channel& channel : track.channels) {
    int au = channel.au;
    bool mapped =
        std::binary_search(aus.begin(), aus.end(), au) || au == 28 || (au >= 51 && au <= 58) || (au >= 61 && au <= 64);
    if (!mapped) out.push_back(channel.Name());
  }
  return out;
}

namespace {

// OpenFace writes every number fixed-point with a per-column precision (RecorderCSV.cpp; AU columns
// rewritten with 2 decimals by FaceAnalyser::PostprocessOutputFile); "-0.00" is written as 0.
std::string Fixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace

std::string ExportOpenFaceCsv(const Timeline& input, int track_index, const OpenFaceOptions& options) {
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  const Track& track = timeline.tracks[static_cast<size_t>(track_index)];
  const std::vector<int>& aus = OpenFaceIntensityAus();
  std::string out;
  for (const std::string& column : OpenFaceColumns()) out += (out.empty() ? "" : ",") + column;
  out += "\n";
  const LiveLinkAngles& a = options.angles;
  int frames = timeline.frame_count();
  for (int i = 0; i < frames; ++i) {
    double t = i / timeline.fps;
    auto v = [&](int au) { return MaxAuValue(track, au, t, timeline.blend); };
    // Camera axes as OpenFace's: x to the image's right (the subject's left), y down, z away from
    // the camera; R = Rx Ry Rz turns the face, which looks along -z when all three are 0.
    const HeadTurn head = HeadTurnAt(track, t, timeline.blend, a);
    double rx = head.pitch, ry = -head.yaw, rz = head.roll;
    // Gaze is in camera coordinates too, so the head turn carries the eyes with it.
    double gx = (v(61) - v(62)) * a.eye_yaw - ry, gy = (v(64) - v(63)) * a.eye_pitch + rx;
    double dx = std::tan(gx), dy = std::tan(gy), n = std::sqrt(dx * dx + dy * dy + 1);
    std::string gaze_vector = fmt::format("{},{},{}", Fixed(dx / n, 6), Fixed(dy / n, 6), Fixed(-1 / n, 6));
    double tz = options.head_distance_mm - (v(57) - v(58)) * options.head_forward_mm;
    out += fmt::format("{},0,{},1.00,1,{},{},{},{},0.0,0.0,{},{},{},{}", i + 1, Fixed(t, 3), gaze_vector, gaze_vector,
                       Fixed(gx, 3), Fixed(gy, 3), Fixed(tz, 1), Fixed(rx, 3), Fixed(ry, 3), Fixed(rz, 3));
    std::vector<double> values;
    for (int au : aus) {
      values.push_back(v(au));
      out += "," + Fixed(values.back() * 5, 2);
    }
    for (size_t k = 0; k < aus.size(); ++k) {
      if (aus[k] == 45) out += v(28) >= options.presence_threshold ? ",1.00" : ",0.00";
      out += values[k] >= options.presence_threshold ? ",1.00" : ",0.00";
    }
    out += "\n";
  }
  return out;
}

std::optional<Timeline> ImportOpenFaceCsv(FileId file, Diagnostics& diagnostics) {
  CsvTable table;
  bool ok = ReadCsvTable(file, diagnostics, table);
  if (table.header.cells.empty()) return std::nullopt;
  if (!RequireColumns(table, {"frame", "timestamp", "success"}, "OpenFace", diagnostics)) return std::nullopt;
  std::vector<std::pair<int, int>> intensity;  // (au, column)
  for (size_t c = 0; c < table.header.cells.size(); ++c) {
    const std::string& name = table.header.cells[c].text;
    if (name.size() >= 5 && name.compare(0, 2, "AU") == 0 && name.compare(name.size() - 2, 2, "_r") == 0) {
      std::string digits = name.substr(2, name.size() - 4);
      if (!digits.empty() && digits.size() <= 2 && std::all_of(digits.begin(), digits.end(), ::isdigit))
        intensity.push_back({std::stoi(digits), static_cast<int>(c)});
    }
  }
  if (intensity.empty()) {
    diagnostics.Emit(DiagKind::InteropFileMalformed, {file, table.header.begin, table.header.end},
                     "OpenFace header has no AUxx_r intensity columns");
    return std::nullopt;
  }
  int frame_col = table.Column("frame"), time_col = table.Column("timestamp"), success_col = table.Column("success"),
      face_col = table.Column("face_id");
  struct Frame {
    double frame, time;
    std::vector<double> values;
  };
  std::vector<Frame> frames;
  std::optional<double> face;
  double last_time = -1e300;
  for (const CsvRow& row : table.rows) {
    std::optional<double> f = NumberCell(table, row, frame_col, diagnostics);
    std::optional<double> t = NumberCell(table, row, time_col, diagnostics);
    std::optional<double> s = NumberCell(table, row, success_col, diagnostics);
    std::optional<double> id = face_col >= 0 ? NumberCell(table, row, face_col, diagnostics) : std::optional<double>(0);
    if (!f || !t || !s || !id) {
      ok = false;
      continue;
    }
    if (!face) face = *id;
    if (*id != *face) continue;
    if (*t <= last_time) {
      const CsvCell& cell = row.cells[static_cast<size_t>(time_col)];
      diagnostics.Emit(DiagKind::InteropFileMalformed, {file, cell.begin, cell.end},
                       fmt::format("timestamp {} does not increase on the previous row's", cell.text));
      ok = false;
      continue;
    }
    last_time = *t;
    if (*s == 0) continue;
    Frame frame{*f, *t, {}};
    for (auto [au, col] : intensity) {
      std::optional<double> v = NumberCell(table, row, col, diagnostics);
      if (!v) {
        ok = false;
        break;
      }
      frame.values.push_back(std::clamp(*v / 5, 0.0, 1.0));
    }
    if (frame.values.size() == intensity.size()) frames.push_back(std::move(frame));
  }
  if (!ok) return std::nullopt;
  Timeline timeline;
  timeline.source = diagnostics.sources().file(file).path();
  timeline.tracks.emplace_back();
  if (frames.empty()) {
    diagnostics.Emit(DiagKind::InteropFileMalformed, {file, table.header.begin, table.header.end},
                     "OpenFace file has no frame with success = 1");
    return std::nullopt;
  }
  timeline.fps = InferFps(frames.front().frame, frames.front().time, frames.back().frame, frames.back().time);
  // Recorders round timestamps (OpenFace to 3 decimals); snap them back onto the frame grid so the
  // keys land exactly on the sample times.
  auto snap = [&](double t) {
    double k = std::round(t * timeline.fps);
    return std::fabs(k / timeline.fps - t) <= 0.0015 ? k / timeline.fps : t;
  };
  timeline.duration = snap(frames.back().time);
  for (size_t k = 0; k < intensity.size(); ++k) {
    std::vector<Key> keys;
    for (const Frame& frame : frames) keys.push_back({snap(frame.time), frame.values[k]});
    int au = intensity[k].first;
    // An AU at 0 on every frame says nothing the absence of a channel does not; dropping it keeps
    // diff tables to the AUs that move.
    if (std::none_of(keys.begin(), keys.end(), [](const Key& key) { return key.value != 0; })) continue;
    if (HasSides(au)) {
      AddKeyedChannel(timeline.tracks[0], au, Side::Left, keys);
      AddKeyedChannel(timeline.tracks[0], au, Side::Right, keys);
    } else {
      AddKeyedChannel(timeline.tracks[0], au, Side::None, keys);
    }
  }
  FinishImportedTimeline(timeline);
  return timeline;
}

}  // namespace mien::interop
