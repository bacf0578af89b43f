#include "preview_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "mien/base/file_io.h"
#include "mien/runtime/animate.h"
#include "mien/syntax/parse.h"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;

// The folder of the running binary, for the files installed beside it (share/mien/...).
std::string ExeDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "" : exe.parent_path().string();
}

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

bool IsExecutable(const std::string& path) { return !path.empty() && access(path.c_str(), X_OK) == 0; }

// `name` looked up on $PATH as a shell would, or "" when not found.
std::string OnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return IsExecutable(name) ? name : "";
  std::string path = Env("PATH");
  size_t begin = 0;
  while (begin <= path.size()) {
    size_t end = path.find(':', begin);
    std::string dir = path.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (IsExecutable(candidate) && !fs::is_directory(candidate)) return candidate;
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return "";
}

std::string FirstExisting(const std::vector<std::string>& candidates) {
  std::error_code ec;
  for (const std::string& c : candidates)
    if (!c.empty() && fs::exists(c, ec)) return c;
  return "";
}

// A fresh private folder for one render's page and image, removed when it goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    std::string base = Env("TMPDIR").empty() ? "/tmp" : Env("TMPDIR");
    std::string pattern = base + "/mien-preview-XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (mkdtemp(name.data())) path_ = name.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Runs argv with `env_set` added to the environment, standard output and error into `log`;
// the exit status, or -1 when it could not be started.
int Run(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env_set,
        const std::string& log) {
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    for (const auto& [name, value] : env_set) setenv(name.c_str(), value.c_str(), 1);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The view part of every render's hash: "camera=front" and, when given, "&size=WxH".
std::string ViewParams(const PreviewOptions& options) {
  return "camera=" + options.camera + (options.size.empty() ? "" : "&size=" + options.size);
}

std::string UrlEncode(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') out += char(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

}  // namespace

void PreviewOptions::Register(CLI::App& app, bool with_face) {
  if (with_face) {
    app.add_option("--model", model, "AU model (JSON from mien fit) of the face to show; with --mesh");
    app.add_option("--mesh", mesh, "Mesh (OBJ) of that model; default: the built-in face");
  }
  app.add_option("--three", three_dir,
                 "Folder of npm three (node_modules/three) to inline; default: $MIEN_THREE_DIR, the installed copy");
  app.add_option("--chromium", chromium, "Chromium for stills (default: $MIEN_CHROMIUM, /usr/bin/chromium)");
  app.add_option("--node", node, "Node.js for stills (default: node on $PATH)");
  app.add_option(
      "--node-modules", node_modules,
      "Folder holding node_modules/playwright-core (default: $MIEN_PREVIEW_NODE_MODULES, the installed one)");
  app.add_option("--camera", camera, "Camera of stills")
      ->check(CLI::IsMember({"front", "three-quarter", "profile", "eyes", "mouth"}))
      ->capture_default_str();
  app.add_option("--size", size, "WxH pixels of a still, or of each contact-sheet cell")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            int w = 0, h = 0;
            char x = 0, rest = 0;
            if (std::sscanf(value.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 16 || h < 16 ||
                w > 4096 || h > 4096)
              return "expected WxH with each between 16 and 4096";
            return "";
          },
          "WxH"));
}

std::vector<std::string> PreviewOptions::ThreeCandidates() const {
  std::string exe = ExeDir();
  return {
      three_dir.empty() ? Env("MIEN_THREE_DIR") : three_dir,
      three_dir.empty() && !exe.empty() ? exe + "/../share/mien/three" : "",
#ifdef MIEN_PREVIEW_BUILD_NODE_DIR
      three_dir.empty() ? std::string(MIEN_PREVIEW_BUILD_NODE_DIR) + "/node_modules/three" : "",
#endif
  };
}

