// What `mien preview` and `mien dict show/sheet --still` share: the face and browser options, the
// page of a timeline (mien/preview), and stills through the same page in headless Chromium.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mien/base/diagnostic.h"
#include "mien/preview/bundle.h"
#include "mien/preview/page.h"
#include "mien/timeline/timeline.h"

namespace mien::cli {

// --model/--mesh (a fitted face; default the built-in one), --three, --chromium, --node, --node-modules,
// --camera and --size, registered on a subcommand.
struct PreviewOptions {
  std::string model, mesh;
  std::string three_dir;  // npm three's package folder; default: $MIEN_THREE_DIR, the installed, the build's.
  std::string chromium;   // default: $MIEN_CHROMIUM, /usr/bin/chromium.
  std::string node;       // default: node on $PATH.
  std::string
      node_modules;  // Folder holding node_modules/playwright-core; default: $MIEN_PREVIEW_NODE_MODULES, installed.
  std::string camera = "front";
  std::string size;  // WxH of a still or of each contact-sheet cell; empty: the page's default.

  void Register(CLI::App& app, bool with_face = true);
  // The folders FindThree tries, in order.
  std::vector<std::string> ThreeCandidates() const;
};

// The script side of a page: its text, and where each track's words and emblems were written.
struct PreviewScript {
  bool known = false;
  std::string file, text;
  std::vector<preview::TrackSources> sources;
};

// For a script compiled in `sources` (file 0): its text and, per track of `timeline`, the byte
// ranges of the words and emblems (parsed again; words matched to each speaker's in order).
PreviewScript ScriptSources(const SourceManager& sources, const Timeline& timeline);

// The page of `timeline` on the face of `options` (its bundle JSON into `bundle` when not null):
// false with diagnostics (E0712 three.js missing, E0713 a part cannot be inlined, E0705 too large).
// `output_name` names the output in diagnostics; the face's files are added to `sources`.
// `inspect`, when given, is called with the loaded face and fills the bundle's inspect member
// (mien/preview/inspect.h; false with diagnostics stops the page).
using InspectMaker = std::function<bool(const runtime::Face& face, std::string& inspect_json)>;
bool MakePreviewPage(const Timeline& timeline, const PreviewOptions& options, const PreviewScript& script,
                     const std::string& diagnostics_json, const std::string& wav, const std::string& title,
                     const std::string& output_name, std::string& page, std::string* bundle, SourceManager& sources,
                     Diagnostics& diagnostics, const InspectMaker& inspect = nullptr);

// One render of `page` (HTML text) at URL hash `hash` to the PNG `output` (written atomically),
// through node + tools/preview/render_still.mjs + Chromium. E0714 when node, Chromium, the script
// or playwright-core cannot be found; E0715 (with render_still's message) when it fails.
// `timeout_ms` bounds each try's load and draw (render_still.mjs --timeout); SheetTimeoutMs gives
// a contact sheet's.
bool RenderPageStill(const std::string& page, const std::string& hash, const PreviewOptions& options,
                     const std::string& output, Diagnostics& diagnostics, int timeout_ms = 60000);

// A video of the page: frame i is its still at i / fps (VideoHash plus t=), encoded by ffmpeg as
// VP9 in WebM, with `wav` (a WAV file's bytes, may be empty) as Opus.
struct VideoRequest {
  double fps = 30;
  size_t frames = 0;
  std::string wav;
  std::string ffmpeg;  // --ffmpeg; empty: $MIEN_FFMPEG, else ffmpeg on $PATH.
};

// At most this many frames in a video: ten minutes at 30 fps. SwiftShader draws and captures a
// frame of the default head in 0.3-0.45 s here, so that is one to two hours of rendering.
constexpr size_t kMaxVideoFrames = 18000;
// At most this many bytes of WebM (ffmpeg stops there, -fs, and the video is refused): ten
// minutes of 4096x4096 would pass it, ten minutes of the default 512x512 (about 20 MB) not.
constexpr size_t kMaxVideoBytes = size_t{1} << 30;

// The frames a video of `duration` seconds at `fps` has: one at each multiple of 1 / fps from 0
// to the duration, both included (SIZE_MAX when that does not fit).
size_t VideoFrameCount(double duration, double fps);

// A video's hash part without its time ("still=1&camera=front[&size=WxH]").
std::string VideoHash(const PreviewOptions& options);

// Renders `page` as `request` asks into the WebM `output` (written atomically) through node +
// tools/preview/render_video.mjs + Chromium + ffmpeg. E0714 when one of them cannot be found,
// E0715 with render_video's message when it fails, E0705 when ffmpeg stopped at kMaxVideoBytes.
bool RenderPageVideo(const std::string& page, const VideoRequest& request, const PreviewOptions& options,
                     const std::string& output, Diagnostics& diagnostics);

// A contact sheet of `cells` draws every cell in one frame: SwiftShader took about 0.6 s a cell
// (49 cells of the default head, 200x200, on the loaded 2-core machine), so 1.5 s a cell on top
// of a still's 60 s.
int SheetTimeoutMs(size_t cells);

// A still's hash part for time `t` ("still=1&t=0.600000&camera=front[&size=WxH]").
std::string StillHash(double t, const PreviewOptions& options);

// One cell of a contact sheet: the face of track `track` at time `t`, labelled.
struct SheetCell {
  double t = 0;
  std::string label;
  int track = 0;
};

// A contact sheet's hash: one cell per entry, labels URL-encoded.
std::string SheetHash(const std::vector<SheetCell>& cells, const PreviewOptions& options);

// The apex of every instance of every track on its own track's face, labelled "emblem @ 0.60 s"
// ("SPEAKER: emblem @ 0.60 s" with two tracks or more), in time order.
std::vector<SheetCell> ApexCells(const Timeline& timeline);

}  // namespace mien::cli
