// formats.def is the one description of the formats: the README's table is generated from it,
// and the export and diff commands take their --format choices from it.
#include "mien/interop/formats.h"

#include <set>

#include <gtest/gtest.h>

#include "interop_test_util.h"

namespace mien::interop {
namespace {

// The README's generated-section markers (tests/docs/generated_sections.sh checks every such section
// against the binary's output too).
constexpr const char* kBegin =
    "<!-- generated: mien export --list-formats (from interop/include/mien/interop/formats.def) -->\n";
constexpr const char* kEnd = "<!-- end generated -->";

TEST(FormatsTable, ReadmeTableIsGeneratedFromTheData) {
  std::string readme = testing::ReadText(std::string(MIEN_INTEROP_TEST_DATA) + "/../../../README.md");
  size_t begin = readme.find(kBegin);
  ASSERT_NE(begin, std::string::npos) << "README.md lacks the line " << kBegin;
  begin += std::string(kBegin).size();
  size_t end = readme.find(kEnd, begin);
  ASSERT_NE(end, std::string::npos) << "README.md lacks " << kEnd;
  EXPECT_EQ(readme.substr(begin, end - begin), FormatsMarkdownTable())
      << "README.md's formats table differs from formats.def: replace it with `mien export --list-formats`";
}

TEST(FormatsTable, OneRowPerFormatWithFiveCells) {
  std::string table = FormatsMarkdownTable();
  size_t rows = 0;
  for (size_t at = 0; (at = table.find('\n', at)) != std::string::npos; ++at) ++rows;
  EXPECT_EQ(rows, Formats().size() + 2);
  EXPECT_NE(table.find(
                "| out | OpenFace 2.2 CSV (FACSvatar) | .csv |  | `mien export t.json --format openface -o t.csv` |\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `mien compile S.mien -o t.json` · `--format csv` |"), std::string::npos) << table;
}

TEST(FormatsData, ExportAndDiffChoicesComeFromTheRows) {
  EXPECT_EQ(FormatNames("export", "out"),
            (std::vector<std::string>{"openface", "bml", "smartbody", "arkit", "livelink", "gltf", "glb"}));
  EXPECT_EQ(FormatNames("diff", "in"), (std::vector<std::string>{"json", "openface", "livelink", "arkit"}));
  ASSERT_NE(FindFormat("export", "out", "bml"), nullptr);
  EXPECT_EQ(FindFormat("export", "out", "bml")->id, FormatId::BmlOut);
  EXPECT_EQ(FindFormat("export", "out", "pc2"), nullptr);
  // Names are unique within a command and direction, and every row says what it is.
  std::set<std::string> seen;
  for (const FormatInfo& f : Formats()) {
    EXPECT_TRUE(std::string(f.direction) == "in" || std::string(f.direction) == "out") << f.summary;
    EXPECT_NE(std::string(f.summary), "");
    EXPECT_NE(std::string(f.example), "");
    if (*f.name) {
      EXPECT_TRUE(seen.insert(std::string(f.command) + f.direction + f.name).second) << f.name;
    }
  }
}

}  // namespace
}  // namespace mien::interop