PreviewScript ScriptSources(const SourceManager& sources, const Timeline& timeline) {
  PreviewScript script;
  if (sources.size() == 0) return script;
  const SourceFile& file = sources.file(0);
  script.known = true;
  script.file = file.path();
  script.text = file.text();
  Diagnostics scratch(sources);
  Script parsed = Parse(0, scratch);
  if (parsed.parse_failed) return script;
  // Each speaker's words in reading order: a track's words are its speaker's Word tokens.
  std::map<std::string, std::vector<const SpeechToken*>> words_of;
  int word = 0;
  for (const SpeechToken& token : parsed.speech) {
    if (token.kind != SpeechToken::Kind::Word) continue;
    int turn = size_t(word) < parsed.word_turn.size() ? parsed.word_turn[size_t(word)] : -1;
    int speaker = turn >= 0 && size_t(turn) < parsed.turn_speaker.size() ? parsed.turn_speaker[size_t(turn)] : -1;
    if (speaker >= 0 && size_t(speaker) < parsed.speakers.size())
      words_of[parsed.speakers[size_t(speaker)]].push_back(&token);
    ++word;
  }
  std::map<std::pair<int, int>, SourceRange> emblem_at;
  for (const EmblemUse& use : parsed.emblems) {
    LineColumn at = file.Locate(use.range.begin);
    emblem_at[{at.line, at.column}] = use.range;
  }
  for (const Track& track : timeline.tracks) {
    preview::TrackSources ts;
    const std::vector<const SpeechToken*>& mine = words_of[track.speaker];
    for (size_t w = 0; w < track.words.size(); ++w) {
      if (w < mine.size() && mine[w]->text == track.words[w].text)
        ts.words.push_back(preview::ByteRange{mine[w]->range.begin, mine[w]->range.end});
      else ts.words.push_back(std::nullopt);
    }
    for (const InstanceRecord& record : track.instances) {
      auto it = emblem_at.find({record.line, record.column});
      if (it == emblem_at.end()) ts.emblems.push_back(std::nullopt);
      else ts.emblems.push_back(preview::ByteRange{it->second.begin, it->second.end});
    }
    script.sources.push_back(std::move(ts));
  }
  return script;
}

bool MakePreviewPage(const Timeline& timeline, const PreviewOptions& options, const PreviewScript& script,
                     const std::string& diagnostics_json, const std::string& wav, const std::string& title,
                     const std::string& output_name, std::string& page, std::string* bundle_out, SourceManager& sources,
                     Diagnostics& diagnostics, const InspectMaker& inspect) {
  // three.js first: without it there is no page, and finding it is cheap.
  preview::ThreeFiles three;
  std::string error;
  if (!preview::FindThree(options.ThreeCandidates(), three, error)) {
    diagnostics.EmitForPath(DiagKind::PreviewThreeMissing,
                            options.three_dir.empty() ? "mien preview" : options.three_dir,
                            error + " (build the target mien_preview_three, or give --three or $MIEN_THREE_DIR)");
    return false;
  }
  std::optional<runtime::Face> face = runtime::LoadFace(options.model, options.mesh, sources, diagnostics);
  if (!face) return false;
  preview::BundleInput input;
  input.timeline = &timeline;
  input.face = &*face;
  if (options.model.empty() && !preview::DefaultHeadParts(face->mesh, input.part_roles, input.triangle_parts, error)) {
    diagnostics.EmitForPath(DiagKind::ModelMalformed, face->name, error);
    return false;
  }
  input.title = title;
  input.has_script = script.known;
  input.script_file = script.file;
  input.script_text = script.text;
  input.sources = script.sources;
  input.diagnostics_json = diagnostics_json;
  input.wav = wav;
  if (inspect && !inspect(*face, input.inspect_json)) return false;
  std::string bundle;
  preview::BundleSummary summary;
  if (!preview::MakeBundle(input, output_name, bundle, summary, diagnostics)) return false;
  if (!preview::BuildPage(bundle, three, page, error)) {
    diagnostics.EmitForPath(DiagKind::PreviewPartInvalid, three.dir, error);
    return false;
  }
  if (bundle_out) *bundle_out = std::move(bundle);
  return true;
}

std::string StillHash(double t, const PreviewOptions& options) {
  return fmt::format("still=1&t={:.6f}&{}", t, ViewParams(options));
}

std::string SheetHash(const std::vector<SheetCell>& cells, const PreviewOptions& options) {
  std::string times, labels, tracks;
  for (const SheetCell& cell : cells) {
    times += (times.empty() ? "" : ",") + fmt::format("{:.6f}", cell.t);
    labels += (labels.empty() ? "" : ",") + UrlEncode(cell.label);
    tracks += (tracks.empty() ? "" : ",") + std::to_string(cell.track);
  }
  return fmt::format("sheet={}&labels={}&tracks={}&{}", times, labels, tracks, ViewParams(options));
}

std::vector<SheetCell> ApexCells(const Timeline& timeline) {
  std::vector<SheetCell> cells;
  for (size_t t = 0; t < timeline.tracks.size(); ++t) {
    const Track& track = timeline.tracks[t];
    for (const InstanceRecord& record : track.instances) {
      std::string name = record.emblem.empty() ? record.expression : record.emblem;
      if (timeline.tracks.size() > 1 && !track.speaker.empty()) name = track.speaker + ": " + name;
      const double apex = std::clamp(record.attack_peak, 0.0, timeline.duration);
      cells.push_back({apex, fmt::format("{} @ {:.2f} s", name, apex), static_cast<int>(t)});
    }
  }
  std::stable_sort(cells.begin(), cells.end(), [](const SheetCell& a, const SheetCell& b) { return a.t < b.t; });
  return cells;
}

