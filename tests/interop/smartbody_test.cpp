#include "mien/interop/smartbody.h"

#include <gtest/gtest.h>

#include "interop_test_util.h"

namespace mien::interop {
namespace {

// A 1 s track at 10 fps: silence, then PP (a closure) from 0.3 to 0.5 s, then aa to 0.8 s.
Timeline Spoken() {
  Timeline t;
  t.fps = 10;
  t.duration = 1;
  t.tracks.emplace_back();
  Track& track = t.tracks[0];
  track.words = {{"map", 0.3, 0.8}};
  track.visemes = {{"sil", {{0, 1}, {0.2, 1}, {0.3, 0}, {0.8, 0}, {0.9, 1}, {1, 1}}},
                   {"PP", {{0, 0}, {0.2, 0}, {0.3, 1}, {0.4, 1}, {0.5, 0.2}, {0.6, 0}, {1, 0}}},
                   {"aa", {{0, 0}, {0.4, 0}, {0.5, 0.8}, {0.7, 0.9}, {0.8, 0}, {1, 0}}}};
  return t;
}

TEST(SmartBody, LipsAreTheHeaviestVisemePerFrameMergedIntoContiguousStretches) {
  std::vector<LipsSegment> lips = LipsSegments(Spoken(), 0);
  ASSERT_EQ(lips.size(), 4u);
  const char* names[] = {"sil", "PP", "aa", "sil"};
  const double starts[] = {0, 0.3, 0.5, 0.8}, ends[] = {0.3, 0.5, 0.8, 1};
  for (size_t i = 0; i < lips.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(lips[i].viseme, names[i]);
    EXPECT_NEAR(lips[i].start, starts[i], 1e-12);
    EXPECT_NEAR(lips[i].end, ends[i], 1e-12);
  }
  EXPECT_EQ(lips[1].articulation, 1);             // the closure's full weight at 0.3 and 0.4 s
  EXPECT_NEAR(lips[2].articulation, 0.9, 1e-12);  // aa's largest weight, at 0.7 s
  // Without visemes there are no lips.
  Timeline quiet = Spoken();
  quiet.tracks[0].visemes.clear();
  EXPECT_TRUE(LipsSegments(quiet, 0).empty());
}

TEST(SmartBody, TheFileNamesVisemesTheCharactersWayAndEscapesText) {
  Timeline t = Spoken();
  t.tracks[0].words = {{"R&D", 0.3, 0.8}};
  SmartBodyVisemeNames names;
  names.names = {{"sil", "_"}, {"PP", "BMP"}};
  EXPECT_EQ(UnnamedVisemes(t.tracks[0], names), std::vector<std::string>{"aa"});
  EXPECT_EQ(ExportSmartBodySpeech(t, 0, names, "a\"b.wav"),
            "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<bml>\n"
            "    <speech id=\"sp1\" start=\"0\" end=\"1\">\n        <text>\n"
            "            <sync id=\"T0\" time=\"0.3\" />R&amp;D\n"
            "            <sync id=\"T1\" time=\"0.8\" />\n"
            "        </text>\n"
            "        <description level=\"1\" type=\"audio/x-wav\">\n"
            "            <file ref=\"a&quot;b.wav\" />\n"
            "        </description>\n    </speech>\n"
            "    <lips viseme=\"_\" articulation=\"1\" start=\"0\" ready=\"0\" relax=\"0.3\" end=\"0.3\" />\n"
            "    <lips viseme=\"BMP\" articulation=\"1\" start=\"0.3\" ready=\"0.3\" relax=\"0.5\" end=\"0.5\" />\n"
            "    <lips viseme=\"aa\" articulation=\"0.9\" start=\"0.5\" ready=\"0.5\" relax=\"0.8\" end=\"0.8\" />\n"
            "    <lips viseme=\"_\" articulation=\"1\" start=\"0.8\" ready=\"0.8\" relax=\"1\" end=\"1\" />\n"
            "</bml>\n");
}

}  // namespace
}  // namespace mien::interop
