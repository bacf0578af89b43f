// Every output of every command goes through the one atomic writer (base/src/file_io.cpp), and
// no output may replace an input, another output of the same run, a device, a FIFO, or a file
// of another user: each class is checked here for every output option through the `mien`
// binary (docs/robustness.md, "Outputs"). Tests run as root in CI; the cases that need another
// owner use `nobody` (uid 65534) by chown.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "support/files.h"

namespace fs = std::filesystem;

namespace mien::limits {
namespace {

using test::ShellQuote;
using test::Slurp;
using test::Spit;

using test::Outcome;

// One output option of one command: `args` with {OUT} where the output goes; `needs` names
// what it needs besides the plain build ("runtime", "greta"); `content` is a substring every
// correct output has.
struct OutputCase {
  std::string name;
  std::string args;
  std::string needs;
  std::string content;
};

class Outputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    Spit(dir_ / "s.mien", "ANNA: Hello [smile] there, {sad: my old} friend.\n");
    ASSERT_EQ(Mien("compile " + Q("s.mien") + " -o " + Q("t.json") + " --speech text --no-wav").exit_code, 0);
    // A rig for `export --rig`: a triangle with ARKit-named morph targets under Armature > Neck > Head
    // (the rig of tests/golden/commands/rig.test).
    Spit(
        dir_ / "rig.gltf",
        R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,3]}],"nodes":[{"name":"Armature","children":[1]},{"name":"Neck","translation":[0,1.5,0],"children":[2]},{"name":"Head","translation":[0,0.1,0]},{"name":"Face","mesh":0}],"meshes":[{"name":"Face","primitives":[{"attributes":{"POSITION":0},"targets":[{"POSITION":1},{"POSITION":2},{"POSITION":3},{"POSITION":4}]}],"weights":[0,0,0,0],"extras":{"targetNames":["jawOpen","mouthSmileLeft","MouthSmileRight","viseme_aa"]}}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0.009999999776482582]},{"bufferView":2,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0.019999999552965164]},{"bufferView":3,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0.029999999329447746]},{"bufferView":4,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0.03999999910593033]}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":36},{"buffer":0,"byteOffset":72,"byteLength":36},{"buffer":0,"byteOffset":108,"byteLength":36},{"buffer":0,"byteOffset":144,"byteLength":36}],"buffers":[{"byteLength":180,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAK1yM8AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAK16M8AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAACPwvU8AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAK1yM9AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"}]})");
    WriteGrid(dir_ / "neutral.obj", 0.0);
    WriteGrid(dir_ / "au12.obj", 0.2);
    // A stand-in for Node that "renders" what render_still.mjs and render_video.mjs would: it
    // writes a marker to their -o, so that a still's and a video's output path are checked
    // without a Chromium per run (tests/preview draws the real ones).
    Spit(dir_ / "fake_node",
         "#!/bin/sh\nwhile [ $# -gt 0 ]; do\n  if [ \"$1\" = -o ]; then printf 'MIEN-FAKE-RENDER of the page\\n' > "
         "\"$2\"; fi\n"
         "  shift\ndone\n");
    fs::permissions(dir_ / "fake_node", fs::perms::owner_all);
    fs::create_directories(dir_ / "node_dir" / "node_modules" / "playwright-core");
  }

  // A 12 x 12 grid whose middle bulges by `bump`: a neutral face and an AU target for `fit`.
  static void WriteGrid(const fs::path& path, double bump) {
    std::string text;
    const int n = 12;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        double dx = (x - 5.5) / 3, dy = (y - 5.5) / 3;
        text += fmt::format("v {} {} {}\n", x, y, bump * std::exp(-(dx * dx + dy * dy)) * (1 + 0.3 * x));
      }
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        int a = y * n + x + 1;
        text += fmt::format("f {} {} {}\nf {} {} {}\n", a, a + 1, a + n, a + 1, a + n + 1, a + n);
      }
    Spit(path, text);
  }

  std::string Q(const std::string& name) const { return ShellQuote((dir_ / name).string()); }

  Outcome Mien(const std::string& args, const std::string& prefix = "") {
    return test::RunInDir(dir_, prefix + " " + ShellQuote(MIEN_LIMITS_MIEN_BIN) + " " + args + " --color never");
  }

  // The options that make `mien preview` render through the stand-in Node of SetUp.
  static constexpr const char* kFakeRenderer = " --node ./fake_node --chromium /bin/true --node-modules node_dir";

  // The cases this build can run: every output option of every command.
  std::vector<OutputCase> Cases() const {
    const std::string stdlib = ShellQuote(MIEN_LIMITS_STDLIB_DIR);
    std::vector<OutputCase> all = {
        {"compile -o", "compile s.mien -o {OUT} --speech text --no-wav", "", "\"mien-timeline\""},
        {"compile -o (csv)", "compile s.mien -o {OUT} --format csv --speech text --no-wav", "", "AU"},
        {"compile --depfile", "compile s.mien -o c.json --depfile {OUT} --speech text --no-wav", "", "s.mien"},
        {"compile --wav", "compile s.mien -o c.json --wav {OUT} --speech espeak", "espeak", "RIFF"},
        {"lint --stamp", "lint s.mien --stamp {OUT}", "", ""},
        {"lint --depfile", "lint s.mien --stamp st --depfile {OUT}", "", "s.mien"},
        {"dict export -o", "dict export -o {OUT} --stdlib " + stdlib, "", "\"mien-dictionary\""},
        {"export openface", "export t.json --format openface -o {OUT} --stdlib " + stdlib, "", "AU12_r"},
        {"export bml", "export t.json --format bml -o {OUT} --stdlib " + stdlib, "", "<bml"},
        {"export arkit", "export t.json --format arkit -o {OUT} --stdlib " + stdlib, "", "mouthSmile"},
        {"export livelink", "export t.json --format livelink -o {OUT} --stdlib " + stdlib, "", "Timecode"},
        {"diff --csv", "diff t.json t.json --csv {OUT}", "", "AU"},
        {"import-greta -o",
         "import-greta " + ShellQuote(std::string(MIEN_LIMITS_SOURCE_DIR) + "/tests/data/greta/facelibrary.xml") +
             " -o {OUT}",
         "greta", "@module"},
        {"export gltf", "export t.json --format gltf -o {OUT} --stdlib " + stdlib, "runtime", "\"asset\""},
        {"export glb", "export t.json --format glb -o {OUT} --stdlib " + stdlib, "runtime", "glTF"},
        {"export gltf --rig", "export t.json --format gltf --rig rig.gltf -o {OUT} --stdlib " + stdlib, "runtime",
         "\"s.mien\""},
        {"export glb --rig", "export t.json --format glb --rig rig.gltf -o {OUT} --stdlib " + stdlib, "runtime",
         "glTF"},
        {"render --pc2", "render t.json --pc2 {OUT} --no-wav", "runtime", "POINTCACHE2"},
        {"fit -o", "fit --neutral neutral.obj --target 12=au12.obj --points all --refine none -o {OUT}", "runtime",
         "\"units\""},
        {"validate --csv", "validate --model m.json --neutral neutral.obj --target 12=au12.obj --csv {OUT}", "runtime",
         "AU12"},
        {"validate --json", "validate --model m.json --neutral neutral.obj --target 12=au12.obj --json {OUT}",
         "runtime", "AU12"},
        // The page and its bundle.
        {"preview -o", "preview s.mien -o {OUT} --no-wav --stdlib " + stdlib, "runtime", "<!DOCTYPE html>"},
        {"preview --bundle", "preview s.mien -o p.html --bundle {OUT} --no-wav --stdlib " + stdlib, "runtime",
         "\"mien-preview-bundle\""},
        // A still and a video, drawn by the stand-in renderer: every PNG (--stills, --contact-sheet,
        // dict show --still, dict sheet) leaves through the same RunRender as the still.
        {"preview --still", "preview s.mien --still 0.5 -o {OUT} --no-wav --stdlib " + stdlib + kFakeRenderer,
         "runtime", "MIEN-FAKE-RENDER"},
        {"preview --video",
         "preview s.mien --video {OUT} --no-wav --ffmpeg /bin/true --stdlib " + stdlib + kFakeRenderer, "runtime",
         "MIEN-FAKE-RENDER"},
    };
    std::vector<OutputCase> cases;
    for (const OutputCase& c : all) {
#ifndef MIEN_LIMITS_WITH_RUNTIME
      if (c.needs == "runtime") continue;
#endif
#ifndef MIEN_LIMITS_WITH_GRETA
      if (c.needs == "greta") continue;
#endif
      cases.push_back(c);
    }
    return cases;
  }

  // The model `validate` scores, fitted once.
  void NeedModel() {
#ifdef MIEN_LIMITS_WITH_RUNTIME
    if (fs::exists(dir_ / "m.json")) return;
    Outcome o = Mien("fit --neutral neutral.obj --target 12=au12.obj --points all --refine none -o m.json");
    ASSERT_EQ(o.exit_code, 0) << o.err;
#endif
  }

  // Runs a case with its output at `out`; a case that needs espeak-ng is skipped without it.
  Outcome RunCase(const OutputCase& c, const std::string& out, bool& skipped) {
    std::string args = c.args;
    args.replace(args.find("{OUT}"), 5, ShellQuote(out));
    Outcome o = Mien(args);
    skipped = c.needs == "espeak" && o.err.find("E0405") != std::string::npos;
    return o;
  }

  test::ScratchDir scratch_{"mien-outputs"};
  fs::path dir_;
};