int SheetTimeoutMs(size_t cells) { return 60000 + 1500 * static_cast<int>(std::min<size_t>(cells, 10000)); }

namespace {

// What a render runs: node, the system Chromium, the folder of render_still.mjs and
// render_video.mjs, and the folder holding node_modules/playwright-core.
struct RenderTools {
  std::string node, chromium, scripts, node_modules;
};

// Finds the render tools of `options`; false with E0714 ("cannot render `what`: ...") naming the
// first one missing and what installs it.
bool FindRenderTools(const PreviewOptions& options, const char* what, RenderTools& tools, Diagnostics& diagnostics) {
  tools.node = options.node.empty() ? OnPath("node") : OnPath(options.node);
  tools.chromium = !options.chromium.empty()       ? options.chromium
                   : !Env("MIEN_CHROMIUM").empty() ? Env("MIEN_CHROMIUM")
                                                   : "/usr/bin/chromium";
  std::string exe = ExeDir();
  std::string script = FirstExisting({exe.empty() ? "" : exe + "/../share/mien/preview/render_still.mjs",
#ifdef MIEN_PREVIEW_SOURCE_TOOLS
                                      std::string(MIEN_PREVIEW_SOURCE_TOOLS) + "/render_still.mjs",
#endif
                                      ""});
  tools.scripts = script.empty() ? "" : fs::path(script).parent_path().string();
  tools.node_modules = FirstExisting({options.node_modules, Env("MIEN_PREVIEW_NODE_MODULES"),
                                      exe.empty() ? "" : exe + "/../share/mien/preview",
#ifdef MIEN_PREVIEW_BUILD_NODE_DIR
                                      MIEN_PREVIEW_BUILD_NODE_DIR,
#endif
                                      ""});
  std::error_code ec;
  std::string missing;
  if (tools.node.empty())
    missing = options.node.empty() ? "node is not on $PATH (Debian package nodejs)"
                                   : fmt::format("--node {} is not an executable", options.node);
  else if (!IsExecutable(tools.chromium))
    missing = fmt::format("{} is not an executable Chromium (Debian package chromium)", tools.chromium);
  else if (script.empty())
    missing = "tools/preview/render_still.mjs is neither installed beside mien nor in this build's source tree";
  else if (tools.node_modules.empty() ||
           !fs::exists(fs::path(tools.node_modules) / "node_modules" / "playwright-core", ec))
    missing =
        "npm playwright-core is not installed (build the target mien_preview_three, or set "
        "$MIEN_PREVIEW_NODE_MODULES to a folder holding node_modules/playwright-core)";
  if (!missing.empty()) {
    diagnostics.EmitForPath(DiagKind::PreviewBrowserMissing, "mien preview",
                            fmt::format("cannot render {}: {}", what, missing));
    return false;
  }
  return true;
}

// ffmpeg for a video: `option` (--ffmpeg), else $MIEN_FFMPEG, else ffmpeg on $PATH; "" with E0714.
std::string FindFfmpeg(const std::string& option, Diagnostics& diagnostics) {
  const std::string wanted = !option.empty() ? option : !Env("MIEN_FFMPEG").empty() ? Env("MIEN_FFMPEG") : "ffmpeg";
  std::string found = OnPath(wanted);
  if (found.empty())
    diagnostics.EmitForPath(DiagKind::PreviewBrowserMissing, "mien preview",
                            "cannot render the video: " +
                                (wanted == "ffmpeg" ? std::string("ffmpeg is not on $PATH (Debian package ffmpeg)")
                                                    : fmt::format("{} is not an executable ffmpeg", wanted)));
  return found;
}

// render_video.mjs's exit status when the video would pass its --max-bytes.
constexpr int kRenderTooLarge = 3;

// Writes `files` (name, contents) into a fresh scratch folder, false with E0701 when it cannot.
bool FillScratch(const ScratchDir& scratch, const std::vector<std::pair<std::string, const std::string*>>& files,
                 const std::string& output, Diagnostics& diagnostics) {
  if (scratch.path().empty()) {
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, output, "cannot create a scratch folder for the page");
    return false;
  }
  std::string error;
  for (const auto& [name, contents] : files) {
    if (!WriteFileAtomically(scratch.path() + "/" + name, *contents, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, scratch.path() + "/" + name, error);
      return false;
    }
  }
  return true;
}

