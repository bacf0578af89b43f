// Limits of the JSON readers: the dictionary form (dictionary/json_io.cpp: depth 64, 100000
// entries) and the timeline (compiler/timeline/timeline_json.cpp: depth 16).
#include <gtest/gtest.h>

#include "mien/timeline/timeline_json.h"
#include "mien/dictionary/json_io.h"
#include "limits/limits_test_util.h"

namespace mien::limits {
namespace {

// `levels` JSON containers, counting the outermost one: a document object whose member "x"
// holds levels - 1 nested arrays.
std::string DictionaryWithDepth(int levels) {
  return R"({"format":"mien-dictionary","version":1,"expressions":[],"x":)" + Repeat("[", levels - 1) +
         Repeat("]", levels - 1) + "}";
}

bool ImportText(InMemory& in, Dictionary& dictionary) {
  return ImportDictionaryJson(in.file, *in.diagnostics, dictionary);
}

TEST(DictionaryJsonLimits, SixtyFiveLevelsAreRead) {
  // nlohmann's callback sees depth 64 for the innermost array (65 levels with the document).
  InMemory in("deep.json", DictionaryWithDepth(65));
  Dictionary dictionary;
  EXPECT_TRUE(ImportText(in, dictionary)) << in.Messages();
  EXPECT_EQ(in.Messages(), "");
}

TEST(DictionaryJsonLimits, SixtySixLevelsAreTooDeep) {
  InMemory in("deep.json", DictionaryWithDepth(66));
  Dictionary dictionary;
  EXPECT_FALSE(ImportText(in, dictionary));
  EXPECT_EQ(in.Messages(), "1:1 E0608 nesting deeper than 64 levels\n");
}

TEST(DictionaryJsonLimits, AMillionLevelsFailFast) {
  // Copying or dumping this would overflow the stack (pitfalls.md); the reader never builds it.
  InMemory in("deep.json", DictionaryWithDepth(1000000));
  Dictionary dictionary;
  EXPECT_FALSE(ImportText(in, dictionary));
  EXPECT_EQ(in.Messages(), "1:1 E0608 nesting deeper than 64 levels\n");
}

std::string DictionaryWithEntries(size_t n) {
  std::string text = R"({"format":"mien-dictionary","version":1,"expressions":[)";
  text.reserve(text.size() + 20 * n);
  for (size_t i = 0; i < n; ++i) text += fmt::format(R"({}{{"name":"e{}"}})", i ? "," : "", i);
  return text + "]}";
}

TEST(DictionaryJsonLimits, AHundredThousandEntriesAreRead) {
  InMemory in("many.json", DictionaryWithEntries(100000));
  Dictionary dictionary;
  EXPECT_TRUE(ImportText(in, dictionary)) << in.Messages();
  EXPECT_EQ(dictionary.entries().size(), 100000u);
  ASSERT_NE(dictionary.FindByName("e99999"), nullptr);
}

TEST(DictionaryJsonLimits, OneEntryMoreIsRefused) {
  InMemory in("many.json", DictionaryWithEntries(100001));
  Dictionary dictionary;
  EXPECT_FALSE(ImportText(in, dictionary));
  EXPECT_EQ(in.Messages(), "1:1 E0007 document.expressions has 100001 entries; the limit is 100000\n");
  EXPECT_TRUE(dictionary.entries().empty());
}

// A timeline document whose track holds a member nested in `levels` - 1 arrays.
std::string TimelineWithDepth(int levels) {
  return R"({"format":"mien-timeline","version":1,"fps":10,"duration":0,"x":)" + Repeat("[", levels - 1) +
         Repeat("]", levels - 1) + R"(,"tracks":[]})";
}

TEST(TimelineJsonLimits, SeventeenLevelsAreRead) {
  Timeline timeline;
  std::string error;
  EXPECT_TRUE(TimelineFromJson(TimelineWithDepth(17), timeline, error)) << error;
}

TEST(TimelineJsonLimits, EighteenLevelsAreTooDeep) {
  Timeline timeline;
  std::string error;
  EXPECT_FALSE(TimelineFromJson(TimelineWithDepth(18), timeline, error));
  EXPECT_EQ(error, "not a timeline: nesting deeper than 16 levels");
}

TEST(TimelineJsonLimits, AMillionLevelsFailFast) {
  Timeline timeline;
  std::string error;
  EXPECT_FALSE(TimelineFromJson(TimelineWithDepth(1000000), timeline, error));
  EXPECT_EQ(error, "not a timeline: nesting deeper than 16 levels");
}

TEST(TimelineJsonLimits, FpsAndDurationBounds) {
  auto doc = [](const std::string& fps, const std::string& duration) {
    return R"({"format":"mien-timeline","version":1,"fps":)" + fps + R"(,"duration":)" + duration + R"(,"tracks":[]})";
  };
  Timeline timeline;
  std::string error;
  EXPECT_TRUE(TimelineFromJson(doc("1000", "86400"), timeline, error)) << error;
  EXPECT_FALSE(TimelineFromJson(doc("1000.001", "1"), timeline, error));
  EXPECT_EQ(error, "timeline: 'fps' must be in (0, 1000]");
  EXPECT_FALSE(TimelineFromJson(doc("10", "86400.01"), timeline, error));
  EXPECT_EQ(error, "timeline: 'duration' must be in [0, 86400] seconds");
}

// A channel without "samples" is sampled by the reader: what it may compute is bounded by the
// document's size (2^18 + 4 per byte), so a few bytes never become gigabytes (libFuzzer found 113
// bytes naming one channel for 12 hours at 1000 fps: 43 M samples, and 13 GB of OpenFace CSV).
// What a timeline file may be expanded into by `mien export` and `mien render`: a constant for
// small files, then in proportion to the file, and for render never past 2^30 points.
TEST(TimelineJsonLimits, OutputsGrowWithTheDocumentUpToTheirCaps) {
  EXPECT_EQ(ExportValueLimit(0), 4194304.0);
  EXPECT_EQ(ExportValueLimit(1000), 4194304.0 + 4000);
  EXPECT_EQ(RenderPointLimit(0), 67108864.0);
  EXPECT_EQ(RenderPointLimit(150), 67108864.0 + 2048 * 150);
  // The cap is reached at (2^30 - 2^26) / 2048 = 491,520 bytes: one byte under it still grows.
  EXPECT_EQ(RenderPointLimit(491519), 1073741824.0 - 2048);
  EXPECT_EQ(RenderPointLimit(491520), 1073741824.0);
  EXPECT_EQ(RenderPointLimit(size_t{16} << 20), 1073741824.0);
  // At 383 bytes a frame, the least that compile writes for the samples (docs/limits.md), a
  // compiled timeline may drive 700,000 vertices a frame up to the cap of 2^30 points.
  for (double frames : {1.0, 1000.0, 1500.0, 1000.0 * 1000})
    EXPECT_GE(RenderPointLimit(static_cast<size_t>(frames * 383)), std::min(frames * 700000, 1073741824.0));
}

TEST(TimelineJsonLimits, SamplesLeftToComputeAreBoundedByTheDocumentSize) {
  // `channels` channels without samples at 512 fps (frame times exact in binary) for `frames`
  // frames, padded with spaces to `size` bytes.
  auto doc = [](long long frames, int channels, size_t size) {
    std::string list;
    for (int i = 0; i < channels; ++i) list += fmt::format(R"({}{{"au":{},"curves":[]}})", i ? "," : "", i + 1);
    std::string text = fmt::format(
        R"({{"format":"mien-timeline","version":1,"fps":512,"duration":{},"tracks":[{{"channels":[{}]}}]}})",
        static_cast<double>(frames - 1) / 512.0, list);
    EXPECT_LE(text.size(), size);
    return text + std::string(size - std::min(size, text.size()), ' ');
  };
  Timeline timeline;
  std::string error;
  for (int channels : {1, 2, 3, 7}) {
    SCOPED_TRACE(channels);
    const size_t size = 300;
    const long long limit = (1 << 18) + 4 * 300;
    ASSERT_EQ(ComputedSampleLimit(size), limit);
    const long long frames = limit / channels;  // The most frames within the limit.
    EXPECT_TRUE(TimelineFromJson(doc(frames, channels, size), timeline, error)) << error;
    EXPECT_EQ(timeline.frame_count(), frames);
    EXPECT_FALSE(TimelineFromJson(doc(frames + 1, channels, size), timeline, error));
    EXPECT_EQ(error,
              fmt::format("timeline: {} frames x {} channels without 'samples' is more than the {} samples a "
                          "document of 300 bytes may leave to be computed (2^18 + 4 per byte); write their samples",
                          frames + 1, channels, limit));
    // The bound grows with the document: the same timeline `channels` bytes longer reads.
    EXPECT_TRUE(TimelineFromJson(doc(frames + 1, channels, size + static_cast<size_t>(channels)), timeline, error))
        << error;
  }
  // The 12-hour document the fuzzer found is refused before any sample is made.
  const std::string found =
      R"({"format":"mien-timeline","version":1,"fps":1000,"duration":43200,"tracks":[{"channels":[{"au":1,"curves":[]}]}]})";
  EXPECT_FALSE(TimelineFromJson(found, timeline, error));
  EXPECT_EQ(error.substr(0, 59), "timeline: 43200001 frames x 1 channels without 'samples' is");
}

// An entry's timing is bounded as in a .mien definition: [0, 3600] s; past it, refused at the
// entry before the compiler plans samples for it (1e6 s once asked for gigabytes).
TEST(DictionaryJsonLimits, TimingIsAtMostAnHour) {
  auto entry = [](const std::string& field, const std::string& value) {
    std::string timing = R"("timing":{"onset":0.2,"apex":1.0,"offset":0.3})";
    if (field != "max_hold") timing.replace(timing.find(field) + field.size() + 2, 3, value);
    std::string hold = field == "max_hold" ? R"(,"max_hold":)" + value : "";
    return R"({"format":"mien-dictionary","version":1,"expressions":[{"name":"x","aus":[{"au":12}],)" + timing + hold +
           "}]}";
  };
  for (const std::string field : {"onset", "apex", "offset", "max_hold"}) {
    SCOPED_TRACE(field);
    {
      InMemory in("d.json", entry(field, "3600"));
      Dictionary dictionary;
      EXPECT_TRUE(ImportText(in, dictionary)) << in.Messages();
    }
    for (const std::string value : {"3600.5", "1e6", "1e308", "-1"}) {
      InMemory in("d.json", entry(field, value));
      Dictionary dictionary;
      EXPECT_FALSE(ImportText(in, dictionary)) << value;
      EXPECT_NE(in.Messages().find("must be a duration between 0 and 3600 seconds"), std::string::npos)
          << value << ": " << in.Messages();
    }
  }
}

}  // namespace
}  // namespace mien::limits