// ---- devices and FIFOs: written through, the node stays

TEST_F(Outputs, EveryOutputToAFifoIsWrittenThrough) {
  NeedModel();
  for (const OutputCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const fs::path pipe = dir_ / "pipe";
    fs::remove(pipe);
    ASSERT_EQ(mkfifo(pipe.c_str(), 0644), 0);
    std::string received;
    std::thread reader([&] { received = Slurp(pipe); });
    bool skipped = false;
    Outcome o = RunCase(c, pipe.string(), skipped);
    // Had mien never opened the pipe, the reader would still wait: open it once to release it.
    if (int fd = ::open(pipe.c_str(), O_WRONLY | O_NONBLOCK); fd >= 0) ::close(fd);
    reader.join();
    if (skipped) continue;
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_TRUE(fs::is_fifo(pipe)) << "the FIFO was replaced";
    EXPECT_NE(received.find(c.content), std::string::npos) << received.substr(0, 200);
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".pipe"), std::string::npos) << "left behind: " << e.path();
  }
}

TEST_F(Outputs, EveryOutputToANullDeviceIsWrittenThrough) {
  NeedModel();
  // A private node of /dev/null's device (1, 3), so that a regression cannot replace the
  // machine's /dev/null; the real one where mknod is not allowed.
  fs::path null = dir_ / "null";
  if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) null = "/dev/null";
  for (const OutputCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    bool skipped = false;
    Outcome o = RunCase(c, null.string(), skipped);
    if (skipped) continue;
    EXPECT_EQ(o.exit_code, 0) << o.err;
    struct stat st;
    ASSERT_EQ(::stat(null.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << null << " was replaced";
  }
}

// ---- an existing regular output: mode and owner kept, symbolic links written through

TEST_F(Outputs, EveryOutputKeepsTheModeAndOwnerOfTheFileItReplaces) {
  NeedModel();
  for (const OutputCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const fs::path out = dir_ / "out.file";
    Spit(out, "previous");
    ASSERT_EQ(::chmod(out.c_str(), 0600), 0);
    const bool root = ::geteuid() == 0;
    if (root) ASSERT_EQ(::chown(out.c_str(), 65534, 65534), 0);  // dir_ is 0755: not world-writable.
    bool skipped = false;
    Outcome o = RunCase(c, out.string(), skipped);
    if (skipped) continue;
    EXPECT_EQ(o.exit_code, 0) << o.err;
    struct stat st;
    ASSERT_EQ(::stat(out.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0600u);
    if (root) {
      EXPECT_EQ(st.st_uid, 65534u);
      EXPECT_EQ(st.st_gid, 65534u);
    }
    if (!c.content.empty()) EXPECT_NE(Slurp(out).find(c.content), std::string::npos);
    fs::remove(out);
  }
}

TEST_F(Outputs, EveryOutputIsWrittenThroughASymbolicLink) {
  NeedModel();
  fs::create_directory(dir_ / "real");
  for (const OutputCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    Spit(dir_ / "real" / "file", "previous");
    fs::remove(dir_ / "link");
    fs::create_symlink("real/file", dir_ / "link");
    bool skipped = false;
    Outcome o = RunCase(c, (dir_ / "link").string(), skipped);
    if (skipped) continue;
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_TRUE(fs::is_symlink(dir_ / "link")) << "the link was replaced";
    EXPECT_EQ(fs::read_symlink(dir_ / "link"), "real/file");
    if (!c.content.empty()) EXPECT_NE(Slurp(dir_ / "real" / "file").find(c.content), std::string::npos);
  }
}

TEST_F(Outputs, ALinkToAMissingFileIsRefused) {
  fs::create_symlink("nowhere/file", dir_ / "dangling");
  Outcome o = Mien("compile s.mien -o dangling --speech text --no-wav");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("E0701"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("it is a symbolic link to a missing file"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling"));
}

// ---- another user's file or link in a folder anyone can write to (/tmp's situation)

TEST_F(Outputs, AnotherUsersFileInAWorldWritableFolderIsNeverReplaced) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file to another user";
  NeedModel();
  const fs::path shared = dir_ / "shared";
  fs::create_directory(shared);
  ASSERT_EQ(::chmod(shared.c_str(), 01777), 0);
  for (const OutputCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const fs::path out = shared / "theirs";
    Spit(out, "theirs");
    ASSERT_EQ(::chmod(out.c_str(), 0444), 0);
    ASSERT_EQ(::chown(out.c_str(), 65534, 65534), 0);
    bool skipped = false;
    Outcome o = RunCase(c, out.string(), skipped);
    if (skipped) continue;
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("belongs to another user (uid 65534)"), std::string::npos) << o.err;
    EXPECT_EQ(Slurp(out), "theirs");
    struct stat st;
    ASSERT_EQ(::stat(out.c_str(), &st), 0);
    EXPECT_EQ(st.st_uid, 65534u);
  }
  // A link of theirs to a file of ours is not followed either (protected_symlinks).
  Spit(dir_ / "mine", "mine");
  fs::create_symlink(dir_ / "mine", shared / "bait");
  ASSERT_EQ(::lchown((shared / "bait").c_str(), 65534, 65534), 0);
  Outcome o = Mien("compile s.mien -o " + ShellQuote((shared / "bait").string()) + " --speech text --no-wav");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("symbolic link of another user (uid 65534)"), std::string::npos) << o.err;
  EXPECT_EQ(Slurp(dir_ / "mine"), "mine");
}

TEST_F(Outputs, AReadOnlyFileIsNotReplacedByItsOwner) {
  // Root may write any file, so this runs as nobody in a folder nobody may write to.
  if (::geteuid() == 0 && std::system("command -v setpriv >/dev/null 2>&1") != 0) GTEST_SKIP() << "no setpriv";
  const fs::path own = dir_ / "own";
  fs::create_directory(own);
  Spit(own / "s.mien", "Hello [smile].\n");
  Spit(own / "out.json", "read-only");
  ASSERT_EQ(::chmod((own / "out.json").c_str(), 0444), 0);
  std::string prefix;
  if (::geteuid() == 0) {
    ASSERT_EQ(::chown(own.c_str(), 65534, 65534), 0);
    ASSERT_EQ(::chown((own / "out.json").c_str(), 65534, 65534), 0);
    ASSERT_EQ(::chown((own / "s.mien").c_str(), 65534, 65534), 0);
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups";
    if (std::system((prefix + " test -r " + std::string(MIEN_LIMITS_STDLIB_DIR) + "/facs.mien").c_str()) != 0)
      GTEST_SKIP() << "the stdlib is not readable by nobody from this checkout";
  }
  Outcome o =
      Mien("compile own/s.mien -o own/out.json --speech text --no-wav --stdlib " + ShellQuote(MIEN_LIMITS_STDLIB_DIR),
           prefix);
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_NE(o.err.find("Permission denied (an output never replaces a file it may not write)"), std::string::npos)
      << o.err;
  EXPECT_EQ(Slurp(own / "out.json"), "read-only");
}

// ---- an output that is an input, or another output of the same run: refused before writing

TEST_F(Outputs, AnOutputThatIsAnInputIsRefused) {
  NeedModel();
  Spit(dir_ / "mod.mien", "@module mod\n");
  Spit(dir_ / "imports.mien", "@import stdlib\n@import \"mod.mien\"\nANNA: Hello [smile] there.\n");
  fs::create_symlink("s.mien", dir_ / "alias.mien");
  struct Clash {
    std::string args;
    std::string victim;  // The input that must survive.
  };
  std::vector<Clash> clashes = {
      {"compile s.mien -o s.mien --speech text --no-wav", "s.mien"},
      {"compile s.mien -o alias.mien --speech text --no-wav", "s.mien"},  // The same file through a link.
      {"compile imports.mien -o mod.mien --speech text --no-wav", "mod.mien"},
      {"compile s.mien -o c.json --depfile s.mien --speech text --no-wav", "s.mien"},
      {"lint s.mien --stamp s.mien", "s.mien"},
      {"lint imports.mien --stamp st --depfile mod.mien", "mod.mien"},
  };
#ifdef MIEN_LIMITS_WITH_RUNTIME
  clashes.push_back({"render t.json --pc2 t.json --no-wav", "t.json"});
  clashes.push_back(
      {"fit --neutral neutral.obj --target 12=au12.obj --points all --refine none -o au12.obj", "au12.obj"});
  clashes.push_back({"validate --model m.json --neutral neutral.obj --target 12=au12.obj --csv m.json", "m.json"});
  clashes.push_back({"preview s.mien -o s.mien --no-wav", "s.mien"});
  clashes.push_back({"preview imports.mien -o p.html --bundle mod.mien --no-wav", "mod.mien"});
  clashes.push_back({"preview s.mien --still 0.5 -o alias.mien --no-wav", "s.mien"});  // Before Chromium starts.
#endif
  for (const Clash& c : clashes) {
    SCOPED_TRACE(c.args);
    const std::string before = Slurp(dir_ / c.victim);
    Outcome o = Mien(c.args);
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("E0704"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("is also an input of this run"), std::string::npos) << o.err;
    EXPECT_EQ(Slurp(dir_ / c.victim), before);
    EXPECT_FALSE(fs::exists(dir_ / "c.json"));
  }
}

// The commands that read a timeline, a capture, a Greta library or modules: each output is
// compared with every file the run read (the same E0704 as compile's), including through a link.
TEST_F(Outputs, ExportDiffGretaAndDictOutputsNeverReplaceTheirInputs) {
  const std::string stdlib = ShellQuote(MIEN_LIMITS_STDLIB_DIR);
  fs::copy_file(dir_ / "t.json", dir_ / "u.json");
  fs::create_symlink("t.json", dir_ / "t-link.json");
  fs::copy_file(fs::path(MIEN_LIMITS_STDLIB_DIR) / "arkit_mapping.csv", dir_ / "map.csv");
  Spit(dir_ / "mod.mien", "@module mod\n@expression wave {\n  au AU12 C\n}\n");
  Spit(dir_ / "lib.xml",
       "<FaceLibrary><expressions><expression name=\"joy\"><action name=\"AU12\" intensity=\"0.5\"/>"
       "</expression></expressions></FaceLibrary>\n");
  struct Clash {
    std::string args;
    std::string victim;
  };
  std::vector<Clash> clashes = {
      {"export t.json --format openface -o t.json --stdlib " + stdlib, "t.json"},
      {"export t.json --format bml -o t-link.json --stdlib " + stdlib, "t.json"},
      {"export t.json --format arkit --mapping map.csv -o map.csv", "map.csv"},
      {"diff t.json u.json --csv u.json", "u.json"},
      {"dict export -m mod.mien -o mod.mien --stdlib " + stdlib, "mod.mien"},
  };
#ifdef MIEN_LIMITS_WITH_GRETA
  clashes.push_back({"import-greta lib.xml -o lib.xml --stdlib " + stdlib, "lib.xml"});
#endif
#ifdef MIEN_LIMITS_WITH_RUNTIME
  clashes.push_back({"export t.json --format glb -o t.json --stdlib " + stdlib, "t.json"});
  clashes.push_back({"export t.json --format gltf --rig rig.gltf -o rig.gltf --stdlib " + stdlib, "rig.gltf"});
  // Refused before a browser is started: these run as quickly without Chromium.
  clashes.push_back({"dict sheet -m mod.mien -o mod.mien --stdlib " + stdlib, "mod.mien"});
  clashes.push_back({"dict show wave -m mod.mien --still mod.mien --stdlib " + stdlib, "mod.mien"});
#endif
  for (const Clash& c : clashes) {
    SCOPED_TRACE(c.args);
    const fs::path victim = dir_ / c.victim;
    const std::string before = Slurp(victim);
    Outcome o = Mien(c.args);
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("E0704"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("is also an input of this run"), std::string::npos) << o.err;
    EXPECT_EQ(Slurp(victim), before);
  }
  EXPECT_TRUE(fs::is_symlink(dir_ / "t-link.json"));
}

TEST_F(Outputs, TwoOutputsOfOneRunMayNotBeTheSameFile) {
  NeedModel();
  std::vector<std::string> runs = {
      "compile s.mien -o c.json --depfile c.json --speech text --no-wav",
      "lint s.mien --stamp c.json --depfile c.json",
  };
#ifdef MIEN_LIMITS_WITH_RUNTIME
  runs.push_back("validate --model m.json --neutral neutral.obj --target 12=au12.obj --csv c.json --json c.json");
  runs.push_back("preview s.mien -o c.json --bundle c.json --no-wav");
#endif
  for (const std::string& args : runs) {
    SCOPED_TRACE(args);
    Spit(dir_ / "c.json", "previous");
    Outcome o = Mien(args);
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("E0704"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("is the same file as"), std::string::npos) << o.err;
    EXPECT_EQ(Slurp(dir_ / "c.json"), "previous");
  }
  // Devices may repeat: they are written through, never replaced.
  Outcome o = Mien("compile s.mien -o /dev/null --depfile /dev/null --speech text --no-wav");
  EXPECT_EQ(o.exit_code, 0) << o.err;
}

TEST_F(Outputs, CompileWavDefaultsBesideTheOutputAndNeverOntoIt) {
  // --wav equal to -o: refused when espeak-ng speaks (the only case a WAV is written).
  Outcome o = Mien("compile s.mien -o c.json --wav c.json --speech espeak");
  if (o.err.find("E0405") != std::string::npos) GTEST_SKIP() << "espeak-ng is not built in";
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_NE(o.err.find("E0704"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.json"));
  o = Mien("compile s.mien -o c.json --wav s.mien --speech espeak");
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_NE(o.err.find("is also an input of this run"), std::string::npos) << o.err;
  EXPECT_NE(Slurp(dir_ / "s.mien").find("ANNA:"), std::string::npos);
}

// ---- render --obj-dir: exactly one run's frames

TEST_F(Outputs, AnObjFolderHoldsExactlyOneRunsFrames) {
#ifndef MIEN_LIMITS_WITH_RUNTIME
  GTEST_SKIP() << "built without the runtime";
#else
  const fs::path frames = dir_ / "frames";
  fs::create_directory(frames);
  // An earlier, longer run's frames and speech, and a file of the user's.
  for (int f = 0; f < 400; ++f) Spit(frames / fmt::format("frame_{:05d}.obj", f), "stale");
  Spit(frames / "speech.wav", "stale");
  Spit(frames / "notes.txt", "mine");
  Spit(frames / "frame_final.obj", "mine too: not a frame name");
  Outcome o = Mien("render t.json --obj-dir frames --no-wav");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(frames)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[names.size() - 2], "frame_final.obj");
  EXPECT_EQ(names.back(), "notes.txt");
  int count = 0;
  for (const std::string& name : names) {
    if (name == "notes.txt" || name == "frame_final.obj") continue;
    EXPECT_EQ(name, fmt::format("frame_{:05d}.obj", count)) << "not this run's";
    EXPECT_NE(Slurp(frames / name), "stale");
    ++count;
  }
  EXPECT_GT(count, 10);
  EXPECT_LT(count, 400);
  EXPECT_EQ(Slurp(frames / "notes.txt"), "mine");
  EXPECT_EQ(Slurp(frames / "frame_final.obj"), "mine too: not a frame name");
  // An input among the files a run replaces is refused before anything is removed.
  const std::string wav = "RIFF" + std::string(4, '\0') + "WAVE" + std::string(40, '\0');
  Spit(frames / "speech.wav", wav);
  o = Mien("render t.json --obj-dir frames --wav frames/speech.wav");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("E0704"), std::string::npos) << o.err;
  EXPECT_EQ(Slurp(frames / "speech.wav"), wav);
  EXPECT_TRUE(fs::exists(frames / "frame_00001.obj"));
#endif
}

// ---- depfiles: every name Make and Ninja can read back is escaped for both; the rest refused

// The names `make -d` considers as prerequisites of `target` in `makefile`, in order.
std::vector<std::string> MakePrerequisites(const fs::path& dir, const std::string& makefile,
                                           const std::string& target) {
  std::string log = (dir / "make.log").string();
  std::string command = "cd " + ShellQuote(dir.string()) + " && make -d -f " + ShellQuote(makefile) + " " +
                        ShellQuote(target) + " >" + ShellQuote(log) + " 2>&1";
  int status = std::system(command.c_str());
  std::vector<std::string> names;
  std::string text = Slurp(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "make failed:\n" << text.substr(text.size() > 2000 ? text.size() - 2000 : 0);
    return names;
  }
  const std::string mark = "Considering target file '";
  for (size_t at = text.find(mark); at != std::string::npos; at = text.find(mark, at + 1)) {
    size_t begin = at + mark.size(), end = text.find("'.\n", begin);
    if (end == std::string::npos) break;
    std::string name = text.substr(begin, end - begin);
    if (name != target && name != makefile) names.push_back(name);
  }
  return names;
}

// The dependencies Ninja records from `depfile` for `target` (deps = gcc), in order.
std::vector<std::string> NinjaDependencies(const fs::path& dir, const std::string& depfile, const std::string& target) {
  test::Spit(dir / "build.ninja", "rule copy\n  command = cp " + depfile +
                                      " $out.d && touch $out\n  depfile = $out.d\n"
                                      "  deps = gcc\nbuild " +
                                      target + ": copy\n");
  std::string log = (dir / "ninja.log").string();
  std::string command = "cd " + ShellQuote(dir.string()) + " && ninja " + ShellQuote(target) + " >" + ShellQuote(log) +
                        " 2>&1 && ninja -t deps " + ShellQuote(target) + " >>" + ShellQuote(log) + " 2>&1";
  int status = std::system(command.c_str());
  std::vector<std::string> names;
  std::string text = Slurp(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "ninja failed:\n" << text;
    return names;
  }
  // `ninja -t deps` prints "target: #deps N, ..." then one dependency a line, indented by 4.
  std::istringstream lines(text.substr(text.find(target + ": #deps")));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("    ", 0) == 0) names.push_back(line.substr(4));
  return names;
}

