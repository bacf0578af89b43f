#include "mien/interop/bml.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <gtest/gtest.h>

#include "bml_xml_util.h"
#include "interop_test_util.h"

namespace mien::interop {
namespace {

using testing::Attr;
using testing::Name;

struct XmlDoc {
  explicit XmlDoc(const std::string& text)
      : doc(xmlReadMemory(text.data(), static_cast<int>(text.size()), "bml.xml", nullptr, XML_PARSE_NONET)) {}
  ~XmlDoc() { xmlFreeDoc(doc); }
  xmlDocPtr doc;
};

std::string Ns(xmlNodePtr n) { return n->ns ? reinterpret_cast<const char*>(n->ns->href) : ""; }

std::vector<xmlNodePtr> Elements(xmlNodePtr parent) {
  std::vector<xmlNodePtr> out;
  for (xmlNodePtr c = parent->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE) out.push_back(c);
  return out;
}

TEST(BmlExport, WellFormedWithBmlAndCoreExtensionNamespaces) {
  std::string text = ExportBml(testing::SampleTimeline30(), 0);
  XmlDoc x(text);
  ASSERT_NE(x.doc, nullptr) << text;
  xmlNodePtr root = xmlDocGetRootElement(x.doc);
  EXPECT_EQ(Name(root), "bml");
  EXPECT_EQ(Ns(root), "http://www.bml-initiative.org/bml/bml-1.0");
  EXPECT_EQ(Attr(root, "id"), "bml1");
  EXPECT_EQ(Attr(root, "characterId"), "ann & <bo>");  // escaped in the file, intact after parsing
  EXPECT_EQ(Attr(root, "composition"), "MERGE");
  std::vector<xmlNodePtr> kids = Elements(root);
  // speech, AU6 BOTH, AU12 BOTH (smile), AU2 LEFT (brow), one faceLexeme (raise_brows).
  ASSERT_EQ(kids.size(), 5u) << text;
  EXPECT_EQ(Name(kids[0]), "speech");
  EXPECT_EQ(Ns(kids[0]), "http://www.bml-initiative.org/bml/bml-1.0");
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(Name(kids[static_cast<size_t>(i)]), "faceFacs");
    EXPECT_EQ(Ns(kids[static_cast<size_t>(i)]), "http://www.bml-initiative.org/bml/coreextensions-1.0");
  }
  EXPECT_EQ(Name(kids[4]), "faceLexeme");
  EXPECT_EQ(Ns(kids[4]), "http://www.bml-initiative.org/bml/bml-1.0");
}

TEST(BmlExport, SpeechHasASyncBeforeEveryWord) {
  std::string text = ExportBml(testing::SampleTimeline30(), 0);
  EXPECT_NE(text.find("<speech id=\"s1\" start=\"0.000\"><text><sync id=\"w1\"/>Hello <sync id=\"w2\"/>there, "
                      "<sync id=\"w3\"/>friend</text></speech>"),
            std::string::npos)
      << text;
}

// The timeline's words carry no punctuation when a timing file timed them; the script's words,
// given as spoken_words, put it back. A list of another length is not used.
TEST(BmlExport, SpeechTextKeepsTheScriptsPunctuation) {
  Timeline t = testing::SampleTimeline30();
  t.tracks[0].words[1].text = "there";
  t.tracks[0].words[0].start = 0.25;
  BmlOptions options;
  options.spoken_words = {"Hello,", "there?", "friend..."};
  std::string text = ExportBml(t, 0, options);
  EXPECT_NE(text.find("<speech id=\"s1\" start=\"0.250\"><text><sync id=\"w1\"/>Hello, <sync id=\"w2\"/>there? "
                      "<sync id=\"w3\"/>friend...</text></speech>"),
            std::string::npos)
      << text;
  options.spoken_words = {"Hello,", "there?"};
  EXPECT_NE(ExportBml(t, 0, options).find("<sync id=\"w2\"/>there <sync"), std::string::npos);
}

// Head AUs become <head> with Greta's head lexemes, eye AUs one <gaze> per instance whose direction
// and angle combine them; neither is a faceFacs any more.
TEST(BmlExport, HeadAndEyeAusBecomeHeadAndGazeBehaviours) {
  Timeline t = testing::SampleTimeline30();
  InstanceRecord look;
  look.expression = "thinking";
  look.emblem = "[thinking]";
  look.start = 0.5, look.attack_peak = 0.8, look.relax = 1.2, look.end = 1.6;
  look.aus = {
      {4, Side::None, 0.3}, {61, Side::None, 0.5}, {63, Side::None, 0.6}, {51, Side::None, 0.6}, {55, Side::None, 0.2}};
  t.tracks[0].instances = {look};
  std::string text = ExportBml(t, 0);
  EXPECT_NE(text.find("<head id=\"h1\" lexeme=\"Leftward\" amount=\"0.600\" start=\"s1:w2\" ready=\"s1:w2+0.300\" "
                      "relax=\"s1:w3+0.200\" end=\"s1:w3+0.600\"/>"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("<head id=\"h2\" lexeme=\"Aside_Left\" amount=\"0.200\""), std::string::npos) << text;
  // 0.5 x 30 = 15 degrees left, 0.6 x 25 = 15 degrees up: UPLEFT at 21.213 degrees.
  EXPECT_NE(text.find("<gaze id=\"g1\" target=\"camera\" influence=\"EYES\" offsetDirection=\"UPLEFT\" "
                      "offsetAngle=\"21.213\" start=\"s1:w2\" ready=\"s1:w2+0.300\""),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("<ext:faceFacs id=\"f1\" au=\"4\" side=\"BOTH\" amount=\"0.300\""), std::string::npos) << text;
  EXPECT_EQ(text.find("au=\"61\""), std::string::npos) << text;
  EXPECT_EQ(text.find("au=\"51\""), std::string::npos) << text;
  XmlDoc x(text);
  EXPECT_NE(x.doc, nullptr);
  for (int au = 51; au <= 58; ++au) EXPECT_NE(BmlHeadLexemeFor(au), "") << au;
  EXPECT_EQ(BmlHeadLexemeFor(50), "");
  EXPECT_EQ(BmlHeadLexemeFor(61), "");
}

TEST(BmlExport, FaceFacsMergesEqualSidesAndEveryTimeIsAWordReference) {
  std::string text = ExportBml(testing::SampleTimeline30(), 0);
  // Words start at 0, 0.5 and 1.0 s: every sync point refers to the last word started by then.
  EXPECT_NE(text.find("<ext:faceFacs id=\"f1\" au=\"6\" side=\"BOTH\" amount=\"0.600\" start=\"s1:w2\" "
                      "attackPeak=\"s1:w2+0.200\" relax=\"s1:w3+0.300\" end=\"s1:w3+0.600\"/>"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("au=\"12\" side=\"BOTH\" amount=\"0.800\""), std::string::npos);
  EXPECT_NE(text.find("<ext:faceFacs id=\"f3\" au=\"2\" side=\"LEFT\" amount=\"0.500\" start=\"s1:w1+0.100\" "
                      "attackPeak=\"s1:w1+0.300\" relax=\"s1:w2+0.100\" end=\"s1:w2+0.300\"/>"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("<faceLexeme id=\"f4\" lexeme=\"RAISE_BROWS\" amount=\"0.700\" start=\"s1:w3\" "
                      "attackPeak=\"s1:w3+0.200\" relax=\"s1:w3+0.500\" end=\"s1:w3+0.750\"/>"),
            std::string::npos)
      << text;
}

// Before the first word, times are negative offsets from it; the speech is placed in the block
// at the first word's time.
TEST(BmlExport, TimesBeforeTheSpeechAreOffsetsFromItsFirstWord) {
  Timeline t = testing::SampleTimeline30();
  for (TimedWord& w : t.tracks[0].words) w.start += 2, w.end += 2;
  std::string text = ExportBml(t, 0);
  EXPECT_NE(text.find("<speech id=\"s1\" start=\"2.000\">"), std::string::npos) << text;
  EXPECT_NE(text.find("start=\"s1:w1-1.500\" attackPeak=\"s1:w1-1.300\" relax=\"s1:w1-0.700\" end=\"s1:w1-0.400\""),
            std::string::npos)
      << text;
}

TEST(BmlExport, UnequalSidesStaySeparateAndLexemesCanBeTurnedOff) {
  Timeline t = testing::SampleTimeline30();
  t.tracks[0].instances[0].aus[1].intensity = 0.4;  // AU6_R now differs from AU6_L
  BmlOptions options;
  options.use_lexemes = false;
  std::string text = ExportBml(t, 0, options);
  EXPECT_NE(text.find("au=\"6\" side=\"LEFT\" amount=\"0.600\""), std::string::npos) << text;
  EXPECT_NE(text.find("au=\"6\" side=\"RIGHT\" amount=\"0.400\""), std::string::npos) << text;
  EXPECT_EQ(text.find("faceLexeme"), std::string::npos);
  EXPECT_NE(text.find("au=\"1\" side=\"BOTH\" amount=\"0.700\" start=\"s1:w3\""), std::string::npos) << text;
  XmlDoc x(text);
  EXPECT_NE(x.doc, nullptr);
}

TEST(BmlExport, HostileTextStaysWellFormed) {
  Timeline t = testing::SampleTimeline30();
  t.tracks[0].words[0].text = "<b>&\"'";
  t.tracks[0].instances[0].emblem = "--->";
  std::string text = ExportBml(t, 0);
  XmlDoc x(text);
  ASSERT_NE(x.doc, nullptr) << text;
  EXPECT_NE(text.find("&lt;b&gt;&amp;&quot;&apos;"), std::string::npos);
}

TEST(BmlLexemes, ExpressionNamesMapToUpperCaseLexemes) {
  EXPECT_EQ(BmlLexemeFor("raise_brows"), "RAISE_BROWS");
  EXPECT_EQ(BmlLexemeFor("close_eyes"), "CLOSE_EYES");
  EXPECT_EQ(BmlLexemeFor("smile"), "");
}

}  // namespace
}  // namespace mien::interop
