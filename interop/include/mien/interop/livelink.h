// ARKit blendshape weights (CSV / JSON) and Live Link Face CSV, through an ArkitMapping.
#pragma once

#include <optional>
#include <string>

#include "mien/base/diagnostic.h"
#include "mien/interop/arkit_mapping.h"
#include "mien/timeline/timeline.h"

namespace mien::interop {

// Angles, in radians, that a full-intensity (1.0) head or eye AU turns to. Head: AU51/52 turn
// left/right = +/- HeadYaw, AU53/54 up/down = -/+ HeadPitch, AU55/56 tilt left/right = +/- HeadRoll.
// Eyes (both eyes alike): AU61/62 left/right = +/- EyeYaw, AU63/64 up/down = -/+ EyePitch; eye roll
// is always 0. AU57/58 (forward/back) are translations and have no Live Link column.
struct LiveLinkAngles {
  double head_yaw = 0.5236;    // 30 degrees
  double head_pitch = 0.3491;  // 20 degrees
  double head_roll = 0.3491;   // 20 degrees
  double eye_yaw = 0.5236;     // 30 degrees
  double eye_pitch = 0.4363;   // 25 degrees
};

// The value of `au` at time `t` over all its sides: the largest of the track's channels of that
// AU, clamped to [0, 1]; 0 when the track has none.
double MaxAuValue(const Track& track, int au, double t, Blend blend);

// The head's turn at time `t` in radians, as the Live Link export writes it (LiveLinkAngles):
// yaw = (AU51 - AU52) x head_yaw, pitch = (AU54 - AU53) x head_pitch, roll = (AU55 - AU56) x
// head_roll, each AU by MaxAuValue. The OpenFace and glTF rig exports turn these into their axes.
struct HeadTurn {
  double yaw = 0, pitch = 0, roll = 0;
};
HeadTurn HeadTurnAt(const Track& track, double t, Blend blend, const LiveLinkAngles& angles);

// Values per frame (row) of each per-frame export, for bounding it before it is written: the
// ARKit CSV's frame, time and 52 weights; the ARKit JSON's time and 52 weights; Live Link's
// timecode, BlendShapeCount, 52 shapes and 9 rotations.
constexpr int kArkitCsvColumns = 2 + kArkitShapeCount;
constexpr int kArkitJsonValuesPerFrame = 1 + kArkitShapeCount;
constexpr int kLiveLinkColumns = 2 + kArkitShapeCount + 9;
// Rows of a Live Link export of `timeline` at `fps`: floor(duration x fps) + 1.
long long LiveLinkFrameCount(const Timeline& timeline, int fps);

// Header "frame,time," + the 52 camelCase ARKit names (LiveLinkShapeOrder order); one row per
// timeline frame, weights with 6 decimals.
std::string ExportArkitCsv(const Timeline& timeline, int track, const ArkitMapping& mapping);
// {"format":"mien-arkit","fps":F,"names":[52 names],"frames":[{"time":T,"weights":[52]}...]}.
std::string ExportArkitJson(const Timeline& timeline, int track, const ArkitMapping& mapping);

// Reads an ARKit weights CSV (a "time" column in seconds and the 52 shapes by name, any
// spelling; ExportArkitCsv writes one) into a one-track timeline starting at the first row: AUs
// from the shapes by InvertArkitMapping, fps from the median time step. Only channels that are
// non-zero somewhere are kept.
std::optional<Timeline> ImportArkitCsv(FileId file, const ArkitMapping& mapping, Diagnostics& diagnostics);

// "HH:MM:SS:FF.fff" of 0-based frame `frame` at integer rate `fps` (frame 61 at 60 -> 00:00:01:01.000).
std::string LiveLinkTimecode(long long frame, int fps);

// Live Link Face CSV: "Timecode,BlendShapeCount," + 52 PascalCase shapes + 9 rotation columns;
// the channels resampled to `fps` (30 or 60) with EvaluateChannel, BlendShapeCount 61, timecodes
// from 00:00:00:00.000.
std::string ExportLiveLinkCsv(const Timeline& timeline, int track, const ArkitMapping& mapping, int fps,
                              const LiveLinkAngles& angles = {});

struct LiveLinkImportOptions {
  int fps = 0;  // 0: 60 unless no frame number in the file reaches 30 and the clip is >= 0.5 s long.
  LiveLinkAngles angles;
};

// Reads a Live Link Face CSV (columns by name, any shape spelling) into a one-track timeline that
// starts at the first row's timecode: AUs from the shapes by InvertArkitMapping, head and eye AUs
// from the rotations by `angles`; only channels that are non-zero somewhere are kept.
std::optional<Timeline> ImportLiveLinkCsv(FileId file, const ArkitMapping& mapping, Diagnostics& diagnostics,
                                          const LiveLinkImportOptions& options = {});

}  // namespace mien::interop