TEST_F(Outputs, DepfileNamesReadBackByMakeAndNinja) {
  // Names with every character both tools can escape: spaces, '#', '$', and a backslash that
  // is not before a space or '#'.
  const std::vector<std::string> modules = {"sp ace.mien", "ha#sh.mien", "do$$ar.mien", "b\\ack.mien",
                                            "mixed $ # x.mien"};
  std::string script = "@import stdlib\n";
  for (const std::string& m : modules) {
    Spit(dir_ / m, "@module m" + std::to_string(&m - &modules[0]) + "\n");
    std::string quoted;
    for (char c : m) quoted += c == '\\' || c == '"' ? std::string("\\") + c : std::string(1, c);
    script += "@import \"" + quoted + "\"\n";
  }
  Spit(dir_ / "odd name #1.mien", script + "ANNA: Hello [smile] there.\n");
  Outcome o = Mien("compile 'odd name #1.mien' -o out.json --depfile out.d --speech text --no-wav");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string depfile = Slurp(dir_ / "out.d");
  for (const std::vector<std::string>& parsed :
       {MakePrerequisites(dir_, "out.d", "out.json"), NinjaDependencies(dir_, "out.d", "out.json")}) {
    // Every name the tool read is a file the compile read, and every odd name is among them.
    for (const std::string& name : parsed) {
      fs::path p = fs::path(name).is_absolute() ? fs::path(name) : dir_ / name;
      EXPECT_TRUE(fs::exists(p)) << "misread name '" << name << "' in\n" << depfile;
    }
    for (const std::string& m : std::vector<std::string>{"odd name #1.mien"}) {
      bool found = false;
      for (const std::string& name : parsed) found = found || fs::path(name).filename() == m;
      EXPECT_TRUE(found) << m << " missing from\n" << depfile;
    }
    for (const std::string& m : modules) {
      bool found = false;
      for (const std::string& name : parsed) found = found || fs::path(name).filename() == m;
      EXPECT_TRUE(found) << m << " missing from\n" << depfile;
    }
  }
}

