// Every exported BML block, parsed back with libxml2 and its sync references resolved the way the
// saiba parser reads them (bare number: seconds after the block start; "beh:sync+-s": that sync
// point of behaviour beh, plus s), with the speech's word syncs at the timeline's word times: each
// behaviour's sync points must come in order and land where the timeline has the instance.
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <cmath>
#include <map>
#include <optional>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bml_xml_util.h"
#include "interop_test_util.h"
#include "mien/interop/bml.h"

namespace mien::interop {
namespace {

using testing::Attr;
using testing::Name;

bool HasAttr(xmlNodePtr n, const char* name) { return xmlHasProp(n, reinterpret_cast<const xmlChar*>(name)); }

// One resolved block: the time of every sync point of every behaviour, by "id:sync".
struct Resolved {
  std::map<std::string, double> syncs;
  struct Behaviour {
    std::string id;
    int instance;               // Index of the instance: the exporter writes a comment before each.
    std::vector<double> times;  // start, attackPeak/ready, relax, end
  };
  std::vector<Behaviour> behaviours;
  std::string speech_text;
  std::string error;
};

// Resolves `ref` against the speech's word syncs; nullopt (and `error`) when it cannot.
std::optional<double> ResolveRef(const std::string& ref, const std::map<std::string, double>& words,
                                 std::string& error) {
  char* end = nullptr;
  double number = std::strtod(ref.c_str(), &end);
  if (!ref.empty() && *end == '\0') return number;
  size_t colon = ref.find(':');
  if (colon == std::string::npos) {
    error = "'" + ref + "' is neither a number nor beh:sync";
    return std::nullopt;
  }
  size_t sign = ref.find_first_of("+-", colon);
  std::string target = ref.substr(0, sign);
  double offset = sign == std::string::npos ? 0 : std::stod(ref.substr(sign));
  auto it = words.find(target);
  if (it == words.end()) {
    error = "'" + ref + "' names no sync point of the speech";
    return std::nullopt;
  }
  return it->second + offset;
}

// Parses a block and resolves it with word K of the speech at speech start + (word_times[K-1] -
// word_times[0]), as a realizer whose speech keeps the timeline's timing would.
Resolved ResolveBlock(const std::string& text, const std::vector<double>& word_times) {
  Resolved out;
  xmlDocPtr doc = xmlReadMemory(text.data(), int(text.size()), "b.bml", nullptr, XML_PARSE_NONET);
  if (!doc) {
    out.error = "not well-formed";
    return out;
  }
  std::map<std::string, double> words;
  xmlNodePtr root = xmlDocGetRootElement(doc);
  for (xmlNodePtr n = root->children; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE || Name(n) != "speech") continue;
    std::string start = Attr(n, "start");
    if (start.empty()) out.error = "speech without start";
    double s = start.empty() ? 0 : std::stod(start);
    for (xmlNodePtr t = n->children; t; t = t->next) {
      for (xmlNodePtr c = t->children; c; c = c->next) {
        if (c->type == XML_TEXT_NODE) out.speech_text += reinterpret_cast<const char*>(c->content);
        if (c->type != XML_ELEMENT_NODE) continue;
        std::string id = Attr(c, "id");
        size_t k = size_t(std::stoi(id.substr(1)));
        if (k < 1 || k > word_times.size()) out.error = "sync " + id + " has no word time";
        else words["s1:" + id] = s + word_times[k - 1] - word_times[0];
      }
    }
  }
  int instance = -1;
  for (xmlNodePtr n = root->children; n; n = n->next) {
    if (n->type == XML_COMMENT_NODE) ++instance;
    if (n->type != XML_ELEMENT_NODE || Name(n) == "speech") continue;
    std::string peak = Name(n) == "head" || Name(n) == "gaze" ? "ready" : "attackPeak";
    std::vector<double> times;
    for (const std::string& sync : {std::string("start"), peak, std::string("relax"), std::string("end")}) {
      if (!HasAttr(n, sync.c_str())) {
        out.error = Attr(n, "id") + " has no " + sync;
        continue;
      }
      std::optional<double> t = ResolveRef(Attr(n, sync.c_str()), words, out.error);
      if (t) times.push_back(*t);
    }
    out.behaviours.push_back({Attr(n, "id"), instance, times});
  }
  xmlFreeDoc(doc);
  return out;
}

void ExpectInOrderAndOnTime(const Timeline& timeline, int track, const std::string& text) {
  const Track& tr = timeline.tracks[size_t(track)];
  std::vector<double> word_times;
  for (const TimedWord& w : tr.words) word_times.push_back(w.start);
  Resolved r = ResolveBlock(text, word_times);
  ASSERT_EQ(r.error, "") << text;
  for (const auto& [id, instance, times] : r.behaviours) {
    ASSERT_EQ(times.size(), 4u) << id << "\n" << text;
    for (size_t i = 1; i < times.size(); ++i)
      EXPECT_LE(times[i - 1], times[i] + 1e-9) << id << " sync " << i << " comes before sync " << i - 1 << "\n" << text;
    ASSERT_GE(instance, 0);
    ASSERT_LT(size_t(instance), tr.instances.size());
    const InstanceRecord* best = &tr.instances[size_t(instance)];
    double expected[4] = {best->start, best->attack_peak, best->relax, best->end};
    for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(times[i], expected[i], 1.5e-3) << id << " sync " << i << "\n" << text;
  }
}

TEST(BmlSync, SampleTimelineResolvesInOrderAtTheInstanceTimes) {
  Timeline t = testing::SampleTimeline30();
  ExpectInOrderAndOnTime(t, 0, ExportBml(t, 0));
}

TEST(BmlSync, TrackWithoutWordsUsesBlockSeconds) {
  Timeline t = testing::SampleTimeline30();
  t.tracks[0].words.clear();
  std::string text = ExportBml(t, 0);
  EXPECT_EQ(text.find("<speech"), std::string::npos);
  EXPECT_EQ(text.find("s1:"), std::string::npos) << text;
  ExpectInOrderAndOnTime(t, 0, text);
}

// A class of inputs: random words (some with gaps), instances anywhere (before the first word,
// between words, after the last), random AU kinds including head and eye AUs, and degenerate
// envelopes whose sync points coincide or sit within a millisecond of each other.
TEST(BmlSync, RandomTimelinesResolveInOrder) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0, 1);
  const int aus[] = {1, 2, 6, 12, 26, 51, 52, 54, 55, 57, 61, 62, 63, 64};
  for (int trial = 0; trial < 300; ++trial) {
    Timeline t;
    t.fps = 30;
    Track tr;
    tr.speaker = "s";
    double at = u(rng) * 3;
    int words = int(u(rng) * 8);
    for (int k = 0; k < words; ++k) {
      double len = 0.05 + u(rng) * 0.5;
      tr.words.push_back({"w" + std::to_string(k), at, at + len});
      at += len + (u(rng) < 0.3 ? u(rng) : 0) + (u(rng) < 0.1 ? 0.0004 : 0);
    }
    int instances = 1 + int(u(rng) * 5);
    for (int i = 0; i < instances; ++i) {
      InstanceRecord r;
      r.expression = "x" + std::to_string(i);
      r.emblem = r.expression;
      r.start = u(rng) * (at + 1);
      double steps[3] = {u(rng) < 0.2 ? 0 : u(rng), u(rng) < 0.2 ? 0.0003 : u(rng) * 2, u(rng) < 0.2 ? 0 : u(rng)};
      r.attack_peak = r.start + steps[0];
      r.relax = r.attack_peak + steps[1];
      r.end = r.relax + steps[2];
      r.aus.push_back({aus[size_t(u(rng) * 14) % 14], Side::None, 0.2 + u(rng) * 0.8});
      tr.instances.push_back(r);
    }
    t.duration = at + 3;
    t.tracks.push_back(tr);
    std::string text = ExportBml(t, 0);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectInOrderAndOnTime(t, 0, text);
    if (::testing::Test::HasFailure()) break;
  }
}

}  // namespace
}  // namespace mien::interop

