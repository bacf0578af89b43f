// Each rule of the grammar of expressions fires where it should and stays quiet where it should.
#include "mien/compiler/rules.h"

#include <gtest/gtest.h>

#include "support/compile_helpers.h"

namespace mien {
namespace {

using test::CompileString;

TEST(ExclusiveAus, OverlappingJawDropAndStretchIsAnError) {
  // Held together (the point inside the span) they overlap for real ...
  auto c = CompileString("{AU26: Open [AU27] wide.}");
  ASSERT_EQ(c.Codes(), "W0511 E0501") << c.Text();
  EXPECT_EQ(c.diagnostics->all()[0].notes.size(), 1u);
  // ... one after the other the later takes the jaw over (issue 11: sequences are not errors).
  // (W0511: the jaw drop is held over the /p/ of "Open".)
  EXPECT_EQ(CompileString("[AU26] Open [AU27] wide.").Codes(), "W0511");
}

TEST(ExclusiveAus, InOneRawEmblem) {
  auto c = CompileString("[AU26+AU27] Open.");
  EXPECT_EQ(c.Codes(), "E0501 W0511") << c.Text();
}

TEST(ExclusiveAus, SequentialInstancesAreFine) {
  auto c = CompileString("[AU26 dur=0.3s] Open. And now, after a long pause, really much later. [AU27] wide.");
  EXPECT_EQ(c.Codes(), "") << c.Text();
}

TEST(ExclusiveAus, DifferentSidesDoNotCollide) {
  // A lid droop on the left (L41) and an upper-lid raise on the right (R5) ...
  auto c = CompileString("[L41] Look [R5] here.");
  EXPECT_EQ(c.Codes(), "") << c.Text();
  // ... but on the same side they collide.
  auto same = CompileString("{L41: Look [L5] here.}");
  EXPECT_EQ(same.Codes(), "E0501") << same.Text();
  EXPECT_NE(same.Text().find("L5 is active while L41 is"), std::string::npos) << same.Text();
}

TEST(OpposingNearby, CloseInTimeAndWords) {
  auto c = CompileString("I am [happiness] so [sadness] sorry.");
  EXPECT_TRUE(c.Has(DiagKind::OpposingNearby)) << c.Text();
  auto far =
      CompileString("I am [happiness] so glad to see you here today, truly and completely. Then [sadness] again.");
  EXPECT_FALSE(far.Has(DiagKind::OpposingNearby)) << far.Text();
}

TEST(OpposingNearby, LimitsAreConfigurable) {
  auto c = CompileString("@set opposing.seconds 0.1s\nI am [happiness] so [sadness] sorry.");
  EXPECT_FALSE(c.Has(DiagKind::OpposingNearby)) << c.Text();
}

TEST(Misplaced, QuestionBrowsMustEndAQuestion) {
  EXPECT_TRUE(CompileString("Is this [question_brows] the way to the station?").Has(DiagKind::Misplaced));
  EXPECT_FALSE(CompileString("Is this the way to the [question_brows] station?").Has(DiagKind::Misplaced));
  EXPECT_FALSE(CompileString("Is this the way to the station? [question_brows]").Has(DiagKind::Misplaced));
  auto statement = CompileString("This is the way to the [question_brows] station.");
  EXPECT_NE(statement.Text().find("in a sentence that is not a question"), std::string::npos) << statement.Text();
}

TEST(Misplaced, GreetingAtTheStartOfATurn) {
  auto ok = CompileString("ANNA: [greeting] Hello Ben, nice day.");
  EXPECT_FALSE(ok.Has(DiagKind::Misplaced)) << ok.Text();
  auto late = CompileString("ANNA: Hello Ben, nice [greeting] day.");
  EXPECT_TRUE(late.Has(DiagKind::Misplaced)) << late.Text();
}

TEST(SplitsWord, EmblemGluedInsideAWord) {
  EXPECT_EQ(CompileString("Nice to se[smile]e you.").Codes(), "W0504");
  EXPECT_EQ(CompileString("Nice to see [smile] you.").Codes(), "");
}

TEST(HeldTooLong, LongSpanOfAConversationalSignal) {
  auto c = CompileString("{raise_brows: This is a very long stretch of words that goes on and on and on and on.}");
  EXPECT_TRUE(c.Has(DiagKind::HeldTooLong)) << c.Text();
  EXPECT_FALSE(CompileString("{raise_brows: Really?}").Has(DiagKind::HeldTooLong));
}

TEST(AuSaturation, OverlappingStrongInstancesOfOneAu) {
  // Only the sum blend clips (under max, the default, a channel is its strongest instance).
  auto c = CompileString("@set blend sum\n{happiness: What a [happiness_strong] day it is.}");
  EXPECT_TRUE(c.Has(DiagKind::AuSaturation)) << c.Text();
  auto weak = CompileString("@set blend sum\n{happiness 40%: What a [happiness_mild] day it is.}");
  EXPECT_FALSE(weak.Has(DiagKind::AuSaturation)) << weak.Text();
}

TEST(UsuallyFollows, NoteWhenThePredecessorIsMissing) {
  auto c = CompileString("[relief] Finally home.");
  EXPECT_EQ(c.Codes(), "N0507") << c.Text();  // Relief's parted lips (AU25) over /m/: not W0511.
  // 'relief' follows 'fear' here; only 'fear' itself lacks its usual predecessor (surprise).
  auto ok = CompileString("[fear dur=0.5s] Oh no. [relief] Finally home.");
  EXPECT_EQ(ok.Count(DiagKind::UsuallyFollows), 1) << ok.Text();
  EXPECT_EQ(ok.Text().find("'relief' usually follows"), std::string::npos) << ok.Text();
}

TEST(RuleConfig, HeaderPromotesAndDisables) {
  auto promoted = CompileString("@rule opposing-nearby error\nI am [happiness] so [sadness] sorry.");
  ASSERT_TRUE(promoted.Has(DiagKind::OpposingNearby));
  EXPECT_TRUE(promoted.diagnostics->has_errors());
  auto off = CompileString("@rule W0502 off\nI am [happiness] so [sadness] sorry.");
  EXPECT_FALSE(off.Has(DiagKind::OpposingNearby));
  auto bad = CompileString("@rule E0201 off\nx");
  EXPECT_EQ(bad.Codes(), "E0302");
  auto unknown = CompileString("@rule no-such-rule off\nx");
  EXPECT_EQ(unknown.Codes(), "E0303");
}

TEST(RuleConfig, InlineSilenceAppliesToItsLineOnly) {
  auto c = CompileString(
      "I am [happiness] so [sadness] sorry. # mien: ignore opposing-nearby\n"
      "I am [happiness] so [sadness] sorry.");
  // Line 2 still warns (also about the 'sadness' at the end of line 1); line 1 says nothing.
  int on_line_1 = 0, on_line_2 = 0;
  for (const Diagnostic& d : c.diagnostics->all()) {
    if (d.kind != DiagKind::OpposingNearby) continue;
    int line = c.sources->file(d.range.file).Locate(d.range.begin).line;
    (line == 1 ? on_line_1 : on_line_2) += 1;
  }
  EXPECT_EQ(on_line_1, 0) << c.Text();
  EXPECT_EQ(on_line_2, 2) << c.Text();
}

TEST(Settings, DirectivesAreValidated) {
  EXPECT_EQ(CompileString("@fps 0\nx").Codes(), "E0302");
  EXPECT_EQ(CompileString("@rate 170 wpm\nx").Codes(), "");
  EXPECT_EQ(CompileString("@rate 170 mph\nx").Codes(), "E0302");
  EXPECT_EQ(CompileString("@set blend sum\nx").Codes(), "");
  EXPECT_EQ(CompileString("@set colour red\nx").Codes(), "E0304");
  auto typo = CompileString("@fsp 30\nx");
  EXPECT_EQ(typo.Codes(), "E0301");
  EXPECT_NE(typo.Text().find("did you mean '@fps'?"), std::string::npos);
  EXPECT_EQ(CompileString("x\n@fps 25\n").Codes(), "W0305");
}

TEST(Settings, FpsChangesTheSampling) {
  auto c = CompileString("@fps 60\n[smile] Hi.");
  EXPECT_EQ(c.result.timeline.fps, 60);
  // The compiler leaves sampling to the writers; sampled, a channel has a value per 60 fps frame.
  EXPECT_TRUE(c.result.timeline.tracks[0].channels[0].samples.empty());
  EXPECT_EQ(SampleChannel(c.result.timeline, c.result.timeline.tracks[0].channels[0]).size(),
            static_cast<size_t>(c.result.timeline.frame_count()));
}

TEST(Driver, EverythingIsReportedTogether) {
  // A syntax error does not hide the others.
  auto c = CompileString("Hello [smlie] there ] and {AU26: open [AU27] wide.}");
  EXPECT_EQ(c.Codes(), "E0201 E0101 W0511 E0501") << c.Text();
}

TEST(Driver, EmptyInputIsAWarning) { EXPECT_EQ(CompileString("").Codes(), "W0003"); }

}  // namespace
}  // namespace mien