TEST_F(Outputs, DepfileNamesNeitherToolCanReadAreRefused) {
  // A newline and a tab would make a recipe line under make; ':' is read differently by the two.
  for (const std::string& name : {std::string("new\nline.mien"), std::string("ta\tb.mien"), std::string("co:lon.mien"),
                                  std::string("new\n\techo PWNED.mien"), std::string("b\\ ack.mien"),
                                  std::string("tr\\#icky.mien"), std::string("end\\")}) {
    SCOPED_TRACE(name);
    Spit(dir_ / name, "ANNA: Hello [smile] there.\n");
    fs::remove(dir_ / "out.json");
    Outcome o = Mien("compile " + ShellQuote(name) + " -o out.json --depfile out.d --speech text --no-wav");
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("E0701"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("which a depfile cannot hold for both Make and Ninja"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.d"));
    EXPECT_FALSE(fs::exists(dir_ / "out.json")) << "an output was written before the depfile was refused";
  }
}

// ---- silent acceptance (issue 17): each refused with its own message and exit code

TEST_F(Outputs, AnUnknownSubcommandIsNamedWithASuggestion) {
  struct Case {
    std::string given, said;
  };
  for (const Case& c : std::vector<Case>{{"compil", "; did you mean 'compile'?"},
                                         {"rendr", "; did you mean 'render'?"},
                                         {"lnt", "; did you mean 'lint'?"},
                                         {"frobnicate", "\nmien: note: the subcommands are compile lint"}}) {
    SCOPED_TRACE(c.given);
    Outcome o = Mien(c.given + " s.mien");
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_EQ(o.err.rfind("mien: error: unknown subcommand '" + c.given + "'", 0), 0u) << o.err;
    EXPECT_NE(o.err.find(c.said), std::string::npos) << o.err;
  }
  // No suggestion for a name nothing resembles, and control bytes are not echoed raw.
  Outcome o = Mien("\"$(printf 'x\\033[2Jy')\"");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.err.find("did you mean"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("unknown subcommand 'x\\x1B[2Jy'"), std::string::npos) << o.err;
}

TEST_F(Outputs, NonFiniteNumbersInOptionsAreRefused) {
  for (const std::string& value : {"nan", "NaN", "inf", "-inf", "1e400"}) {
    SCOPED_TRACE(value);
    Outcome o = Mien("compile s.mien -o c.json --speech text --no-wav --fps " + value);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find("--fps"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "c.json"));
#ifdef MIEN_LIMITS_WITH_RUNTIME
    o = Mien("fit --neutral neutral.obj --target 12=au12.obj --points all --refine none -o m2.json --mm-per-unit " +
             value);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "m2.json"));
#endif
  }
  // The bounds themselves are accepted.
  EXPECT_EQ(Mien("compile s.mien -o c.json --speech text --no-wav --fps 1000").exit_code, 0);
  EXPECT_EQ(Mien("compile s.mien -o c.json --speech text --no-wav --fps 1").exit_code, 0);
