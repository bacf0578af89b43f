// Speech on the face (issue 18): the compiler's speech channels, the switches that turn them off,
// the viseme table's errors, the timeline JSON's version 2, and the one combination rule of
// speech and expressions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "mien/timeline/timeline_json.h"
#include "mien/timing/visemes.h"
#include "support/compile_helpers.h"

namespace fs = std::filesystem;

namespace mien {
namespace {

const Channel* Speech(const Track& track, int au) {
  for (const Channel& c : track.speech)
    if (c.au == au) return &c;
  return nullptr;
}

const VisemeCurve* Viseme(const Track& track, const std::string& name) {
  for (const VisemeCurve& v : track.visemes)
    if (v.viseme == name) return &v;
  return nullptr;
}

double Weight(const VisemeCurve& v, double t) { return EvaluateCurve(Curve{-1, v.keys}, t); }

// Frame times where a viseme has all the weight: the middles of its phones (closure windows).
std::vector<double> FullFrames(const Timeline& timeline, const Track& track, const std::string& viseme) {
  std::vector<double> out;
  const VisemeCurve* v = Viseme(track, viseme);
  if (!v) return out;
  for (int f = 0; f < timeline.frame_count(); ++f)
    if (Weight(*v, f / timeline.fps) > 1 - 1e-12) out.push_back(f / timeline.fps);
  return out;
}

// Number of separate runs of frames in `times` (one per phone).
int Runs(const std::vector<double>& times, double fps) {
  int runs = 0;
  for (size_t i = 0; i < times.size(); ++i) runs += i == 0 || times[i] - times[i - 1] > 1.5 / fps;
  return runs;
}

TEST(SpeechChannels, EveryTrackThatSpeaksGetsItsMouth) {
  test::Compiled c = test::CompileString("@fps 100\nMama made a map.\n");
  ASSERT_EQ(c.Codes(), "");
  const Timeline& tl = c.result.timeline;
  ASSERT_EQ(tl.tracks.size(), 1u);
  const Track& track = tl.tracks[0];
  std::string aus;
  for (const Channel& ch : track.speech) aus += std::to_string(ch.au) + " ";
  EXPECT_EQ(aus, "10 16 18 20 22 24 25 26 27 28 ");  // The AU columns of stdlib/visemes.csv.
  ASSERT_EQ(track.visemes.size(), 15u);
  EXPECT_EQ(track.visemes[0].viseme, "sil");
  EXPECT_TRUE(track.channels.empty());  // No expression: the speech is kept apart.
  // The text model's letter phones: M AE M AE | M AE D | AE | M AE P: five bilabials, each shut.
  std::vector<double> closed = FullFrames(tl, track, "PP");
  EXPECT_EQ(Runs(closed, tl.fps), 5);
  for (double t : closed) {
    EXPECT_EQ(EvaluateChannel(*Speech(track, 25), t, Blend::Max), 0) << t;
    EXPECT_EQ(EvaluateChannel(*Speech(track, 26), t, Blend::Max), 0) << t;
  }
  // The jaw opens on the vowels: somewhere in "mama" AU26 passes 0.4.
  double most = 0;
  for (int f = 0; f < tl.frame_count(); ++f)
    if (f / tl.fps < track.words[0].end)
      most = std::max(most, EvaluateChannel(*Speech(track, 26), f / tl.fps, Blend::Max));
  EXPECT_GT(most, 0.4);
}

TEST(SpeechChannels, TwoSpeakersEachGetTheirOwnWordsPhones) {
  test::Compiled c = test::CompileString("@fps 50\nANNA: Mama.\n\nBOB: Hello.\n");
  ASSERT_EQ(c.Codes(), "");
  const Timeline& tl = c.result.timeline;
  ASSERT_EQ(tl.tracks.size(), 2u);
  // Anna's mouth is shut on her m's and at rest while Bob speaks; Bob's has no bilabial at all.
  EXPECT_EQ(Runs(FullFrames(tl, tl.tracks[0], "PP"), tl.fps), 2);
  EXPECT_TRUE(FullFrames(tl, tl.tracks[1], "PP").empty());
  const TimedWord& hello = tl.tracks[1].words[0];
  // Within the thinning tolerance of the speech keys (SpeechKeys below).
  EXPECT_NEAR(Weight(*Viseme(tl.tracks[0], "sil"), 0.5 * (hello.start + hello.end)), 1, kSpeechKeyTolerance);
}

TEST(SpeechChannels, TheSettingAndTheOptionTurnThemOff) {
  test::Compiled off = test::CompileString("@set speech.visemes off\nMama made a map.\n");
  ASSERT_EQ(off.Codes(), "");
  EXPECT_TRUE(off.result.timeline.tracks[0].speech.empty());
  EXPECT_TRUE(off.result.timeline.tracks[0].visemes.empty());
  test::Compiled on = test::CompileString("@set speech.visemes on\nMama.\n");
  EXPECT_FALSE(on.result.timeline.tracks[0].speech.empty());
  test::Compiled bad = test::CompileString("@set speech.visemes maybe\nMama.\n");
  EXPECT_EQ(bad.Codes(), "E0302");
  EXPECT_NE(bad.Text().find("speech.visemes is on or off"), std::string::npos) << bad.Text();

  SourceManager sources;
  Diagnostics diagnostics(sources);
  CompileOptions options;
  options.search.stdlib_dir = test::StdlibDir();
  options.find_project = false;
  options.visemes = false;  // --no-visemes
  CompileResult r = CompileText("t.mien", "Mama made a map.\n", options, sources, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors());
  EXPECT_TRUE(r.timeline.tracks[0].speech.empty());
}

TEST(SpeechChannels, ABrokenTableIsALocatedError) {
  fs::path dir = fs::temp_directory_path() / "mien_speech_broken_stdlib";
  fs::remove_all(dir);
  fs::copy(test::StdlibDir(), dir, fs::copy_options::recursive);
  {
    std::ofstream out(dir / "viseme_phones.csv", std::ios::binary);
    out << "# a broken copy\nalphabet,phone,viseme\narpabet,M,PP\narpabet,AE,wide\n";
  }
  SourceManager sources;
  Diagnostics diagnostics(sources);
  CompileOptions options;
  options.search.stdlib_dir = dir.string();
  options.find_project = false;
  CompileText("t.mien", "Mama.\n", options, sources, diagnostics);
  ASSERT_EQ(diagnostics.all().size(), 1u);
  const Diagnostic& d = diagnostics.all()[0];
  EXPECT_EQ(d.kind, DiagKind::VisemeTableError);
  EXPECT_EQ(d.message, "'wide' is not a viseme of " + (dir / "visemes.csv").string());
  LineColumn at = sources.file(d.range.file).Locate(d.range.begin);
  EXPECT_EQ(at.line, 4);
  EXPECT_EQ(at.column, 12);
  fs::remove_all(dir);
}

// The rule: the speech owns the AUs it drives while it speaks; a smile keeps the corners; the
// lips close on a bilabial even under an expression that opens the mouth.
TEST(CombineSpeech, SmileKeepsTheCornersAndBilabialsCloseOverAnOpenMouth) {
  test::Compiled c = test::CompileString("@fps 100\n{AU12+AU27: Mama made a map.}\n");
  ASSERT_EQ(c.Codes(), "W0511") << c.Text();  // The open mouth meets the bilabials (SpeechRules).
  const Timeline& tl = c.result.timeline;
  const Track& track = tl.tracks[0];
  std::vector<double> closed = FullFrames(tl, track, "PP");
  ASSERT_EQ(Runs(closed, tl.fps), 5);
  Timeline storage;
  const Timeline& shown = CombineSpeech(tl, storage);
  ASSERT_EQ(&shown, &storage);
  EXPECT_TRUE(shown.tracks[0].speech.empty());
  std::vector<double> scratch;
  auto shown_value = [&](int au, Side side, double t) {
    const Channel* ch = shown.tracks[0].Find(au, side);
    EXPECT_NE(ch, nullptr) << au;
    return ch ? SampledValues(shown, *ch, scratch)[static_cast<size_t>(std::lround(t * shown.fps))] : -1.0;
  };
  // AU12 is bilateral: the compiler writes it as AU12_L and AU12_R.
  ASSERT_NE(track.Find(12, Side::Left), nullptr);
  ASSERT_NE(track.Find(27, Side::None), nullptr);
  const double apex = 0.5 * (track.words[1].start + track.words[1].end);
  const double expression_au12 = EvaluateChannel(*track.Find(12, Side::Left), apex, tl.blend);
  ASSERT_GT(expression_au12, 0.9);
  for (double t : closed) {
    SCOPED_TRACE(t);
    // The smile is the expression's alone: unchanged by the speech.
    EXPECT_DOUBLE_EQ(shown_value(12, Side::Left, t), EvaluateChannel(*track.Find(12, Side::Left), t, tl.blend));
    // The open mouth yields: lips and jaw shut at each bilabial.
    if (EvaluateChannel(*track.Find(27, Side::None), t, tl.blend) > 0.5) {
      EXPECT_EQ(shown_value(27, Side::None, t), 0);
      EXPECT_EQ(shown_value(26, Side::None, t), 0);
      EXPECT_EQ(shown_value(25, Side::None, t), 0);
    }
  }
  // In silence the expression shows as written: 0.15 s before the first phone the speech's
  // activity is the first phone's dominance there, below 1e-5, plus the thinning of the rest
  // viseme's keys (at most kSpeechKeyTolerance).
  EXPECT_NEAR(CombinedValue(track, 27, Side::None, 0.05, tl.blend),
              EvaluateChannel(*track.Find(27, Side::None), 0.05, tl.blend), 1e-5 + kSpeechKeyTolerance);
  // The point rule, CombinedValue, agrees with the sampled one at every frame.
  for (int f = 0; f < tl.frame_count(); f += 7)
    EXPECT_NEAR(shown_value(26, Side::None, f / tl.fps), CombinedValue(track, 26, Side::None, f / tl.fps, tl.blend),
                1e-9)
        << f;
}

TEST(CombineSpeech, WithoutSpeechTheTimelineIsItself) {
  test::Compiled c = test::CompileString("@set speech.visemes off\n[smile] Hi.\n");
  Timeline storage;
  EXPECT_EQ(&CombineSpeech(c.result.timeline, storage), &c.result.timeline);
}

TEST(TimelineJson, VersionTwoRoundTripsTheSpeechAndVersionOneStillReads) {
  test::Compiled c = test::CompileString("@fps 20\n[smile] Mama.\n");
  const Timeline& tl = c.result.timeline;
  std::string json = TimelineToJson(tl);
  EXPECT_NE(json.find("\"version\": 2"), std::string::npos);
  Timeline back;
  std::string error;
  ASSERT_TRUE(TimelineFromJson(json, back, error)) << error;
  ASSERT_EQ(back.tracks[0].speech.size(), tl.tracks[0].speech.size());
  ASSERT_EQ(back.tracks[0].visemes.size(), 15u);
  EXPECT_EQ(TimelineToJson(back), json);
  // A version 1 document: the same text without the speech members reads, without speech.
  Timeline v1 = tl;
  for (Track& t : v1.tracks) {
    t.speech.clear();
    t.visemes.clear();
  }
  std::string old = TimelineToJson(v1);
  old.replace(old.find("\"version\": 2"), 12, "\"version\": 1");
  for (const char* member : {"\"speech\": [],", "\"visemes\": [],"}) {
    size_t at = old.find(member);
    ASSERT_NE(at, std::string::npos) << member;
    old.erase(at, std::string(member).size());
  }
  Timeline read_v1;
  ASSERT_TRUE(TimelineFromJson(old, read_v1, error)) << error;
  EXPECT_TRUE(read_v1.tracks[0].speech.empty());
  EXPECT_EQ(read_v1.tracks[0].channels.size(), tl.tracks[0].channels.size());
  // Version 2 requires them, and speech channels have no side.
  std::string sided = json;
  size_t speech_at = sided.find("\"speech\": [");
  size_t side_at = sided.find("\"side\": \"\"", speech_at);
  sided.replace(side_at, 10, "\"side\": \"L\"");
  EXPECT_FALSE(TimelineFromJson(sided, back, error));
  EXPECT_EQ(error, "tracks[0]: speech channels have no side");
}

// The speech channels hold thinned keys (SimplifyKeys): for a class of sentences (bilabial-rich,
// rounded, open, none at all; 25, 30 and 100 fps) every channel and viseme weight is within
// kSpeechKeyTolerance of the dense coarticulated curve at every frame, each lip closure keeps its
// exact keys, and the keys are far fewer than the frames. The dense reference is the same
// coarticulation of the same phones (the text model's letter phones over the compiled words).
TEST(SpeechKeys, ThinnedWithinTheToleranceAndClosuresExact) {
  VisemeTable table;
  VisemeTableError table_error;
  ASSERT_TRUE(LoadVisemeTable(test::StdlibDir(), table, table_error)) << table_error.message;
  const int pp = table.Find("PP"), sil = table.Find("sil");
  ASSERT_GE(pp, 0);
  size_t keys = 0, frames_total = 0;
  for (const char* sentence :
       {"Mama made a map.", "Peter Piper picked a peck of pickled peppers.", "Bob, maybe by the bay, be brave.",
        "Soon you will choose the blue shoes.", "Ah, father, what a large hall!", "Nice to see a kitten at sea."}) {
    for (int fps : {25, 30, 100}) {
      SCOPED_TRACE(std::string(sentence) + " at " + std::to_string(fps) + " fps");
      test::Compiled c = test::CompileString("@fps " + std::to_string(fps) + "\n" + sentence + "\n");
      ASSERT_EQ(c.Codes(), "") << c.Text();
      const Timeline& tl = c.result.timeline;
      const Track& track = tl.tracks.at(0);
      std::vector<TimedPhone> phones;
      for (size_t k = 0; k < track.words.size(); ++k) {
        std::vector<TimedPhone> spread = SpreadPhones(LetterPhones(track.words[k].text), track.words[k].start,
                                                      track.words[k].end, static_cast<int>(k));
        phones.insert(phones.end(), spread.begin(), spread.end());
      }
      MouthCurves dense =
          Coarticulate(table, MakeVisemeSegments(table, phones, kPhonesArpabet, tl.duration), tl.duration, tl.fps);
      const int frames = tl.frame_count();
      ASSERT_EQ(dense.weights.at(0).size(), static_cast<size_t>(frames));
      frames_total += static_cast<size_t>(frames) * (track.speech.size() + track.visemes.size());
      std::vector<double> scratch;
      for (const Channel& ch : track.speech) {
        const size_t p = static_cast<size_t>(
            std::find(table.parameters.begin(), table.parameters.end(), "AU" + std::to_string(ch.au)) -
            table.parameters.begin());
        ASSERT_LT(p, table.parameters.size());
        keys += ch.curves.at(0).keys.size();
        for (int f = 0; f < frames; ++f) {
          const double thinned = EvaluateChannel(ch, f / tl.fps, Blend::Max);
          EXPECT_LE(std::abs(thinned - dense.parameters[p][static_cast<size_t>(f)]), kSpeechKeyTolerance)
              << ch.Name() << " frame " << f;
          EXPECT_EQ(ch.samples.at(static_cast<size_t>(f)), thinned);  // Samples are the curve's values.
          if (dense.weights[static_cast<size_t>(pp)][static_cast<size_t>(f)] >= 1 - 1e-12)
            EXPECT_EQ(thinned, dense.parameters[p][static_cast<size_t>(f)]) << ch.Name() << " closed at frame " << f;
        }
      }
      ASSERT_EQ(track.visemes.size(), table.visemes.size());
      for (size_t v = 0; v < track.visemes.size(); ++v) {
        keys += track.visemes[v].keys.size();
        for (int f = 0; f < frames; ++f) {
          const double thinned = Weight(track.visemes[v], f / tl.fps);
          EXPECT_LE(std::abs(thinned - dense.weights[v][static_cast<size_t>(f)]), kSpeechKeyTolerance)
              << track.visemes[v].viseme << " frame " << f;
        }
      }
      // Each closure's flat top: its first and last frame are keys at their exact times, and over
      // all of it PP has all the weight and the rest viseme none, so the speech owns the mouth.
      for (int f = 0; f < frames; ++f) {
        if (dense.weights[static_cast<size_t>(pp)][static_cast<size_t>(f)] < 1 - 1e-12) continue;
        EXPECT_EQ(Weight(track.visemes[static_cast<size_t>(pp)], f / tl.fps), 1) << f;
        EXPECT_EQ(Weight(track.visemes[static_cast<size_t>(sil)], f / tl.fps), 0) << f;
        EXPECT_EQ(SpeechActivity(track, f / tl.fps), 1) << f;
        const bool end = f == 0 || f + 1 == frames ||
                         dense.weights[static_cast<size_t>(pp)][static_cast<size_t>(f - 1)] < 1 - 1e-12 ||
                         dense.weights[static_cast<size_t>(pp)][static_cast<size_t>(f + 1)] < 1 - 1e-12;
        if (!end) continue;
        const std::vector<Key>& k = track.visemes[static_cast<size_t>(pp)].keys;
        EXPECT_TRUE(std::any_of(k.begin(), k.end(), [&](const Key& key) { return key.time == f / tl.fps; })) << f;
      }
    }
  }
  // Measured: 13,876 keys for the 47,500 frame values of this class (0.29); the channels had a key
  // per frame where the value changed.
  EXPECT_LT(static_cast<double>(keys), 0.4 * static_cast<double>(frames_total)) << keys << " of " << frames_total;
}

// W0510 / W0511 at the emblem, with the words and bilabials they name; silent without visemes and
// for the cases that do not hold the mouth against the speech.
TEST(SpeechRules, MouthExpressionsThatFightTheSpeechAreFlaggedAtTheEmblem) {
  test::Compiled pressed = test::CompileString("Hello.\n{AU24: Please do not say that.}\n");
  EXPECT_EQ(pressed.Codes(), "W0510");
  ASSERT_EQ(pressed.diagnostics->all().size(), 1u);
  const Diagnostic& d = pressed.diagnostics->all()[0];
  EXPECT_EQ(d.message,
            "'AU24' keeps the lips pressed (AU24 at 1.00) over 5 spoken words, 'Please' to 'that'; the visemes own "
            "AU24 while the face speaks, so it shows only in the pauses");
  LineColumn at = pressed.sources->file(d.range.file).Locate(d.range.begin);
  EXPECT_EQ(at.line, 2);
  EXPECT_EQ(at.column, 1);
  // AU23 is not a speech AU: it fights the visemes.
  test::Compiled tight = test::CompileString("{AU23: Please do not say that.}\n");
  ASSERT_EQ(tight.Codes(), "W0510");
  EXPECT_NE(tight.Text().find("AU23 stays on while the visemes open and close the mouth"), std::string::npos)
      << tight.Text();

  test::Compiled open = test::CompileString("{AU27: Mama made a map.}\n");
  EXPECT_EQ(open.Codes(), "W0511");
  EXPECT_NE(open.Text().find("over 5 bilabials (/p b m/), the first at"), std::string::npos) << open.Text();

  // The jaw dropped fully over a bilabial is a fight; dropped less, or lips only parted (AU25),
  // is how laughing or smiling speech looks, and the closure for /m/ shows no fight.
  EXPECT_EQ(test::CompileString("{AU26: Mama made a map.}\n").Codes(), "W0511");
  EXPECT_EQ(test::CompileString("{AU26D: Mama made a map.}\n").Codes(), "");
  EXPECT_EQ(test::CompileString("{AU25: Mama made a map.}\n").Codes(), "");
  EXPECT_EQ(test::CompileString("{laughter: Mama made a map.}\n").Codes(), "N0507");  // Its usual predecessor.
  EXPECT_EQ(test::CompileString("Well, {AU24: fine}, so it goes.\n{AU26: Oh, how odd.}\n").Codes(), "");
  EXPECT_EQ(test::CompileString("@set speech.visemes off\n{AU27: Mama made a map.}\n").Codes(), "");
}

// SimplifyKeys itself: the ends and the kept frames are keys; a straight run needs no inner key
// beyond the eased ones' error; a spike within the tolerance is dropped, one past it kept.
TEST(SpeechKeys, SimplifyKeysKeepsEndsKeptFramesAndSpikesPastTheTolerance) {
  std::vector<double> flat(50, 0.25);
  std::vector<Key> k = SimplifyKeys(flat, 10, 0.01);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0].time, 0);
  EXPECT_EQ(k[1].time, 4.9);
  std::vector<bool> keep(50, false);
  keep[17] = true;
  k = SimplifyKeys(flat, 10, 0.01, keep);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[1].time, 1.7);
  std::vector<double> spike = flat;
  spike[30] = 0.25 + 0.009;
  EXPECT_EQ(SimplifyKeys(spike, 10, 0.01).size(), 2u);
  spike[30] = 0.25 + 0.011;
  k = SimplifyKeys(spike, 10, 0.01);
  EXPECT_TRUE(std::any_of(k.begin(), k.end(), [](const Key& key) { return key.time == 3.0 && key.value > 0.26; }));
  // Within the tolerance at every frame, for a smooth curve at several tolerances; pieces of 256.
  std::vector<double> wave(1000);
  for (size_t i = 0; i < wave.size(); ++i) wave[i] = 0.5 + 0.5 * std::sin(i * 0.037) * std::cos(i * 0.011);
  for (double tol : {0.02, 0.002, 0.0002}) {
    k = SimplifyKeys(wave, 100, tol);
    const Curve curve{-1, k};
    for (size_t i = 0; i < wave.size(); ++i) EXPECT_LE(std::abs(EvaluateCurve(curve, i / 100.0) - wave[i]), tol) << i;
    for (double t : {0.0, 2.56, 5.12, 7.68})
      EXPECT_TRUE(std::any_of(k.begin(), k.end(), [&](const Key& key) { return std::abs(key.time - t) < 1e-12; })) << t;
  }
  EXPECT_TRUE(SimplifyKeys({}, 10, 0.01).empty());
}

}  // namespace
}  // namespace mien
