// mien_format: golden cases (input -> expected), idempotence and unchanged meaning over every
// sample, stdlib module, golden case and generated lint-corpus script, the refusal of files with
// syntax errors, and the line diffs (applied back, and fed to patch(1)).
#include "mien/format/format.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mien/base/render.h"
#include "mien/compiler/compile.h"
#include "mien/timeline/timeline_json.h"
#include "support/compile_helpers.h"
#include "support/files.h"

namespace fs = std::filesystem;

namespace mien::format {
namespace {

struct Formatted {
  bool ok = false;
  std::string text;
  std::string diagnostics;
  std::string internal_error;
};

Formatted Fmt(const std::string& text, const std::string& path = "t.mien") {
  SourceManager sources;
  Diagnostics diagnostics(sources);
  FormatResult r = FormatText(path, text, sources, diagnostics);
  return Formatted{r.ok, r.text, RenderText(diagnostics), r.internal_error};
}

std::string FmtOk(const std::string& text) {
  Formatted f = Fmt(text);
  EXPECT_TRUE(f.ok) << f.diagnostics << f.internal_error;
  return f.text;
}

void DropPositions(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("line");
    j.erase("column");
    for (auto& [key, value] : j.items()) DropPositions(value);
  } else if (j.is_array()) {
    for (auto& value : j) DropPositions(value);
  }
}

// What a script means: its compiled timeline (source positions of the instances aside: they
// move when an emblem's spacing changes) and the codes of its diagnostics.
std::string Meaning(const std::string& path, const std::string& text) {
  SourceManager sources;
  Diagnostics diagnostics(sources);
  CompileOptions options;
  options.search.stdlib_dir = test::StdlibDir();
  options.find_project = false;
  CompileResult result = CompileText(path, text, options, sources, diagnostics);
  std::vector<std::string> codes;
  for (const Diagnostic& d : diagnostics.all()) codes.push_back(InfoOf(d.kind).code);
  std::sort(codes.begin(), codes.end());
  std::string out;
  for (const std::string& c : codes) out += c + " ";
  out += "\n";
  if (result.produced) {
    nlohmann::json j = nlohmann::json::parse(TimelineToJson(result.timeline));
    DropPositions(j);
    out += j.dump(1);
  }
  return out;
}

// Formats `text` twice and compiles it before and after. Files the parser rejects must come back
// untouched with the parser's diagnostics.
void CheckFile(const std::string& path, const std::string& text) {
  SCOPED_TRACE(path);
  Formatted once = Fmt(text, path);
  ASSERT_TRUE(once.internal_error.empty()) << once.internal_error;
  if (!once.ok) {
    EXPECT_EQ(once.text, text);
    EXPECT_NE(once.diagnostics.find("error"), std::string::npos) << once.diagnostics;
    return;
  }
  Formatted twice = Fmt(once.text, path);
  ASSERT_TRUE(twice.ok) << twice.diagnostics << twice.internal_error;
  EXPECT_EQ(twice.text, once.text) << "formatting is not idempotent";
  EXPECT_EQ(Meaning(path, once.text), Meaning(path, text)) << "formatting changed the compiled timeline";
  // The edits a language server would send give the same text.
  EXPECT_EQ(ApplyEdits(text, LineEdits(text, once.text)), once.text);
}

std::vector<fs::path> MienFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".mien") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// ---- golden cases: tests/format/cases/NAME.mien is formatted into NAME.expected.mien

TEST(FormatGolden, EveryCaseGivesItsExpectedText) {
  fs::path dir = fs::path(test::SourceRoot()) / "tests/format/cases";
  int cases = 0;
  for (const fs::path& in : MienFiles(dir)) {
    std::string name = in.filename().string();
    if (name.find(".expected.") != std::string::npos) continue;
    fs::path expected = in.parent_path() / (in.stem().string() + ".expected.mien");
    SCOPED_TRACE(in.string());
    ASSERT_TRUE(fs::exists(expected)) << "no " << expected;
    std::string input = test::Slurp(in);
    Formatted f = Fmt(input, in.string());
    ASSERT_TRUE(f.ok) << f.diagnostics << f.internal_error;
    EXPECT_EQ(f.text, test::Slurp(expected));
    CheckFile(in.string(), input);
    CheckFile(expected.string(), test::Slurp(expected));
    ++cases;
  }
  EXPECT_GE(cases, 6);
}

// ---- every file of the tree

TEST(FormatCorpus, SamplesAndGoldenCasesKeepTheirMeaning) {
  fs::path root = test::SourceRoot();
  int files = 0;
  for (const char* dir : {"samples", "tests/golden/cases", "tests/format/cases"}) {
    for (const fs::path& p : MienFiles(root / dir)) {
      CheckFile(p.string(), test::Slurp(p));
      ++files;
    }
  }
  EXPECT_GE(files, 20);
}

