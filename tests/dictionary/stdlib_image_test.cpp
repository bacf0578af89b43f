// The pre-checked stdlib image (mien/dictionary/stdlib_image.h): it round-trips, it is really
// what a load with it reads, a stale or corrupt image is never trusted, and every sample and
// golden case compiles to the same diagnostics and timeline with and without it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "mien/base/file_io.h"
#include "mien/base/render.h"
#include "mien/dictionary/loader.h"
#include "mien/dictionary/stdlib_image.h"
#include "mien/timeline/timeline_json.h"
#include "support/compile_helpers.h"

namespace fs = std::filesystem;

namespace mien {
namespace {

// A fresh folder under the test's temporary directory.
fs::path TempDir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("mien_stdlib_image_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The dictionary a script that imports nothing sees, with the diagnostics rendered.
struct Loaded {
  SourceManager sources;
  Diagnostics diagnostics{sources};
  LoadResult result;
};
std::unique_ptr<Loaded> LoadStdlib(const std::string& stdlib_dir, const std::string& image) {
  auto l = std::make_unique<Loaded>();
  ModuleSearchPath search;
  search.stdlib_dir = stdlib_dir;
  search.stdlib_image = image;
  l->result = LoadModules({"stdlib"}, l->sources, l->diagnostics, search);
  return l;
}

TEST(StdlibImage, TheStdlibIsCleanAndRoundTrips) {
  std::optional<StdlibImage> image = BuildStdlibImage(test::StdlibDir());
  ASSERT_TRUE(image);
  EXPECT_TRUE(image->clean);
  // facs.mien first, then stdlib.mien's imports before stdlib.mien itself.
  ASSERT_GE(image->modules.size(), 3u);
  EXPECT_EQ(image->modules.front().path, "facs.mien");
  EXPECT_EQ(image->modules.back().path, "stdlib.mien");
  size_t entries = 0;
  for (const ImageModule& m : image->modules) entries += m.entries.size();
  auto plain = LoadStdlib(test::StdlibDir(), "");
  EXPECT_EQ(entries, plain->result.dictionary.entries().size());
  std::string bytes = SerializeStdlibImage(*image);
  std::optional<StdlibImage> again = ParseStdlibImage(bytes);
  ASSERT_TRUE(again);
  EXPECT_EQ(SerializeStdlibImage(*again), bytes);
}

TEST(StdlibImage, ALoadWithTheImageReadsItInsteadOfTheModules) {
  // An image whose text differs from the modules while its hashes match: a load that shows the
  // image's text read the image, not the module.
  std::optional<StdlibImage> image = BuildStdlibImage(test::StdlibDir());
  ASSERT_TRUE(image);
  bool tampered = false;
  for (ImageModule& m : image->modules) {
    for (Expression& e : m.entries) {
      if (e.name == "happiness") {
        e.meaning = "read from the image";
        tampered = true;
      }
    }
  }
  ASSERT_TRUE(tampered);
  fs::path dir = TempDir("tampered");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically((dir / "stdlib.image").string(), SerializeStdlibImage(*image), error)) << error;
  auto with = LoadStdlib(test::StdlibDir(), (dir / "stdlib.image").string());
  ASSERT_NE(with->result.dictionary.FindByName("happiness"), nullptr);
  EXPECT_EQ(with->result.dictionary.FindByName("happiness")->meaning, "read from the image");
  EXPECT_TRUE(with->diagnostics.all().empty());
  // Same files read, in the same order, as a load that parses.
  auto plain = LoadStdlib(test::StdlibDir(), "");
  EXPECT_EQ(with->result.files_read, plain->result.files_read);
  EXPECT_EQ(with->result.dictionary.modules(), plain->result.dictionary.modules());
  fs::remove_all(dir);
}

TEST(StdlibImage, AStaleModuleIsParsedAndTheImageRewritten) {
  fs::path dir = TempDir("stale");
  fs::copy(test::StdlibDir(), dir / "stdlib", fs::copy_options::recursive);
  std::string stdlib = (dir / "stdlib").string(), image_path = (dir / "stdlib.image").string();
  auto first = LoadStdlib(stdlib, image_path);  // No image yet: parsed, then written.
  ASSERT_TRUE(fs::is_regular_file(image_path));
  std::string before = Slurp(image_path);
  ASSERT_NE(first->result.dictionary.FindByName("happiness"), nullptr);
  std::string meaning = first->result.dictionary.FindByName("happiness")->meaning;
  // Edit the module that defines happiness: its new text must win over the image.
  std::string module = (dir / "stdlib" / "emotions.mien").string();
  std::string text = Slurp(module);
  size_t at = text.find(meaning);
  ASSERT_NE(at, std::string::npos) << "happiness's meaning is not in emotions.mien";
  text.replace(at, meaning.size(), "edited after the image");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(module, text, error)) << error;
  auto second = LoadStdlib(stdlib, image_path);
  EXPECT_EQ(second->result.dictionary.FindByName("happiness")->meaning, "edited after the image");
  EXPECT_EQ(RenderText(second->diagnostics), RenderText(LoadStdlib(stdlib, "")->diagnostics));
  std::string after = Slurp(image_path);
  EXPECT_NE(after, before);
  std::optional<StdlibImage> rewritten = ParseStdlibImage(after);
  ASSERT_TRUE(rewritten);
  bool found = false;
  for (const ImageModule& m : rewritten->modules) {
    for (const Expression& e : m.entries) found |= e.name == "happiness" && e.meaning == "edited after the image";
  }
  EXPECT_TRUE(found);
  fs::remove_all(dir);
}

TEST(StdlibImage, AStdlibWithDiagnosticsIsNotCached) {
  fs::path dir = TempDir("unclean");
  fs::copy(test::StdlibDir(), dir / "stdlib", fs::copy_options::recursive);
  std::string module = (dir / "stdlib" / "emotions.mien").string();
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(module, Slurp(module) + "\n@expression broken { colour red }\n", error));
  std::optional<StdlibImage> image = BuildStdlibImage((dir / "stdlib").string());
  ASSERT_TRUE(image);
  EXPECT_FALSE(image->clean);
  for (const ImageModule& m : image->modules) EXPECT_TRUE(m.entries.empty() && m.aus.empty()) << m.path;
  // Every run then parses and reports the module's problem, as without an image.
  std::string image_path = (dir / "stdlib.image").string();
  LoadStdlib((dir / "stdlib").string(), image_path);
  auto with = LoadStdlib((dir / "stdlib").string(), image_path);
  auto without = LoadStdlib((dir / "stdlib").string(), "");
  EXPECT_FALSE(without->diagnostics.all().empty());
  EXPECT_EQ(RenderText(with->diagnostics), RenderText(without->diagnostics));
  fs::remove_all(dir);
}

