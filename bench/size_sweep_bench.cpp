// Size sweep (issue 17): every reader and pass a user can feed a file to, at 64, 128, 256, 512
// KiB and 1 MiB of generated input, timed per size, with the growth exponent (the least-squares
// slope of log time over log size) printed per reader. The program exits 1 when a slope is above
// 1.3, so a super-linear regression shows up when someone runs it, and marks a 1 MiB run over the
// 2 s target. Run: build/bench/size_sweep_bench [--sizes=KIB,...] [--keep=DIR] [FILTER]
// (docs/performance.md, "Size sweep"): --sizes=1024 runs only the 1 MiB inputs (no slope with
// fewer than two sizes), --keep copies each case's inputs at its largest size to DIR/<case> for a
// profiler.
//
// The commands run as `mien` processes, as a user runs them, and are timed by their CPU time
// (user + system, from wait4), which a loaded machine disturbs less than the wall clock. Each
// case is also run once on a minimal input of its kind; that time (process start, stdlib load)
// is subtracted before the slope is taken, so a constant cost does not hide a quadratic one.
// The language server's didOpen runs in this process (mien::lsp::Server), timed the same way.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/lsp/server.h"

#include "bench_scene.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr size_t kKiB = 1024;
std::vector<size_t> kSizes = {64 * kKiB, 128 * kKiB, 256 * kKiB, 512 * kKiB, 1024 * kKiB};
constexpr double kMaxSlope = 1.3;
constexpr double kTargetSeconds = 2.0;
constexpr double kNoiseSeconds = 0.1;

const std::string kMien = MIEN_BENCH_BINARY;
const std::string kStdlib = MIEN_BENCH_STDLIB_DIR;