TEST(FormatCorpus, StdlibModulesAreFormattedAndStable) {
  int files = 0;
  for (const fs::path& p : MienFiles(test::StdlibDir())) {
    CheckFile(p.string(), test::Slurp(p));
    ++files;
  }
  EXPECT_GE(files, 9);
}

// Scripts of bench/lint_corpus/generate.py, written by the CTest fixture format.corpus.generate.
TEST(FormatCorpus, LintCorpusScriptsKeepTheirMeaning) {
  const char* dir = std::getenv("MIEN_FORMAT_CORPUS_DIR");
  if (!dir) GTEST_SKIP() << "MIEN_FORMAT_CORPUS_DIR is not set (run through ctest)";
  std::vector<fs::path> files = MienFiles(dir);
  ASSERT_GE(files.size(), 50u) << dir;
  for (const fs::path& p : test::SanitizerSample(files)) CheckFile(p.string(), test::Slurp(p));
}

// ---- the rules, one by one

TEST(FormatRules, EmblemsGetCanonicalSpacingAndModifierOrder) {
  EXPECT_EQ(FmtOk("Hi [ smile   60% ] there.\n"), "Hi [smile 60%] there.\n");
  EXPECT_EQ(FmtOk("Hi [smile +  nod 2s] there.\n"), "Hi [smile+nod 2s] there.\n");
  // intensity, side, shift, duration, onset, hold, offset phase; bad ones last.
  EXPECT_EQ(FmtOk("a [smile offset=1s dur = 2s left +0.2s C onset=0.1s hold=1s wobble] b\n"),
            "a [smile C left +0.2s dur=2s onset=0.1s hold=1s offset=1s wobble] b\n");
  // Two of one class keep their order: the last one still wins.
  EXPECT_EQ(FmtOk("a [smile 0.8 left 0.2] b\n"), "a [smile 0.8 0.2 left] b\n");
  EXPECT_EQ(FmtOk("{ happiness  60%  : You look great.}\n"), "{happiness 60%: You look great.}\n");
  EXPECT_EQ(FmtOk("{smile:great}\n"), "{smile: great}\n");
  EXPECT_EQ(FmtOk("{smile:}\n"), "{smile:}\n");
  // Strings keep their escapes; emoticons and dialogue text are not touched.
  EXPECT_EQ(FmtOk("x [ \":-\\\"\" ] y  :-)   z\n"), "x [\":-\\\"\"] y  :-)   z\n");
  EXPECT_EQ(FmtOk("I booked \\#2 \\[x\\] se[smile]e.\n"), "I booked \\#2 \\[x\\] se[smile]e.\n");
}

TEST(FormatRules, DirectivesAndTheirCommentsAlignAsAGroup) {
  EXPECT_EQ(FmtOk("@fps   25 # a\n@set  blend max    # b\n@rate 4 sps #c\n\nHi.\n"),
            "@fps 25        # a\n@set blend max # b\n@rate 4 sps    #c\n\nHi.\n");
  // A group ends at a line without a comment.
  EXPECT_EQ(FmtOk("@fps 25 # a\n@import stdlib\n@set blend max # b\n"),
            "@fps 25 # a\n@import stdlib\n@set blend max # b\n");
  EXPECT_EQ(FmtOk("@import  stdlib ,mymodule.gestures\n"), "@import stdlib, mymodule.gestures\n");
  EXPECT_EQ(FmtOk("@ fps 25\n"), "@fps 25\n");
}

TEST(FormatRules, DefinitionFieldsComeInTheStdlibOrder) {
  EXPECT_EQ(FmtOk("@expression  x  override {source \"s\"\n  meaning   \"m\" ;category emotion\n"
                  "apex 1s;onset 0.4s\n\n  au AU6 A,AU12 B   # cheeks\n  placement any\n  emblem y\n}\n"),
            "@expression x override {\n  emblem y\n  au AU6 A, AU12 B  # cheeks\n  onset 0.4s; apex 1s\n"
            "  category emotion; placement any\n  meaning \"m\"\n  source \"s\"\n}\n");
  // Comment lines go with the field after them; a comment after '{' stays on the first line.
  EXPECT_EQ(FmtOk("@au 26 { # jaw\n  sides no\n  # the name\n  name \"Jaw Drop\"\n  # end\n}\n"),
            "@au 26 { # jaw\n  # the name\n  name \"Jaw Drop\"\n  sides no\n  # end\n}\n");
  EXPECT_EQ(FmtOk("@expression x { au AU12; onset 1s }\n"), "@expression x {\n  au AU12\n  onset 1s\n}\n");
  EXPECT_EQ(FmtOk("@expression x {}\n"), "@expression x {}\n");
}