// Runs one render script (render_still.mjs or render_video.mjs with `args` after the page) on
// `page` in `scratch` (which FillScratch filled), then moves the file it wrote (`product` in that
// folder, at most `max_bytes`) to `output` atomically. False with E0715 and the script's message.
bool RunRender(const RenderTools& tools, const std::string& script_name, const ScratchDir& scratch,
               const std::string& page, const std::vector<std::string>& args, const std::string& product,
               size_t max_bytes, const std::string& output, Diagnostics& diagnostics) {
  if (!FillScratch(scratch, {{"page.html", &page}}, output, diagnostics)) return false;
  const std::string page_path = scratch.path() + "/page.html", made = scratch.path() + "/" + product,
                    log = scratch.path() + "/render.log";
  std::vector<std::string> argv = {tools.node, tools.scripts + "/" + script_name, page_path, "-o", made};
  argv.insert(argv.end(), args.begin(), args.end());
  int status = Run(argv, {{"MIEN_PREVIEW_NODE_MODULES", tools.node_modules}}, log);
  std::string bytes;
  ReadError read = status == 0 ? ReadFileLimited(made, bytes, max_bytes) : ReadError::None;
  // render_video.mjs exits 3 when ffmpeg stopped at the byte limit.
  if (status == kRenderTooLarge || (status == 0 && read == ReadError::TooLarge)) {
    diagnostics.EmitForPath(DiagKind::OutputTooLarge, output,
                            fmt::format("the render is larger than the limit of {} bytes (docs/limits.md)", max_bytes));
    return false;
  }
  if (status != 0 || read != ReadError::None || bytes.size() < 8) {
    std::string text;
    ReadFileLimited(log, text, 1 << 20);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    // The renderer repeats the page's URL, whose hash lists every cell of a sheet, per try.
    if (text.size() > 4000) text = text.substr(0, 2000) + " [...] " + text.substr(text.size() - 1500);
    diagnostics.EmitForPath(DiagKind::PreviewRenderFailed, output,
                            fmt::format("{} exited with {}{}{}", script_name, status, text.empty() ? "" : ": ", text));
    return false;
  }
  std::string error;
  if (!WriteFileAtomically(output, bytes, error)) {
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, output, error);
    return false;
  }
  return true;
}

}  // namespace

bool RenderPageStill(const std::string& page, const std::string& hash, const PreviewOptions& options,
                     const std::string& output, Diagnostics& diagnostics, int timeout_ms) {
  RenderTools tools;
  if (!FindRenderTools(options, "stills", tools, diagnostics)) return false;
  ScratchDir scratch;
  return RunRender(tools, "render_still.mjs", scratch, page,
                   {"--hash", hash, "--chromium", tools.chromium, "--timeout", std::to_string(timeout_ms)}, "still.png",
                   size_t{256} << 20, output, diagnostics);
}

std::string VideoHash(const PreviewOptions& options) { return "still=1&" + ViewParams(options); }

size_t VideoFrameCount(double duration, double fps) {
  const double frames = std::floor(duration * fps + 1e-9) + 1;
  return frames >= 0 && frames < 1e15 ? size_t(frames) : size_t(-1);
}

bool RenderPageVideo(const std::string& page, const VideoRequest& request, const PreviewOptions& options,
                     const std::string& output, Diagnostics& diagnostics) {
  RenderTools tools;
  if (!FindRenderTools(options, "the video", tools, diagnostics)) return false;
  const std::string ffmpeg = FindFfmpeg(request.ffmpeg, diagnostics);
  if (ffmpeg.empty()) return false;
  std::vector<std::string> args = {"--fps",       fmt::format("{}", request.fps),
                                   "--frames",    std::to_string(request.frames),
                                   "--hash",      VideoHash(options),
                                   "--ffmpeg",    ffmpeg,
                                   "--max-bytes", std::to_string(kMaxVideoBytes),
                                   "--chromium",  tools.chromium,
                                   "--timeout",   "60000"};
  // The speech goes into the scratch folder beside the page, for ffmpeg to mux.
  ScratchDir scratch;
  if (!request.wav.empty()) {
    if (!FillScratch(scratch, {{"speech.wav", &request.wav}}, output, diagnostics)) return false;
    args.insert(args.end(), {"--wav", scratch.path() + "/speech.wav"});
  }
  return RunRender(tools, "render_video.mjs", scratch, page, args, "video.webm", kMaxVideoBytes, output, diagnostics);
}

}  // namespace mien::cli