namespace mien::interop {
namespace {

// The shipped golden blocks of samples/exports/scene.mien (tests/golden/exports/scene.{0,1}.bml),
// resolved with the word times of samples/exports/scene.words.json: ANNA speaks the first six
// words, BEN the other six.
TEST(BmlSync, SceneGoldenBlocksResolveInOrder) {
  std::string root = std::string(MIEN_INTEROP_TEST_DATA) + "/../../..";
  nlohmann::json words = nlohmann::json::parse(testing::ReadText(root + "/samples/exports/scene.words.json"));
  ASSERT_EQ(words.size(), 12u);
  for (int block = 0; block < 2; ++block) {
    std::vector<double> times;
    for (int k = 0; k < 6; ++k) times.push_back(words[size_t(block * 6 + k)]["start"].get<double>());
    std::string text = testing::ReadText(root + "/tests/golden/exports/scene." + std::to_string(block) + ".bml");
    Resolved r = ResolveBlock(text, times);
    ASSERT_EQ(r.error, "") << text;
    ASSERT_GE(r.behaviours.size(), 3u);
    for (const auto& b : r.behaviours) {
      ASSERT_EQ(b.times.size(), 4u) << b.id;
      for (size_t i = 1; i < 4; ++i) EXPECT_LE(b.times[i - 1], b.times[i] + 1e-9) << "block " << block << " " << b.id;
    }
  }
}

}  // namespace
}  // namespace mien::interop
