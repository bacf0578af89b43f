#include "mien/interop/diff.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mien/interop/import.h"
#include "mien/interop/openface.h"
#include "mien/timeline/timeline_json.h"
#include "interop_test_util.h"

namespace mien::interop {
namespace {

Timeline Constant(double fps, double duration, int au, Side side, double value) {
  Timeline t;
  t.fps = fps;
  t.duration = duration;
  t.tracks.emplace_back();
  t.tracks[0].channels.push_back(testing::MakeChannel(au, side, {{0, value}, {duration, value}}));
  SampleTimeline(t);
  return t;
}

TEST(Diff, IdenticalTimelinesHaveZeroError) {
  Timeline t = testing::SampleTimeline30();
  TimelineDiff d = DiffTimelines(t, 0, t, 0);
  EXPECT_EQ(d.frames, 61);
  EXPECT_EQ(d.channels.size(), t.tracks[0].channels.size());
  EXPECT_EQ(d.rms, 0);
  EXPECT_EQ(d.max_abs, 0);
}

TEST(Diff, ConstantOffsetAndChannelsInOnlyOneSide) {
  Timeline a = Constant(30, 1, 12, Side::Left, 0.5);
  Timeline b = Constant(60, 1, 12, Side::Left, 0.3);
  b.tracks[0].channels.push_back(testing::MakeChannel(26, Side::None, {{0, 0.4}, {1, 0.4}}));
  TimelineDiff d = DiffTimelines(a, 0, b, 0);
  EXPECT_EQ(d.fps, 60);     // the finer rate
  EXPECT_EQ(d.frames, 61);  // 0 .. 1 s at 60 fps
  ASSERT_EQ(d.channels.size(), 2u);
  EXPECT_EQ(d.channels[0].name, "AU12_L");
  EXPECT_NEAR(d.channels[0].rms, 0.2, 1e-12);
  EXPECT_NEAR(d.channels[0].max_abs, 0.2, 1e-12);
  EXPECT_EQ(d.channels[1].name, "AU26");
  EXPECT_FALSE(d.channels[1].in_a);
  EXPECT_NEAR(d.channels[1].rms, 0.4, 1e-12);
  EXPECT_NEAR(d.rms, std::sqrt((0.04 + 0.16) / 2), 1e-12);
  EXPECT_NEAR(d.max_abs, 0.4, 1e-12);
  EXPECT_EQ(FormatDiffTable(d),
            "61 frames at 60 fps\n"
            "channel          rms       max  in\n"
            "AU12_L      0.200000  0.200000  both\n"
            "AU26        0.400000  0.400000  B only\n"
            "speech             -         -  no speech in either timeline\n"
            "expression  0.316228  0.400000  2 channels\n"
            "overall     0.316228  0.400000  2 channels\n");
  EXPECT_EQ(FormatDiffCsv(d),
            "channel,rms,max_abs,in_a,in_b\nAU12_L,0.200000,0.200000,1,1\n"
            "AU26,0.400000,0.400000,0,1\nspeech,,,1,1\nexpression,0.316228,0.400000,1,1\n"
            "overall,0.316228,0.400000,1,1\n");
}

// An AU one timeline has without a side and the other by side is compared side by side: an
// unsided 0.5 against L 0.5 and R 0.2 is 0 on the left and 0.3 on the right, in either order;
// where both have the unsided channel, or neither has sides, nothing is split.
TEST(Diff, UnsidedAgainstSidedIsComparedOnEachSide) {
  Timeline unsided = Constant(30, 1, 16, Side::None, 0.5);
  Timeline sided = Constant(30, 1, 16, Side::Left, 0.5);
  sided.tracks[0].channels.push_back(testing::MakeChannel(16, Side::Right, {{0, 0.2}, {1, 0.2}}));
  for (bool unsided_first : {true, false}) {
    SCOPED_TRACE(unsided_first);
    TimelineDiff d = unsided_first ? DiffTimelines(unsided, 0, sided, 0) : DiffTimelines(sided, 0, unsided, 0);
    ASSERT_EQ(d.channels.size(), 2u);
    EXPECT_EQ(d.channels[0].name, "AU16_L");
    EXPECT_TRUE(d.channels[0].in_a && d.channels[0].in_b);
    EXPECT_NEAR(d.channels[0].rms, 0, 1e-12);
    EXPECT_EQ(d.channels[1].name, "AU16_R");
    EXPECT_TRUE(d.channels[1].in_a && d.channels[1].in_b);
    EXPECT_NEAR(d.channels[1].max_abs, 0.3, 1e-12);
  }
  Timeline both = sided;
  both.tracks[0].channels.push_back(testing::MakeChannel(16, Side::None, {{0, 0.5}, {1, 0.5}}));
  TimelineDiff d = DiffTimelines(unsided, 0, both, 0);
  ASSERT_EQ(d.channels.size(), 3u);  // AU16 both, AU16_L and AU16_R in B only.
  EXPECT_EQ(d.channels[0].name, "AU16");
  EXPECT_NEAR(d.channels[0].rms, 0, 1e-12);
  EXPECT_FALSE(d.channels[1].in_a);
}

// The speech's part of the error and the expressions': A speaks from 0.3 to 0.7 s (its rest
// viseme's weight is 0 there, 1 elsewhere) with its jaw (AU26) at 0.6, and smiles at 0.5 all along;
// B, a capture, smiles at 0.3 and its jaw never moves. The jaw's error while A speaks is the
// speech's (5 frames of 0.6); the smile's, and the jaw's in silence, the expressions' (11 + 6).
TEST(Diff, SpeechAndExpressionsAreScoredApart) {
  Timeline a = Constant(10, 1, 12, Side::Left, 0.5);
  a.tracks[0].speech.push_back(testing::MakeChannel(26, Side::None, {{0, 0.6}, {1, 0.6}}, -1));
  a.tracks[0].visemes.push_back({"sil", {{0, 1}, {0.22, 1}, {0.28, 0}, {0.72, 0}, {0.78, 1}, {1, 1}}});
  a.tracks[0].visemes.push_back({"aa", {{0, 0}, {0.22, 0}, {0.28, 1}, {0.72, 1}, {0.78, 0}, {1, 0}}});
  Timeline b = Constant(10, 1, 12, Side::Left, 0.3);
  const double expression_rms = std::sqrt(11 * 0.04 / 17);
  for (bool a_first : {true, false}) {
    SCOPED_TRACE(a_first);
    TimelineDiff d = a_first ? DiffTimelines(a, 0, b, 0) : DiffTimelines(b, 0, a, 0);
    EXPECT_EQ(d.speech_from, a_first ? 'A' : 'B');
    EXPECT_EQ(d.speaking_frames, 5);
    EXPECT_EQ(d.speech.samples, 5);
    EXPECT_EQ(d.speech.channels, 1);
    EXPECT_NEAR(d.speech.rms, 0.6, 1e-12);
    EXPECT_NEAR(d.speech.max_abs, 0.6, 1e-12);
    EXPECT_EQ(d.expression.samples, 17);
    EXPECT_EQ(d.expression.channels, 2);
    EXPECT_NEAR(d.expression.rms, expression_rms, 1e-12);
    EXPECT_NEAR(d.expression.max_abs, 0.2, 1e-12);
    // The parts together are the whole.
    EXPECT_NEAR(d.rms * d.rms * 22, 5 * 0.36 + 17 * expression_rms * expression_rms, 1e-12);
  }
  TimelineDiff d = DiffTimelines(a, 0, b, 0);
  EXPECT_EQ(FormatDiffTable(d),
            "11 frames at 10 fps\n"
            "channel          rms       max  in\n"
            "AU12_L      0.200000  0.200000  both\n"
            "AU26        0.404520  0.600000  A only\n"
            "speech      0.600000  0.600000  1 channel while A's speech owns the mouth (5 of 11 frames)\n"
            "expression  0.160880  0.200000  2 channels, the rest of the time\n"
            "overall     0.319090  0.600000  2 channels\n");
  // Neither timeline speaks: all of the error is the expressions'.
  d = DiffTimelines(b, 0, b, 0);
  EXPECT_EQ(d.speech_from, 0);
  EXPECT_EQ(d.speech.samples, 0);
  EXPECT_EQ(d.expression.samples, 11);
  EXPECT_EQ(FormatDiffTable(d),
            "11 frames at 10 fps\n"
            "channel          rms       max  in\n"
            "AU12_L      0.000000  0.000000  both\n"
            "speech             -         -  no speech in either timeline\n"
            "expression  0.000000  0.000000  1 channel\n"
            "overall     0.000000  0.000000  1 channel\n");
  EXPECT_EQ(FormatDiffCsv(d),
            "channel,rms,max_abs,in_a,in_b\nAU12_L,0.000000,0.000000,1,1\nspeech,,,1,1\n"
            "expression,0.000000,0.000000,1,1\noverall,0.000000,0.000000,1,1\n");
}

TEST(Diff, LongerTimelineCountsAbsentTailAsZero) {
  Timeline a = Constant(10, 1, 12, Side::Left, 1);
  Timeline b = Constant(10, 1, 12, Side::Left, 1);
  b.duration = 1.9;  // 10 more frames where A's curve has ended (0) and B's too
  TimelineDiff d = DiffTimelines(a, 0, b, 0);
  EXPECT_EQ(d.frames, 20);
  EXPECT_EQ(d.max_abs, 0);
}

TEST(ImportAny, DetectsEachFormatByContent) {
  EXPECT_EQ(DetectInputFormat("  {\"format\": \"mien-timeline\"}"), InputFormat::TimelineJson);
  EXPECT_EQ(DetectInputFormat("frame, face_id, timestamp, confidence, success, AU01_r\n"), InputFormat::OpenFace);
  EXPECT_EQ(DetectInputFormat("# note\nTimecode,BlendShapeCount,EyeBlinkLeft\n"), InputFormat::LiveLink);
  EXPECT_EQ(DetectInputFormat("a,b\n1,2\n"), InputFormat::Unknown);
}

// A timeline against its own OpenFace export: the sided AUs OpenFace merges show up as the only
// error (AU2_R gains AU2_L's brow raise), everything else is within the 1e-3 precision (2 decimals of OpenFace's 0-5
// scale).
TEST(ImportAny, OpenFaceExportDiffsAgainstTheSourceTimeline) {
  Timeline t = testing::SampleTimeline30();
  SourceManager sources;
  Diagnostics diags(sources);
  FileId json = sources.Add("t.json", TimelineToJson(t));
  FileId csv = sources.Add("t.csv", ExportOpenFaceCsv(t, 0));
  std::optional<Timeline> a = ImportAnyTimeline(json, ArkitMapping{}, diags);
  std::optional<Timeline> b = ImportAnyTimeline(csv, ArkitMapping{}, diags);
  ASSERT_TRUE(a && b) << testing::Messages(diags);
  TimelineDiff d = DiffTimelines(*a, 0, *b, 0);
  for (const ChannelError& e : d.channels) {
    if (e.name == "AU2_R") EXPECT_NEAR(e.max_abs, 0.5, 1e-3);
    else if (e.in_a) EXPECT_LE(e.max_abs, 1e-3 + 1e-12) << e.name;
    else EXPECT_LE(e.max_abs, 0.0) << e.name;  // AUs OpenFace has but the timeline lacks stay 0
  }
}

TEST(ImportAny, UnknownContentAndTrackLookup) {
  SourceManager sources;
  Diagnostics diags(sources);
  EXPECT_FALSE(ImportAnyTimeline(sources.Add("x.txt", "hello\n"), ArkitMapping{}, diags));
  EXPECT_EQ(testing::Messages(diags),
            "x.txt: not one of the formats mien diff reads (timeline JSON, OpenFace 2.x CSV capture, Live Link Face "
            "CSV capture, ARKit weights CSV)\n");
  Timeline t = testing::SampleTimeline30();
  t.tracks.push_back(t.tracks[0]);
  t.tracks[1].speaker = "bo";
  EXPECT_EQ(FindTrack(t, ""), 0);
  EXPECT_EQ(FindTrack(t, "bo"), 1);
  EXPECT_EQ(FindTrack(t, "1"), 1);
  EXPECT_EQ(FindTrack(t, "2"), -1);
  EXPECT_EQ(FindTrack(t, "carl"), -1);
}

}  // namespace
}  // namespace mien::interop