void Spit(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One run of a process: its exit status, CPU seconds and peak resident set.
struct Run {
  int exit_code = -1;
  double cpu_seconds = 0;
  long max_rss_kb = 0;
  std::string err;  // Its standard error, for a failure.
};

// Runs `mien ARGS...` in `dir`, standard output to /dev/null, standard error kept.
Run RunMien(const fs::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> storage = {kMien};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path err_path = dir / "stderr.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string cwd = fs::current_path().string();
  fs::current_path(dir);
  pid_t pid;
  Run run;
  int spawned = posix_spawn(&pid, kMien.c_str(), &actions, nullptr, argv.data(), environ);
  fs::current_path(cwd);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    run.err = "cannot start " + kMien;
    return run;
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.cpu_seconds =
      usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 + usage.ru_stime.tv_sec + usage.ru_stime.tv_usec * 1e-6;
  run.max_rss_kb = usage.ru_maxrss;
  run.err = Slurp(err_path);
  return run;
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

// ---- generated inputs

// Plain dialogue words, so that a timing file's words match the script's one for one.
const char* const kWords[] = {"hello", "there", "my",    "old",   "friend", "the",  "train", "was",
                              "late",  "again", "today", "shall", "we",     "walk", "home",  "now"};
constexpr size_t kWordCount = sizeof kWords / sizeof kWords[0];

// A script of `words` words in lines of eight, all spoken by ANNA.
std::string WordScript(size_t words) {
  std::string text = "@fps 30\n";
  for (size_t i = 0; i < words; ++i) {
    text += i % 8 == 0 ? "ANNA: " : " ";
    text += kWords[i % kWordCount];
    if (i % 8 == 7) text += ".\n";
  }
  return text + ".\n";
}

// A TextGrid of one words tier; `words` words of 0.3 s each.
std::string TextGrid(size_t words) {
  std::string items;
  for (size_t i = 0; i < words; ++i)
    items += fmt::format(
        "        intervals [{}]:\n            xmin = {:.2f}\n            xmax = {:.2f}\n"
        "            text = \"{}\"\n",
        i + 1, 0.3 * i, 0.3 * (i + 1), kWords[i % kWordCount]);
  return fmt::format(
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = {:.2f}\ntiers? <exists>\nsize = 1\n"
      "item []:\n    item [1]:\n        class = \"IntervalTier\"\n        name = \"words\"\n        xmin = 0\n"
      "        xmax = {:.2f}\n        intervals: size = {}\n{}",
      0.3 * words, 0.3 * words, words, items);
}

// Gentle's JSON for the same words (transcript, offsets, cases).
std::string Gentle(size_t words) {
  json out;
  std::string transcript;
  json list = json::array();
  for (size_t i = 0; i < words; ++i) {
    if (!transcript.empty()) transcript += ' ';
    size_t start = transcript.size();
    transcript += kWords[i % kWordCount];
    list.push_back({{"alignedWord", kWords[i % kWordCount]},
                    {"case", "success"},
                    {"start", 0.3 * i},
                    {"end", 0.3 * i + 0.25},
                    {"startOffset", start},
                    {"endOffset", transcript.size()},
                    {"phones", json::array()},
                    {"word", kWords[i % kWordCount]}});
  }
  out["transcript"] = transcript;
  out["words"] = list;
  return out.dump(1);
}

// A JSON word list of the same words.
std::string JsonWords(size_t words) {
  json list = json::array();
  for (size_t i = 0; i < words; ++i)
    list.push_back({{"word", kWords[i % kWordCount]}, {"start", 0.3 * i}, {"end", 0.3 * i + 0.25}});
  return json{{"words", list}}.dump(1);
}

// A Greta FaceLibrary of `count` distinct expressions.
std::string Greta(size_t count) {
  std::string text = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<FaceLibrary>\n  <expressions>\n";
  for (size_t i = 0; i < count; ++i)
    text += fmt::format(
        "    <expression name=\"expr{}\">\n      <action name=\"AU6\" intensity=\"0.6\" side=\"BOTH\"/>\n"
        "      <action name=\"AU12\" intensity=\"0.{}\"/>\n    </expression>\n",
        i, 1 + i % 9);
  return text + "  </expressions>\n</FaceLibrary>\n";
}

// A 'n' by 'n' grid mesh whose middle bulges by `bump` (a neutral face and an AU target for fit).
std::string Grid(int n, double bump) {
  std::string text;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      double dx = (x - n / 2.0) / (n / 4.0), dy = (y - n / 2.0) / (n / 4.0);
      text += fmt::format("v {} {} {:.6f}\n", x, y, bump * std::exp(-(dx * dx + dy * dy)));
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      int a = y * n + x + 1;
      text += fmt::format("f {} {} {}\nf {} {} {}\n", a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  return text;
}

// ---- the cases

// One reader or pass: Make writes the input of about `bytes` bytes into `dir` and returns the
// command's arguments; the input's real size is taken from `input` afterwards.
struct Case {
  std::string name;
  std::string input;  // The file whose size is the x axis.
  std::function<std::vector<std::string>(const fs::path& dir, size_t bytes)> make;
  int expect_exit = 0;
};

// Grows `n` until `text(n)` has at least `bytes` bytes (doubling, then bisecting).
size_t CountFor(size_t bytes, const std::function<size_t(size_t)>& size_of) {
  size_t hi = 1;
  while (size_of(hi) < bytes) hi *= 2;
  size_t lo = hi / 2;
  while (lo + 1 < hi) {
    size_t mid = (lo + hi) / 2;
    (size_of(mid) < bytes ? lo : hi) = mid;
  }
  return hi;
}

std::vector<std::string> Compile(const std::string& script, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"compile", script, "-o", "out.json", "--no-wav", "--stdlib", kStdlib};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// A timeline JSON of about `bytes`: the benchmark scene compiled, its length chosen so that
// the output (samples included) reaches the size.
void MakeTimeline(const fs::path& dir, size_t bytes, const std::string& name) {
  auto size_of = [&](size_t lines) {
    Spit(dir / "tl.mien", mien::bench::Scene(lines * 80));
    RunMien(dir, {"compile", "tl.mien", "-o", name, "--no-wav", "--speech", "text", "--stdlib", kStdlib});
    return static_cast<size_t>(fs::file_size(dir / name));
  };
  size_t lines = CountFor(bytes, size_of);
  size_of(lines);
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  // At 1 fps: 1 MiB of the scene is 14 hours of speech, which at 30 fps is 1.6 M frames x 81
  // channels, past the timeline's bound of 2^26 samples (E0705; the refusal is itself quick).
  cases.push_back({"compile (text speech)", "in.mien", [](const fs::path& dir, size_t bytes) {
                     Spit(dir / "in.mien", mien::bench::Scene(bytes));
                     return Compile("in.mien", {"--speech", "text", "--fps", "1"});
                   }});
  // No espeak-ng case: it speaks at most 10,000 words in one take (E0405, about 60 KiB of the
  // scene), so its time is bounded by that limit rather than by the input's size.
  cases.push_back({"compile --format csv", "in.mien", [](const fs::path& dir, size_t bytes) {
                     Spit(dir / "in.mien", mien::bench::Scene(bytes));
                     return Compile("in.mien", {"--speech", "text", "--fps", "1", "--format", "csv"});
                   }});
  cases.push_back({"lint", "in.mien", [](const fs::path& dir, size_t bytes) {
                     Spit(dir / "in.mien", mien::bench::Scene(bytes));
                     return std::vector<std::string>{"lint", "in.mien", "--speech", "text", "--stdlib", kStdlib};
                   }});
  auto timing = [&cases](const std::string& name, const std::string& file,
                         const std::function<std::string(size_t)>& format) {
    cases.push_back({"compile --timing " + name, file, [file, format](const fs::path& dir, size_t bytes) {
                       size_t words = CountFor(bytes, [&](size_t n) { return format(n).size(); });
                       Spit(dir / file, format(words));
                       Spit(dir / "words.mien", WordScript(words));
                       return Compile("words.mien", {"--timing", file});
                     }});
  };
  timing("TextGrid", "words.TextGrid", TextGrid);
  timing("Gentle JSON", "gentle.json", Gentle);
  timing("JSON word list", "words.json", JsonWords);
  cases.push_back({"dict check (dictionary JSON)", "dict.json", [](const fs::path& dir, size_t bytes) {
                     // The stdlib's own export, its expressions repeated under new names.
                     RunMien(dir, {"dict", "export", "-o", "stdlib.json", "--stdlib", kStdlib});
                     json base = json::parse(Slurp(dir / "stdlib.json"));
                     json seed = base["expressions"];
                     base["expressions"] = json::array();
                     base["modules"] = json::array({"stdlib.facs", "sweep"});
                     for (size_t i = 0; base.dump(1).size() < bytes; ++i) {
                       json e = seed[i % seed.size()];
                       e["name"] = fmt::format("e{}", i);
                       e["module"] = "sweep";
                       e["emblems"] = json::array({fmt::format("em{}", i)});
                       e["aliases"] = json::array();
                       e["follows"] = json::array();
                       e["opposes"] = json::array();
                       base["expressions"].push_back(e);
                     }
                     Spit(dir / "dict.json", base.dump(1));
                     return std::vector<std::string>{"dict", "check", "dict.json", "--stdlib", kStdlib};
                   }});
  cases.push_back({"import-greta", "greta.xml", [](const fs::path& dir, size_t bytes) {
                     size_t n = CountFor(bytes, [](size_t k) { return Greta(k).size(); });
                     Spit(dir / "greta.xml", Greta(n));
                     return std::vector<std::string>{"import-greta", "greta.xml", "-o",
                                                     "greta.mien",   "--stdlib",  kStdlib};
                   }});
  cases.push_back({"export openface (timeline JSON)", "tl.json", [](const fs::path& dir, size_t bytes) {
                     MakeTimeline(dir, bytes, "tl.json");
                     return std::vector<std::string>{"export", "tl.json", "--format", "openface",
                                                     "-o",     "of.csv",  "--stdlib", kStdlib};
                   }});
  cases.push_back({"export bml (timeline JSON)", "tl.json", [](const fs::path& dir, size_t bytes) {
                     MakeTimeline(dir, bytes, "tl.json");
                     return std::vector<std::string>{"export", "tl.json", "--format", "bml",
                                                     "-o",     "out.bml", "--stdlib", kStdlib};
                   }});
  cases.push_back({"diff (two timelines)", "tl.json", [](const fs::path& dir, size_t bytes) {
                     MakeTimeline(dir, bytes, "tl.json");
                     return std::vector<std::string>{"diff", "tl.json", "tl.json", "--csv", "diff.csv"};
                   }});
  cases.push_back({"fit (two OBJ meshes)", "neutral.obj", [](const fs::path& dir, size_t bytes) {
                     int n = static_cast<int>(CountFor(bytes, [](size_t k) { return Grid(int(k), 0).size(); }));
                     Spit(dir / "neutral.obj", Grid(n, 0.0));
                     Spit(dir / "au12.obj", Grid(n, 0.2));
                     return std::vector<std::string>{"fit",         "--neutral", "neutral.obj", "--target",
                                                     "12=au12.obj", "--points",  "top50",       "--refine",
                                                     "none",        "-o",        "m.json"};
                   }});
  return cases;
}

// The language server's didOpen of a script of `bytes`: initialize, open, diagnostics published.
double LspDidOpenSeconds(size_t bytes) {
  auto frame = [](const json& j) {
    std::string body = j.dump();
    return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  };
  mien::lsp::ServerOptions options;
  options.search.stdlib_dir = kStdlib;
  options.explain_links = false;
  mien::lsp::Server server(options);
  server.Feed(frame({{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}, {"params", json::object()}}) +
              frame({{"jsonrpc", "2.0"}, {"method", "initialized"}, {"params", json::object()}}));
  server.Process();
  std::string open = frame({{"jsonrpc", "2.0"},
                            {"method", "textDocument/didOpen"},
                            {"params",
                             {{"textDocument",
                               {{"uri", "file:///tmp/mien_size_sweep/scene.mien"},
                                {"version", 1},
                                {"text", bytes ? mien::bench::Scene(bytes) : std::string("ANNA: Hello.\n")}}}}}});
  double start = ProcessCpuSeconds();
  server.Feed(open);
  std::string out = server.Process();
  double seconds = ProcessCpuSeconds() - start;
  if (out.find("publishDiagnostics") == std::string::npos) return -1;
  return seconds;
}

// Least-squares slope of log(y) over log(x).
double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  double n = static_cast<double>(x.size()), sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Row {
  std::string name;
  double baseline = 0;
  std::vector<double> bytes, seconds;
  long max_rss_kb = 0;
  std::string problem;  // Empty when every run succeeded.
};

// Each size is run twice and the smaller CPU time kept (the machine is shared).
constexpr int kRepeats = 2;

void Report(Row& row, bool& failed) {
  if (!row.problem.empty()) {
    fmt::print("{:<34} FAILED: {}\n", row.name, row.problem);
    failed = true;
    return;
  }
  std::vector<double> net;
  for (double s : row.seconds) net.push_back(std::max(s - row.baseline, 1e-3));
  // One size (--sizes) has no slope.
  const bool sloped = row.bytes.size() >= 2;
  double slope = sloped ? Slope(row.bytes, net) : 0;
  std::string line = fmt::format("{:<34} {:6.3f}", row.name, row.baseline);
  for (double s : row.seconds) line += fmt::format(" {:7.3f}", s);
  line += sloped ? fmt::format("  {:5.2f}", slope) : std::string("      -");
  line += fmt::format(" {:6.0f}", row.max_rss_kb / 1024.0);
  // Net times of a few milliseconds are scheduler noise, and their slope with them: a case whose
  // 1 MiB run is within kNoiseSeconds of its baseline is linear enough for any user.
  if (!sloped) {
  } else if (net.back() < kNoiseSeconds) {
    line += "  (noise: under 0.1 s net)";
  } else if (slope > kMaxSlope) {
    line += "  SUPER-LINEAR";
    failed = true;
  }
  if (row.seconds.back() > kTargetSeconds) line += "  over 2 s at 1 MiB";
  fmt::print("{}\n", line);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string filter;
  fs::path keep;  // --keep=DIR: each case's largest inputs are copied to DIR/<case>.
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--sizes=", 0) == 0) {
      kSizes.clear();
      std::stringstream list(arg.substr(8));
      for (std::string kib; std::getline(list, kib, ',');) kSizes.push_back(std::stoul(kib) * kKiB);
    } else if (arg.rfind("--keep=", 0) == 0) {
      keep = fs::absolute(arg.substr(7));
    } else {
      filter = arg;
    }
  }
  if (kSizes.empty()) {
    fmt::print(stderr, "--sizes needs at least one size in KiB\n");
    return 2;
  }
  const fs::path root = fs::temp_directory_path() / fmt::format("mien-size-sweep-{}", getpid());
  fs::create_directories(root);
  fmt::print("CPU seconds per run (the smaller of {}), minus the baseline (a minimal input) for the slope\n", kRepeats);
  std::string header = fmt::format("{:<34} {:>6}", "reader or pass", "base");
  for (size_t size : kSizes)
    header += fmt::format(" {:>7}", size % (1024 * kKiB) == 0 ? fmt::format("{}M", size / (1024 * kKiB))
                                                              : fmt::format("{}K", size / kKiB));
  fmt::print("{}  {:>5} {:>6}\n", header, "slope", "MB rss");
  bool failed = false;
  for (const Case& c : Cases()) {
    if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
    Row row;
    row.name = c.name;
    const fs::path dir = root / "case";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // The baseline: the same command on the smallest input its generator makes.
    std::vector<std::string> args = c.make(dir, 1);
    Run base = RunMien(dir, args);
    if (base.exit_code != c.expect_exit)
      row.problem = fmt::format("exit {} on the baseline: {}", base.exit_code, base.err);
    row.baseline = base.cpu_seconds;
    for (size_t size : kSizes) {
      if (!row.problem.empty()) break;
      args = c.make(dir, size);
      double best = 1e300;
      for (int r = 0; r < kRepeats; ++r) {
        Run run = RunMien(dir, args);
        if (run.exit_code != c.expect_exit) {
          row.problem = fmt::format("exit {} at {} KiB: {}", run.exit_code, size / kKiB, run.err.substr(0, 400));
          break;
        }
        best = std::min(best, run.cpu_seconds);
        row.max_rss_kb = std::max(row.max_rss_kb, run.max_rss_kb);
      }
      row.bytes.push_back(static_cast<double>(fs::file_size(dir / c.input)));
      row.seconds.push_back(best);
    }
    if (!keep.empty()) {
      std::string slug;
      for (char ch : c.name) slug += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      fs::create_directories(keep / slug);
      fs::copy(dir, keep / slug, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
      std::string command = kMien;
      for (const std::string& a : args) command += " " + a;
      Spit(keep / slug / "command.sh", "cd \"$(dirname \"$0\")\" && exec " + command + "\n");
    }
    Report(row, failed);
  }
  if (filter.empty() || std::string("lsp didOpen").find(filter) != std::string::npos) {
    Row row;
    row.name = "lsp didOpen (in process)";
    row.baseline = LspDidOpenSeconds(0);
    for (size_t size : kSizes) {
      double best = 1e300;
      for (int r = 0; r < kRepeats; ++r) best = std::min(best, LspDidOpenSeconds(size));
      if (best < 0) row.problem = "no diagnostics published";
      row.bytes.push_back(static_cast<double>(mien::bench::Scene(size).size()));
      row.seconds.push_back(best);
    }
    rusage self{};
    getrusage(RUSAGE_SELF, &self);
    row.max_rss_kb = self.ru_maxrss;
    Report(row, failed);
  }
  fs::remove_all(root);
  if (failed) fmt::print("a slope is above {} or a run failed\n", kMaxSlope);
  return failed ? 1 : 0;
}