#ifdef MIEN_LIMITS_WITH_RUNTIME
  Outcome o =
      Mien("fit --neutral neutral.obj --target 12=au12.obj --points all --refine none -o m2.json --mm-per-unit -5");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "m2.json"));
#endif
}

TEST_F(Outputs, ControlBytesInMessagesAndLinesAreEscaped) {
  // An unknown emblem whose name holds ESC and a bell, and a NUL-free line with ESC in its text.
  Spit(dir_ / "esc.mien", "ANNA: Hello [sm\x1b[31mile] \x1b]0;title\x07 there.\n");
  Outcome o = Mien("lint esc.mien");
  EXPECT_EQ(o.exit_code, 1) << o.err;
  for (char c : o.err) {
    unsigned char u = static_cast<unsigned char>(c);
    EXPECT_FALSE(u < 0x20 && u != '\n' && u != '\t') << "raw control byte 0x" << std::hex << int(u) << " in\n" << o.err;
  }
}

TEST_F(Outputs, ACompiledTimelinePastItsReadersLimitsIsNotWritten) {
  // The issue's 123-byte script: 1000 fps, ten turns 600 s apart: 6 M frames x 12 channels.
  std::string big = "@fps 1000\n@set timing.turn-pause 600s\n";
  for (int turn = 0; turn < 10; ++turn)
    big += std::string(turn % 2 ? "B" : "A") + ": Hi [smile] [frown] [surprise] [AU1] [AU2] [AU4].\n";
  Spit(dir_ / "big.mien", big);
  // 4 GB of address space show the refusal comes before the samples are made; AddressSanitizer
  // reserves terabytes at start, so under it only the time is bounded.
  Outcome o = Mien("compile big.mien -o c.json --speech text --no-wav",
                   test::kUnderAddressSanitizer ? "timeout 60" : "ulimit -v 4000000; timeout 60");
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_NE(o.err.find("E0705"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("big.mien:1:1: error: the compiled timeline is past the limits its readers hold it to"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.json"));
  // One turn pause less than a day in all is written, and reads back.
  Spit(dir_ / "ok.mien", "@fps 1\n@set timing.turn-pause 600s\nA: Hi [smile].\nB: Hi [smile].\nA: Hi.\n");
  o = Mien("compile ok.mien -o c.json --speech text --no-wav");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(Mien("diff c.json c.json").exit_code, 0);
}

TEST_F(Outputs, SpeechChannelsThatWouldTakeATimelinePastItsBoundsAreCountedBeforeTheyAreMade) {
  // 1.8 M frames of two tracks: 2 AU channels fit, with the 2 x 26 speech channels and viseme
  // curves they do not. They are counted, not made (1.8 M frames x 2 tracks of coarticulation
  // took over 1 GB), so 1 GB of address space is enough to be refused; under AddressSanitizer,
  // which reserves terabytes at start, only the time is bounded.
  Spit(dir_ / "speech.mien", "@fps 1000\n@set timing.turn-pause 600s\nA: Hi [AU12].\nB: Hi [AU12].\nA: Hi.\nB: Hi.\n");
  Outcome o = Mien("compile speech.mien -o c.json --speech text --no-wav",
                   test::kUnderAddressSanitizer ? "timeout 60" : "ulimit -v 1000000; timeout 60");
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_NE(o.err.find("speech.mien:1:1: error: the compiled timeline is past the limits its readers hold it to: "
                       "1801089 frames x 54 channels is more than the limit of 67108864 samples (docs/limits.md) "
                       "[E0705]"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.json"));
  // Without the speech channels the same timeline is within the bounds, and written.
  o = Mien("compile speech.mien -o c.json --speech text --no-wav --no-visemes");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir_ / "c.json"));
}

TEST_F(Outputs, ImportsAndTimingFilesThatAreNotRegularFilesAreNamedNotWaitedFor) {
  fs::create_directory(dir_ / "folder");
  ASSERT_EQ(mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  for (const std::string& what : {std::string("folder"), std::string("fifo"), std::string("/dev/zero")}) {
    SCOPED_TRACE(what);
    const std::string path = what[0] == '/' ? what : (dir_ / what).string();
    const std::string reason =
        what == "folder" ? "it is a directory, not a file" : "it is not a regular file (a device, FIFO or socket)";
    Spit(dir_ / "imp.mien", "@import \"" + path + "\"\n@import stdlib\nANNA: Hello [smile].\n");
    // `timeout`: a FIFO that is opened for reading blocks until a writer comes. /dev is outside
    // the project: allowed here, so that the check after the path policy is the one tested.
    Outcome o = Mien("compile imp.mien -o c.json --speech text --no-wav --allow-path /dev", "timeout 20");
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("imp.mien:1:9: error: cannot read dictionary file '" + path + "': " + reason + " [E0001]"),
              std::string::npos)
        << o.err;
    o = Mien("compile s.mien -o c.json --speech text --no-wav --timing " + ShellQuote(path), "timeout 20");
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find(what == "folder" ? "cannot read the timing file: it is a directory"
                                          : "cannot read the timing file: " + reason),
              std::string::npos)
        << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "c.json"));
  }
}

}  // namespace
}  // namespace mien::limits
