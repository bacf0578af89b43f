// Golden tests: every script under tests/golden/cases/ and samples/ is linted and compiled; the
// rendered diagnostics and exit status (and, for cases without errors, the timeline's curves) must
// match the expected files beside them. Run with MIEN_UPDATE_GOLDEN=1 to rewrite the expectations
// after an intended change, then review the diff.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "compiler/diagnostics/render.h"
#include "compiler/driver/compile.h"
#include "compiler/timeline/timeline_json.h"
#include "tests/support/compile_helpers.h"
#include "tests/support/files.h"

namespace fs = std::filesystem;

namespace mien {
namespace {

using test::Slurp;

struct GoldenCase {
  std::string script;    // Relative to the source root, as diagnostics print it.
  std::string expected;  // Expected diagnostics file.
  std::string timeline;  // Expected timeline file ("" when not checked).
};

std::vector<GoldenCase> Discover() {
  std::vector<GoldenCase> cases;
  fs::path root = test::SourceRoot();
  for (const char* dir : {"tests/golden/cases", "samples"}) {
    if (!fs::is_directory(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      if (entry.path().extension() != ".mien") continue;
      std::string rel = fs::relative(entry.path(), root).string();
      // Modules imported by samples are checked through the scripts that import them.
      if (rel.find("samples/") == 0 && entry.path().parent_path().filename() != "samples" &&
          std::ifstream(entry.path()).peek() == '@' && rel.find("/rules/") == std::string::npos &&
          rel.find("/timing/") == std::string::npos)
        continue;
      GoldenCase c;
      c.script = rel;
      if (rel.rfind("samples/", 0) == 0) {
        c.expected = "tests/golden/samples/" + rel.substr(8) + ".expected";
      } else {
        c.expected = rel.substr(0, rel.size() - 5) + ".expected";
        c.timeline = rel.substr(0, rel.size() - 5) + ".timeline.json";
      }
      cases.push_back(c);
    }
  }
  std::sort(cases.begin(), cases.end(), [](const GoldenCase& a, const GoldenCase& b) { return a.script < b.script; });
  return cases;
}

bool Updating() {
  const char* env = std::getenv("MIEN_UPDATE_GOLDEN");
  return env && std::string(env) == "1";
}

void Check(const fs::path& path, const std::string& actual) {
  if (Updating()) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << actual;
    return;
  }
  ASSERT_TRUE(fs::exists(path)) << path << " is missing; run with MIEN_UPDATE_GOLDEN=1 to create it";
  EXPECT_EQ(Slurp(path), actual) << "golden mismatch for " << path << " (MIEN_UPDATE_GOLDEN=1 rewrites it)";
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesExpectedOutput) {
  const GoldenCase& c = GetParam();
  fs::path root = test::SourceRoot();
  fs::current_path(root);  // Diagnostics print paths as given: relative to the root.
  SourceManager sources;
  Diagnostics diagnostics(sources);
  CompileOptions options;
  options.search.stdlib_dir = "stdlib";
  options.find_project = false;
  // The expectations are the text model's times; espeak-ng's depend on its version and voice.
  options.speech = SpeechSource::Text;
  CompileResult result = CompileFile(c.script, options, sources, diagnostics);
  std::string text = RenderText(diagnostics);
  text += diagnostics.has_errors() ? "--- exit 1\n" : "--- exit 0\n";
  Check(root / c.expected, text);
  if (!c.timeline.empty() && !diagnostics.has_errors() && result.produced) {
    Check(root / c.timeline, TimelineToJson(result.timeline, /*with_samples=*/false));
  }
}

INSTANTIATE_TEST_SUITE_P(Scripts, Golden, ::testing::ValuesIn(Discover()), [](const auto& info) {
  std::string name = info.param.script;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
});

}  // namespace
}  // namespace mien