TEST(StdlibImage, CorruptImagesAreRejectedNotTrusted) {
  std::optional<StdlibImage> image = BuildStdlibImage(test::StdlibDir());
  ASSERT_TRUE(image);
  const std::string bytes = SerializeStdlibImage(*image);
  // Every proper prefix is incomplete, and trailing bytes make it no image either.
  for (size_t n = 0; n < bytes.size(); n += (n < 4096 ? 1 : 97))
    EXPECT_FALSE(ParseStdlibImage(bytes.substr(0, n))) << n;
  EXPECT_FALSE(ParseStdlibImage(bytes + '\0'));
  // A length field set to its maximum must be refused before any allocation of that size.
  std::string huge = bytes;
  const size_t modules_count_at = 8 + 4 + 4 + StdlibImageCodeStamp().size() + 1;
  huge.replace(modules_count_at, 4, std::string("\xff\xff\xff\xff", 4));
  EXPECT_FALSE(ParseStdlibImage(huge));
  // Flipped bytes: rejected or read, never a crash; and a load through a corrupt file on disk
  // reports what a load without an image reports.
  for (size_t i = 0; i < bytes.size(); i += 131) {
    std::string flipped = bytes;
    flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
    (void)ParseStdlibImage(flipped);
  }
  fs::path dir = TempDir("corrupt");
  std::string error;
  std::string path = (dir / "stdlib.image").string();
  ASSERT_TRUE(WriteFileAtomically(path, bytes.substr(0, bytes.size() / 2), error));
  auto with = LoadStdlib(test::StdlibDir(), path);
  auto without = LoadStdlib(test::StdlibDir(), "");
  EXPECT_EQ(RenderText(with->diagnostics), RenderText(without->diagnostics));
  EXPECT_EQ(with->result.dictionary.entries().size(), without->result.dictionary.entries().size());
  // The corrupt image was replaced by a whole one.
  EXPECT_TRUE(ParseStdlibImage(Slurp(path)));
  fs::remove_all(dir);
}

// The fuzz target's seeds (the image after its header) are whole images, so that fuzzing starts
// from inputs that reach every field of the reader.
TEST(StdlibImage, TheFuzzSeedsAreImages) {
  std::string header = SerializeStdlibImage(StdlibImage{});
  header.resize(header.size() - 5);  // The clean flag and the module count.
  size_t seeds = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(test::SourceRoot()) / "tests" / "fuzz" / "seeds" / "stdlib_image")) {
    std::optional<StdlibImage> image = ParseStdlibImage(header + Slurp(entry.path()));
    EXPECT_TRUE(image) << entry.path();
    ++seeds;
  }
  EXPECT_GE(seeds, 2u);
}

// Every sample and golden script, compiled with and without the image: the same diagnostics
// (rendered as `mien` prints them) and the same timeline.
TEST(StdlibImage, SamplesAndGoldenCasesCompileTheSameWithAndWithoutIt) {
  fs::path dir = TempDir("identity");
  std::string image_path = (dir / "stdlib.image").string();
  std::string error;
  ASSERT_TRUE(WriteStdlibImage(test::StdlibDir(), image_path, error)) << error;
  const std::string before = Slurp(image_path);
  std::vector<fs::path> scripts;
  for (const char* folder : {"samples", "tests/golden"}) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(test::SourceRoot()) / folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".mien") scripts.push_back(entry.path());
    }
  }
  std::sort(scripts.begin(), scripts.end());
  ASSERT_GT(scripts.size(), 40u);
  auto compile = [](const fs::path& script, const std::string& image) {
    test::Compiled c;
    CompileOptions options;
    options.search.stdlib_dir = test::StdlibDir();
    options.search.stdlib_image = image;
    c.result = CompileFile(script.string(), options, *c.sources, *c.diagnostics);
    return std::make_pair(RenderText(*c.diagnostics), c.result.produced ? TimelineToJson(c.result.timeline) : "");
  };
  for (const fs::path& script : scripts) {
    auto without = compile(script, "");
    auto with = compile(script, image_path);
    EXPECT_EQ(with.first, without.first) << script;
    EXPECT_EQ(with.second, without.second) << script;
  }
  // The image was valid throughout: no run found it stale and rewrote it.
  EXPECT_EQ(Slurp(image_path), before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mien
