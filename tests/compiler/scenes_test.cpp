// Scenes as writers write them (issue 11): byte-order marks, sequences of expressions on one
// channel, turns and beats that hold only emblems, listeners' feedback, imports beside the stdlib.
// Each test covers a class of input (every exclusive AU pair, every position of a beat, every
// stdlib entry), not only the reproducer of the report.
#include <gtest/gtest.h>

#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "mien/base/explain.h"
#include "mien/dictionary/loader.h"
#include "support/compile_helpers.h"
#include "support/files.h"

namespace fs = std::filesystem;

namespace mien {
namespace {

const std::string kBom = "\xEF\xBB\xBF";

// A scratch folder for scripts that import modules or read project and timing files.
struct Folder {
  fs::path dir;
  explicit Folder(const std::string& name) : dir(fs::temp_directory_path() / ("mien_scenes_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Folder() { fs::remove_all(dir); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

test::Compiled CompileFileAt(const std::string& path, const std::string& project = "") {
  test::Compiled c;
  CompileOptions options;
  options.search.stdlib_dir = test::StdlibDir();
  options.find_project = false;
  options.project_file = project;
  c.result = CompileFile(path, options, *c.sources, *c.diagnostics);
  return c;
}

// ---------------------------------------------------------------- 1. byte-order marks

// Every script of a varied set renders the same diagnostics, at the same lines and columns, with
// and without a BOM: the mark shifts nothing.
TEST(Bom, ScriptsReportTheSameWithAndWithoutOne) {
  const char* scripts[] = {
      "Hi [smile] x.\n",
      "Hi [smil] x.\n",
      "@fps 30\nANNA: [greeting] Hi [smlie] there.\nBEN: {smile: ok\n",
      "[AU26+AU27] Open.\n",
      "@sett blend max\nHello.\n",
      "\n\n   [nod] [frown] [nope] x\n",
  };
  for (const char* text : scripts) {
    auto plain = test::CompileString(text, "b.mien");
    auto marked = test::CompileString(kBom + text, "b.mien");
    EXPECT_EQ(marked.Text(), plain.Text()) << text;
    EXPECT_EQ(marked.Codes(), plain.Codes()) << text;
  }
  auto c = test::CompileString(kBom + "Hi [smile] x.\n");
  EXPECT_EQ(c.Codes(), "") << c.Text();
}

TEST(Bom, ModulesProjectFilesDictionariesAndTimingFilesAcceptOne) {
  Folder f("bom");
  f.Write("mymod.mien", kBom + "@module mymod\n@expression wink_mine {\n  au L46\n  meaning \"m\"\n  usage \"u\"\n}\n");
  f.Write("words.json",
          kBom + R"([{"word": "Hi", "start": 0.5, "end": 0.8}, {"word": "there", "start": 0.9, "end": 1.3}])");
  std::string project = f.Write("mien.project", kBom + "@fps 25\n");
  std::string script =
      f.Write("scene.mien", kBom + "@import stdlib, mymod\n@timing \"words.json\"\nHi [wink_mine] there.\n");
  auto c = CompileFileAt(script, project);
  EXPECT_EQ(c.Codes(), "") << c.Text();
  EXPECT_EQ(c.result.timeline.fps, 25);
  ASSERT_EQ(c.result.timeline.tracks.size(), 1u);
  EXPECT_NEAR(c.result.timeline.tracks[0].instances[0].start, 0.9, 1e-9);
  // An error in a module with a BOM sits at the column an editor shows.
  f.Write("bad.mien", kBom + "@module bad\n@modul x\n");
  auto bad = CompileFileAt(f.Write("s2.mien", "@import stdlib, bad\nHi.\n"));
  EXPECT_NE(bad.Text().find("bad.mien:2:2: error: @modul is not allowed in a module"), std::string::npos) << bad.Text();
}

// ---------------------------------------------------------------- 2. sequences

// For every pair of physically exclusive AUs of the catalogue: one after the other, each before
// its own word, is a sequence (the later takes the channel over, no E0501); held together (a
// point inside the other's span, or two points before one word) it is E0501 with how far to move.
TEST(Sequences, EveryExclusivePairInSequenceHandsOver) {
  SourceManager sources;
  Diagnostics quiet(sources);
  ModuleSearchPath search;
  search.stdlib_dir = test::StdlibDir();
  LoadResult facs = LoadModules({"stdlib.facs"}, sources, quiet, search);
  int pairs = 0;
  for (const auto& [au, info] : facs.dictionary.aus()) {
    for (int other : info.excludes) {
      ++pairs;
      std::string a = "AU" + std::to_string(au), b = "AU" + std::to_string(other);
      auto seq = test::CompileString("[" + a + "] One two. [" + b + "] Three four.");
      EXPECT_FALSE(seq.Has(DiagKind::ExclusiveAus)) << a << " then " << b << "\n" << seq.Text();
      // The earlier channel is 0 from the later instance's attack peak on.
      const Track& track = seq.result.timeline.tracks[0];
      ASSERT_EQ(track.instances.size(), 2u);
      double peak = track.instances[1].attack_peak;
      for (const Channel& ch : track.channels) {
        if (ch.au != au) continue;
        EXPECT_EQ(EvaluateChannel(ch, peak, Blend::Max), 0.0) << a << " then " << b;
        EXPECT_EQ(EvaluateChannel(ch, peak + 0.3, Blend::Max), 0.0) << a << " then " << b;
      }
      auto nested = test::CompileString("{" + a + ": One [" + b + "] two three.}");
      EXPECT_EQ(nested.Count(DiagKind::ExclusiveAus), 1) << nested.Text();
      EXPECT_NE(nested.Text().find("or outside the span"), std::string::npos) << nested.Text();
      auto same_word = test::CompileString("[" + a + "] [" + b + "] One two.");
      EXPECT_EQ(same_word.Count(DiagKind::ExclusiveAus), 1) << same_word.Text();
      EXPECT_NE(same_word.Text().find("or before a later word"), std::string::npos) << same_word.Text();
    }
  }
  EXPECT_GT(pairs, 20);
}

// The reproducers of the report, with stdlib entries: none is an error.
TEST(Sequences, OrdinaryScenesAreNotErrors) {
  const char* scenes[] = {
      "ANNA: [greeting] Hi Ben. [nod] Good to see you.",
      "ANNA: [look_left] Over there, [look_right] and there.",
      "BEN: [thinking] Hmm... [word_search]",
      "ANNA: {laughter: Deal!} [relief]",
      "ANNA: {laughter: Deal!} [relief +1s]",
      "BEN: [hesitation] Well... {anxiety: I don't know.}",
      "ANNA: [nod] Yes. [shake] No. [nod] Yes.",
  };
  for (const char* scene : scenes) {
    auto c = test::CompileString(scene);
    EXPECT_FALSE(c.diagnostics->has_errors()) << scene << "\n" << c.Text();
    EXPECT_FALSE(c.Has(DiagKind::ExclusiveAus)) << scene;
  }
}

TEST(Sequences, HeldTogetherSaysHowFarToMove) {
  auto c = test::CompileString("{AU26 dur=2s: Open [AU27] wide now.}");
  ASSERT_EQ(c.Codes(), "W0511 E0501") << c.Text();
  EXPECT_NE(c.Text().find("move 'AU27' at least"), std::string::npos) << c.Text();
}

// ---------------------------------------------------------------- 3. beats and listeners

// An emblem-only turn happens where it stands: as the previous turn's last word ends, for every
// position in a scene (second, middle and last turn) and every speaker.
TEST(Beats, EmblemOnlyTurnsHappenWhereTheyStand) {
  const std::string lines[] = {"AGENT: We look at fractions.", "USER: [backchannel]",  "AGENT: A half is one of two.",
                               "ROSS: [stare dur=3s]",         "AGENT: Then a third.", "USER: [nod]"};
  std::string scene;
  for (const std::string& l : lines) scene += l + "\n";
  auto c = test::CompileString(scene);
  ASSERT_FALSE(c.diagnostics->has_errors()) << c.Text();
  const Timeline& t = c.result.timeline;
  auto track = [&](const std::string& s) -> const Track& {
    for (const Track& tr : t.tracks)
      if (tr.speaker == s) return tr;
    ADD_FAILURE() << s;
    return t.tracks[0];
  };
  const Track& agent = track("AGENT");
  ASSERT_EQ(agent.words.size(), 13u);
  const Track& user = track("USER");
  ASSERT_EQ(user.instances.size(), 2u);
  EXPECT_NEAR(user.instances[0].start, agent.words[3].end, 1e-9);           // after "fractions"
  EXPECT_NEAR(user.instances[1].start, agent.words[12].end, 1e-9);          // after "third"
  EXPECT_NEAR(track("ROSS").instances[0].start, agent.words[9].end, 1e-9);  // after "two"
  for (const Track& tr : t.tracks) {
    for (const InstanceRecord& r : tr.instances) EXPECT_GT(r.start, 0.5) << tr.speaker << " " << r.expression;
  }
}

// [pause D] adds D seconds of silence before the next word wherever it stands: mid-sentence, at a
// turn's end, in a turn of its own, with other emblems.
TEST(Beats, PauseLengthensTheSilenceBeforeTheNextWord) {
  const std::string base = "ANNA: One two. Three four.\nBEN: Five six.";
  auto plain = test::CompileString(base);
  ASSERT_EQ(plain.Codes(), "");
  auto words = [](const test::Compiled& c) {
    std::vector<TimedWord> all;
    for (const Track& t : c.result.timeline.tracks) all.insert(all.end(), t.words.begin(), t.words.end());
    std::sort(all.begin(), all.end(), [](const TimedWord& a, const TimedWord& b) { return a.start < b.start; });
    return all;
  };
  std::vector<TimedWord> ref = words(plain);
  struct Case {
    std::string script;
    size_t first_moved;
    double seconds;
  };
  const Case cases[] = {
      {"ANNA: One [pause 2s] two. Three four.\nBEN: Five six.", 1, 2.0},
      {"ANNA: One two. [beat 500ms] Three four.\nBEN: Five six.", 2, 0.5},
      {"ANNA: One two. Three four. [pause 1.5s]\nBEN: Five six.", 4, 1.5},
      {"ANNA: One two. Three four.\nROSS: [stare dur=3s] [pause 3s]\nBEN: Five six.", 4, 3.0},
      {"ANNA: One two. Three four.\nBEN: [PAUSE dur=1s] Five six.", 4, 1.0},
  };
  for (const Case& k : cases) {
    auto c = test::CompileString(k.script);
    ASSERT_FALSE(c.diagnostics->has_errors()) << k.script << "\n" << c.Text();
    std::vector<TimedWord> got = words(c);
    ASSERT_EQ(got.size(), ref.size()) << k.script;
    for (size_t i = 0; i < got.size(); ++i) {
      double shift = i >= k.first_moved ? k.seconds : 0.0;
      EXPECT_NEAR(got[i].start, ref[i].start + shift, 1e-9) << k.script << " word " << i;
    }
  }
  auto bad =
      test::CompileString("a [pause] b [pause -1s] c [pause 2s 3s] d {pause 1s: e} [pause 90s] f [pause 2sec] g");
  EXPECT_EQ(bad.Codes(), "E0103 E0103 E0103 E0103 E0103 E0103") << bad.Text();
  EXPECT_NE(bad.Text().find("a silent beat needs its length, e.g. [pause 2s]"), std::string::npos) << bad.Text();
}

// by=NAME puts a listener's emblem on NAME's track, at the speaker's word it is written before.
TEST(Beats, ListenerFeedbackAnchorsToTheOtherSpeakersWords) {
  auto c = test::CompileString(
      "AGENT: We look at [backchannel by=USER] fractions {listening by=USER: today and} then stop.\nUSER: Okay.");
  ASSERT_FALSE(c.diagnostics->has_errors()) << c.Text();
  const Timeline& t = c.result.timeline;
  ASSERT_EQ(t.tracks.size(), 2u);
  const Track& agent = t.tracks[0];
  const Track& user = t.tracks[1];
  EXPECT_EQ(user.speaker, "USER");
  EXPECT_TRUE(agent.instances.empty());
  ASSERT_EQ(user.instances.size(), 2u);
  EXPECT_NEAR(user.instances[0].start, agent.words[3].start, 1e-9);        // "fractions"
  EXPECT_NEAR(user.instances[1].attack_peak, agent.words[4].start, 1e-9);  // "today"
  auto typo = test::CompileString("AGENT: We [nod by=USR] look.\nUSER: Okay.");
  EXPECT_EQ(typo.Codes(), "E0103");
  EXPECT_NE(typo.Text().find("did you mean USER?"), std::string::npos) << typo.Text();
}

// repeat=N: N strokes back to back, for every N the modifier allows.
TEST(Beats, RepeatMakesStrokesBackToBack) {
  for (int n = 1; n <= 10; ++n) {
    auto c = test::CompileString("BEN: [nod repeat=" + std::to_string(n) + "] Yes, yes.");
    ASSERT_EQ(c.Codes(), "") << c.Text();
    const auto& records = c.result.timeline.tracks[0].instances;
    ASSERT_EQ(records.size(), static_cast<size_t>(n));
    for (int k = 1; k < n; ++k) EXPECT_NEAR(records[k].start, records[k - 1].end, 1e-9);
  }
  auto bad = test::CompileString("[nod repeat=0] a [nod repeat=11] b [nod repeat=2.5] c");
  EXPECT_EQ(bad.Codes(), "E0103 E0103 E0103") << bad.Text();
}

// ---------------------------------------------------------------- 4. imports and the stdlib

// With an @import of a user module, every stdlib name used is reported as "in the stdlib, not
// loaded because of the import" with the fix, never with a did-you-mean to another entry.
TEST(Imports, EveryStdlibNameNotLoadedSaysWhy) {
  SourceManager sources;
  Diagnostics quiet(sources);
  ModuleSearchPath search;
  search.stdlib_dir = test::StdlibDir();
  LoadResult stdlib = LoadModules({"stdlib"}, sources, quiet, search);
  ASSERT_GT(stdlib.dictionary.entries().size(), 200u);
  Folder f("imports");
  f.Write("mine.mien", "@module mine\n@expression msmile {\n  au AU12 B\n  meaning \"m\"\n  usage \"u\"\n}\n");
  // In scripts of 80 names each: a file reports at most 100 unknown emblems.
  const auto& entries = stdlib.dictionary.entries();
  for (size_t from = 0; from < entries.size(); from += 80) {
    std::string text = "@import mine\n";
    size_t to = std::min(entries.size(), from + 80);
    for (size_t i = from; i < to; ++i) text += "[" + entries[i].name + "] Hi.\n";
    auto c = CompileFileAt(f.Write("scene.mien", text));
    EXPECT_EQ(c.Count(DiagKind::UnknownEmblem), static_cast<int>(to - from));
    for (const Diagnostic& d : c.diagnostics->all()) {
      if (d.kind != DiagKind::UnknownEmblem) continue;
      EXPECT_EQ(d.message.find("did you mean"), std::string::npos) << d.message;
      EXPECT_NE(d.message.find("is in the standard library"), std::string::npos) << d.message;
      EXPECT_NE(d.message.find("add '@import stdlib'"), std::string::npos) << d.message;
      EXPECT_FALSE(d.fix.has_value());
    }
  }
  // Importing the stdlib as well makes them all known.
  auto both = CompileFileAt(f.Write("scene2.mien", "@import stdlib, mine\n[smile] Hi [msmile] there.\n"));
  EXPECT_EQ(both.Codes(), "") << both.Text();
  // A real typo still gets its did-you-mean among what is loaded.
  auto typo = CompileFileAt(f.Write("scene3.mien", "@import mine\n[msmil] Hi.\n"));
  EXPECT_NE(typo.Text().find("did you mean 'msmile'"), std::string::npos) << typo.Text();
}

// ---------------------------------------------------------------- 5. limits

// Floods of one problem are capped per file with one N0008, and stay fast: stray brackets around
// an emblem, unknown names, stage directions.
TEST(Limits, FloodsAreCappedAndFast) {
  const std::string floods[] = {
      std::string(200000, '[') + "smile" + std::string(200000, ']'),
      [] {
        std::string t;
        for (int i = 0; i < 60000; ++i) t += "[smlie] ";
        return t;
      }(),
      [] {
        std::string t;
        for (int i = 0; i < 60000; ++i) t += "x ]";
        return t;
      }(),
      [] {
        std::string t;
        for (int i = 0; i < 40000; ++i) t += "(sighs) ok\n";
        return t;
      }(),
  };
  for (const std::string& text : floods) {
    // CPU time, not wall time: the limit is about the work, and a loaded machine stretches wall time.
    std::clock_t t0 = std::clock();
    auto c = test::CompileString(text);
    double seconds = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    // At most 100 per pass (the front end, the resolver) and their N0008s; here one pass floods.
    EXPECT_LE(c.diagnostics->all().size(), 110u) << text.substr(0, 40) << "\n" << c.Codes().substr(0, 300);
    EXPECT_TRUE(c.Has(DiagKind::TooManyErrors)) << text.substr(0, 40);
    // A guard against a quadratic pass (the 200,000-bracket lint took 108 s), not the speed target:
    // that is bench/size_sweep_bench's (under 2 s per MB, linear), since a unit test's CPU time moves
    // with the load beside it (this one measured 4.2 s for all five floods alone, and failed a 2 s
    // bound with the suite running beside it). Under AddressSanitizer the work takes 3-5 times the CPU.
    EXPECT_LT(seconds, test::kUnderAddressSanitizer ? 60.0 : 15.0) << text.substr(0, 40);
  }
}

// ---------------------------------------------------------------- messages and syntax

bool Contains(const test::Compiled& c, const std::string& text) { return c.Text().find(text) != std::string::npos; }

TEST(Messages, UnclosedSpansPointAtTheirBrace) {
  auto eof = test::CompileString("Hi.\n{smile: Hello there\nand more.\n");
  ASSERT_EQ(eof.Codes(), "E0102") << eof.Text();
  EXPECT_TRUE(Contains(eof, "test.mien:2:1: note: the span opened here")) << eof.Text();
  // A speaker tag at the start of a line inside an open span is a turn, and the error says so.
  auto tag = test::CompileString("ANNA: {smile: Hi.\nBEN: Hi.}\n");
  ASSERT_EQ(tag.Codes(), "E0102") << tag.Text();
  EXPECT_TRUE(Contains(tag, "test.mien:2:1: error: BEN's turn starts while a span is still open")) << tag.Text();
  EXPECT_TRUE(Contains(tag, "test.mien:1:7: note: the span opened here")) << tag.Text();
  auto block = test::CompileString("@expression foo {\n  au AU12\nHi there.\nSo long.\n");
  ASSERT_EQ(block.Codes(), "E0102") << block.Text();
  EXPECT_TRUE(Contains(block, "test.mien:1:17: error: this definition block is not closed")) << block.Text();
  EXPECT_FALSE(Contains(block, "unknown field")) << block.Text();
}

TEST(Messages, SpeakerLookalikesAndStageDirections) {
  auto known = test::CompileString("ANNA: Hi.\nAnna: Hello.\nMARY JANE: Hey.\n");
  EXPECT_EQ(known.Codes(), "W0107 W0107") << known.Text();
  EXPECT_TRUE(Contains(known, "write 'ANNA:' to start ANNA's turn")) << known.Text();
  EXPECT_TRUE(Contains(known, "write 'MARY_JANE:'")) << known.Text();
  // Ordinary lines with a colon after their first word are not tags.
  for (const char* text : {"Note: this matters.", "Listen: now.", "ANNA: Look: there.", "Well, Anna: hi."}) {
    auto c = test::CompileString(text);
    EXPECT_EQ(c.Codes(), "") << text << "\n" << c.Text();
  }
  // One-letter tags are tags.
  auto ab = test::CompileString("A: Hi.\nB: Ho.\n");
  ASSERT_EQ(ab.Codes(), "") << ab.Text();
  ASSERT_EQ(ab.result.timeline.tracks.size(), 2u);
  EXPECT_EQ(ab.result.timeline.tracks[1].speaker, "B");
  auto stage = test::CompileString("BEN: (sighs) Fine.\n(laughs)\nANNA: I (really) do.\n");
  EXPECT_EQ(stage.Codes(), "W0108 W0108") << stage.Text();
  EXPECT_TRUE(Contains(stage, "'(sighs)' reads as a stage direction")) << stage.Text();
}

TEST(Messages, GluedEmoticonsAreFacesUnlessInsideText) {
  auto glued = test::CompileString("Great x:D thanks.");
  ASSERT_FALSE(glued.Has(DiagKind::UnknownEmoticon)) << glued.Text();
  ASSERT_EQ(glued.diagnostics->warning_count() + glued.diagnostics->error_count(), 0) << glued.Text();
  ASSERT_EQ(glued.result.timeline.tracks[0].instances.size(), 1u);
  EXPECT_EQ(glued.result.timeline.tracks[0].instances[0].expression, "laughter");
  auto inside = test::CompileString("See note:(1) here.");
  EXPECT_EQ(inside.Codes(), "") << inside.Text();
  EXPECT_TRUE(inside.result.timeline.tracks[0].instances.empty());
}

TEST(Messages, TyposGetADidYouMean) {
  struct Case {
    std::string script, message, fix;
  };
  const Case cases[] = {
      {"Hi [smile lft] there.", "'lft' is not a modifier; did you mean 'left'?", "left"},
      {"Hi [smile ons=0.2s] there.", "unknown modifier 'ons='; did you mean 'onset='?", "onset"},
      {"@set timing.sentence_pause 1s\nHi.",
       "unknown setting 'timing.sentence_pause'; did you mean 'timing.sentence-pause'?", "timing.sentence-pause"},
      {"@rule opposing_nearby off\nHi.", "no diagnostic is named 'opposing_nearby'; did you mean 'opposing-nearby'?",
       "opposing-nearby"},
      {"@expression foo {\n  au AU12\n  catgory emotion\n}\nHi [foo].",
       "unknown field 'catgory' in @expression; did you mean 'category'?", "category"},
  };
  for (const Case& k : cases) {
    auto c = test::CompileString(k.script);
    EXPECT_TRUE(Contains(c, k.message)) << k.script << "\n" << c.Text();
    bool fixed = false;
    for (const Diagnostic& d : c.diagnostics->all()) fixed |= d.fix && d.fix->replacement == k.fix;
    EXPECT_TRUE(fixed) << k.script;
  }
  auto plus = test::CompileString("Hi [smile +0.5] there.");
  EXPECT_FALSE(Contains(plus, "AU0.5")) << plus.Text();
  EXPECT_TRUE(Contains(plus, "an offset needs its unit (+0.5s")) << plus.Text();
  auto sec = test::CompileString("Hi [smile 2sec] there. [nod dur=300msec] ok");
  EXPECT_FALSE(Contains(sec, "'ec'")) << sec.Text();
  EXPECT_TRUE(Contains(sec, "'2sec' has the unit 'sec'; write durations in seconds (2s)")) << sec.Text();
  EXPECT_TRUE(Contains(sec, "'300msec' has the unit 'msec'")) << sec.Text();
}

TEST(Messages, InvisibleCharactersAreNamedByCodePoint) {
  for (const auto& [ch, name] :
       std::vector<std::pair<std::string, std::string>>{{"\xC2\xA0", "U+00A0 (no-break space)"},
                                                        {"\xE2\x80\x8B", "U+200B (zero-width space)"},
                                                        {"\xE2\x81\xA0", "U+2060 (word joiner)"}}) {
    auto c = test::CompileString("Hi [smile" + ch + "left] there.");
    EXPECT_TRUE(Contains(c, "the invisible character " + name)) << c.Text();
  }
}

TEST(Messages, UnquotedImportPathIsOneError) {
  Folder f("unquoted");
  fs::create_directories(f.dir / "chars");
  f.Write("chars/maya.mien",
          "@module maya\n@expression maya_smile {\n  au AU12 C\n  meaning \"m\"\n  usage \"u\"\n}\n");
  auto c = CompileFileAt(f.Write("scene.mien", "@import stdlib\n@import chars/maya.mien\nHi [maya_smile] there.\n"));
  ASSERT_EQ(c.Codes(), "E0101") << c.Text();
  EXPECT_TRUE(Contains(c, "a path in @import is written in quotes: @import \"chars/maya.mien\"")) << c.Text();
  ASSERT_TRUE(c.diagnostics->all()[0].fix.has_value());
  EXPECT_EQ(c.diagnostics->all()[0].fix->replacement, "\"chars/maya.mien\"");
}

TEST(Messages, IgnorePragmasAndRulesAgreeWithExplain) {
  // An input error cannot be silenced: the timeline would lack the emblem.
  auto ignored = test::CompileString("Hello [smlie] there.  # mien: ignore E0201\n");
  EXPECT_TRUE(ignored.diagnostics->has_errors());
  EXPECT_TRUE(ignored.Has(DiagKind::UnknownEmblem)) << ignored.Text();
  EXPECT_TRUE(Contains(ignored, "cannot silence E0201")) << ignored.Text();
  auto relaxed = test::CompileString("@rule unknown-emblem off\nHello [smlie] there.\n");
  EXPECT_TRUE(relaxed.diagnostics->has_errors());
  // Every kind: explain offers '@rule ... off' exactly when @rule accepts it.
  for (const DiagKindInfo& info : AllDiagKinds()) {
    std::string text = ExplainText(info.kind);
    bool offers = text.find("'@rule " + std::string(info.slug) + " off") != std::string::npos;
    auto c = test::CompileString("@rule " + std::string(info.slug) + " off\nHi.\n");
    bool refused = c.Has(DiagKind::BadDirectiveValue);
    EXPECT_EQ(offers, !refused) << info.code;
  }
  // A relaxable rule may be silenced on its line.
  auto nested = test::CompileString("{AU26 dur=2s: Open [AU27] wide now.}  # mien: ignore E0501\n");
  EXPECT_EQ(nested.Codes(), "W0511") << nested.Text();
}

TEST(LintNoise, SaturationOnlyWhereSomethingClips) {
  auto max = test::CompileString("{happiness: What a [laugh] day.}");
  EXPECT_FALSE(max.Has(DiagKind::AuSaturation)) << max.Text();
  auto sum = test::CompileString("@set blend sum\n{happiness: What a [laugh] day.}");
  EXPECT_TRUE(sum.Has(DiagKind::AuSaturation)) << sum.Text();
}

TEST(LintNoise, AntagonismOnlyBetweenUndeliberateCombinations) {
  // Two instances of one entry, and two entries that both hold 1+4 (the sadness brow).
  for (const char* text : {"{sadness: I miss her. [sadness] I do.}", "{sadness: I miss her, [anxiety] what now?}"}) {
    auto c = test::CompileString(text);
    EXPECT_FALSE(c.Has(DiagKind::AntagonisticAus)) << text << "\n" << c.Text();
  }
  auto raw = test::CompileString("[smile + AU15] Really?");
  EXPECT_TRUE(raw.Has(DiagKind::AntagonisticAus)) << raw.Text();
}

TEST(LintNoise, SpanCoveringTheSentenceEndIsAtTheEnd) {
  auto c = test::CompileString("Is this {question_brows: the way to the station?}");
  EXPECT_FALSE(c.Has(DiagKind::Misplaced)) << c.Text();
  auto early = test::CompileString("Is {question_brows: this} the way to the station?");
  EXPECT_TRUE(early.Has(DiagKind::Misplaced)) << early.Text();
}

}  // namespace
}  // namespace mien
