// Runs every fuzz target over its inputs in the normal build: the hand-written seeds
// (seeds/<target>/), the project's own files a fuzzer starts from (stdlib, samples, test data),
// and every input a fuzzer found a problem with (regressions/<target>/, added with the fix).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fuzz_target.h"

namespace fs = std::filesystem;

namespace mien::fuzz {

std::map<std::string, TargetFn>& Registry() {
  static std::map<std::string, TargetFn> targets;
  return targets;
}

bool RegisterTarget(const char* name, TargetFn fn) {
  Registry()[name] = fn;
  return true;
}

namespace {

const fs::path kFuzzDir = MIEN_FUZZ_CORPUS_DIR;
const fs::path kRoot = kFuzzDir.parent_path().parent_path();

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Regular files under `dir` (recursively) whose name ends in one of `suffixes` (empty: any).
std::vector<fs::path> FilesUnder(const fs::path& dir, std::vector<std::string> suffixes = {}) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string name = e.path().filename().string();
    if (name == "README.md" || name[0] == '.') continue;
    bool match = suffixes.empty();
    for (const std::string& s : suffixes)
      match = match || (name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0);
    if (match) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The project files tools/ci/fuzz.sh copies into each target's corpus (keep the two in step).
std::vector<fs::path> ProjectSeeds(const std::string& target) {
  std::vector<fs::path> out;
  auto add = [&](const fs::path& dir, std::vector<std::string> suffixes) {
    for (auto& p : FilesUnder(dir, suffixes)) out.push_back(p);
  };
  if (target == "parse" || target == "compile" || target == "module") {
    add(kRoot / "stdlib", {".mien"});
    add(kRoot / "samples", {".mien"});
    add(kRoot / "tests" / "golden", {".mien"});
  } else if (target == "timing") {
    add(kRoot / "tests" / "data" / "timing", {});
  } else if (target == "rig") {
    add(kRoot / "tests" / "data" / "gltf", {".gltf"});
  }
  return out;
}

void Replay(const std::string& target, TargetFn fn, const std::vector<fs::path>& inputs) {
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(target + " <- " + input.string());
    fn(Slurp(input));
  }
}

TEST(FuzzReplay, EveryInputDirectoryNamesATarget) {
  for (const char* kind : {"seeds", "regressions"}) {
    std::error_code ec;
    if (!fs::is_directory(kFuzzDir / kind, ec)) continue;
    for (const auto& e : fs::directory_iterator(kFuzzDir / kind)) {
      if (!e.is_directory()) continue;
      EXPECT_EQ(Registry().count(e.path().filename().string()), 1u) << e.path() << " names no fuzz target";
    }
  }
}

TEST(FuzzReplay, SeedsProjectFilesAndRegressions) {
  ASSERT_GE(Registry().size(), 6u);
  size_t replayed = 0;
  for (const auto& [name, fn] : Registry()) {
    std::vector<fs::path> inputs = FilesUnder(kFuzzDir / "seeds" / name);
    for (auto& p : ProjectSeeds(name)) inputs.push_back(p);
    for (auto& p : FilesUnder(kFuzzDir / "regressions" / name)) inputs.push_back(p);
    Replay(name, fn, inputs);
    replayed += inputs.size();
  }
  EXPECT_GT(replayed, 20u);
}

}  // namespace
}  // namespace mien::fuzz