TEST(FormatRules, LinesAndBlankLines) {
  EXPECT_EQ(FmtOk("A.\r\nB.  \r\n\r\n\r\n\r\nC.\rD."), "A.\nB.\n\nC.\nD.\n");
  EXPECT_EQ(FmtOk("\n\n# head\n\n\nHi.\n\n\n"), "# head\n\nHi.\n");
  EXPECT_EQ(FmtOk(""), "");
  EXPECT_EQ(FmtOk("\xEF\xBB\xBFHi [ smile ].\n"), "Hi [smile].\n");  // The byte-order mark goes.
  EXPECT_EQ(FmtOk("ANNA: Hi [smile].   # a comment  \n"), "ANNA: Hi [smile].   # a comment\n");
}

TEST(FormatRules, SyntaxErrorsLeaveTheTextAsItIs) {
  for (const char* bad :
       {"Hi [smile there.\n", "{smile: no end\n", "x ] y\n", "@expression x { au AU12\n", "bad \xff byte\n"}) {
    SCOPED_TRACE(bad);
    Formatted f = Fmt(bad);
    EXPECT_FALSE(f.ok);
    EXPECT_EQ(f.text, bad);
    EXPECT_NE(f.diagnostics.find("t.mien:"), std::string::npos) << f.diagnostics;
  }
}

// ---- diffs

std::string RandomText(std::mt19937& rng) {
  static const char* kLines[] = {"a\n", "b\n", "c\n", "\n", "[smile] x\n", "@fps 25\n", "d"};
  std::string out;
  int n = static_cast<int>(rng() % 12);
  for (int i = 0; i < n; ++i) {
    std::string l = kLines[rng() % 6];
    out += l;
  }
  if (rng() % 3 == 0) out += kLines[6];  // Sometimes no final newline.
  return out;
}

TEST(FormatDiff, LineEditsApplyBackAndTouchOnlyChangedLines) {
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    std::string a = RandomText(rng), b = RandomText(rng);
    std::vector<TextEdit> edits = LineEdits(a, b);
    ASSERT_EQ(ApplyEdits(a, edits), b) << a << "---\n" << b;
    for (size_t k = 0; k + 1 < edits.size(); ++k) ASSERT_LT(edits[k].end, edits[k + 1].begin + 1);
    if (a == b) {
      EXPECT_TRUE(edits.empty());
    }
  }
  std::string big_a, big_b;
  for (int i = 0; i < 20000; ++i) {
    big_a += "line " + std::to_string(i) + "\r\n";
    big_b += "line " + std::to_string(i) + "\n";
  }
  EXPECT_EQ(ApplyEdits(big_a, LineEdits(big_a, big_b)), big_b);  // Past the cost cap: one edit.
}

TEST(FormatDiff, EditsTouchingKeepsTheEditsOfARange) {
  std::string a = "x\ny\nz\nw\n", b = "X\ny\nZ\nw\n";
  std::vector<TextEdit> edits = LineEdits(a, b);
  ASSERT_EQ(edits.size(), 2u);
  std::vector<TextEdit> first = EditsTouching(edits, 0, 1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(ApplyEdits(a, first), "X\ny\nz\nw\n");
}

TEST(FormatDiff, UnifiedDiffIsWhatPatchApplies) {
  EXPECT_EQ(UnifiedDiff("f.mien", "a\nb\n", "a\nb\n"), "");
  EXPECT_EQ(UnifiedDiff("f.mien", "a\nb\nc\n", "a\nB\nc\n"),
            "--- a/f.mien\n+++ b/f.mien\n@@ -1,3 +1,3 @@\n a\n-b\n+B\n c\n");
  fs::path dir = fs::temp_directory_path() / ("mien_fmt_diff_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::mt19937 rng(11);
  for (int i = 0; i < 150; ++i) {
    std::string a = RandomText(rng), b = RandomText(rng);
    for (int k = 0; k < 6; ++k) a += "ctx" + std::to_string(k) + "\n";
    for (int k = 0; k < 6; ++k) b += "ctx" + std::to_string(k) + "\n";
    a += RandomText(rng);
    b += RandomText(rng);
    std::string diff = UnifiedDiff("f", a, b);
    if (a == b) continue;
    std::ofstream(dir / "f", std::ios::binary) << a;
    std::ofstream(dir / "d.patch", std::ios::binary) << diff;
    std::string cmd = "cd " + dir.string() + " && patch -s -p1 -o out f < d.patch 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << diff;
    ASSERT_EQ(test::Slurp(dir / "out"), b) << diff;
    fs::remove(dir / "out");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mien::format
