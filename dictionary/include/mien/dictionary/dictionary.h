// The nonverbal dictionary: the FACS AU catalogue and the expression entries (emblem, syntax =
// AUs, semantics = meaning and usage), with case-insensitive lookup by name, emblem or alias.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mien/base/source.h"
#include "mien/timeline/timeline.h"  // Side

namespace mien {

// One Action Unit of the catalogue (stdlib/facs.mien).
struct AuInfo {
  int au = 0;
  std::string name;  // "Inner Brow Raiser"
  std::string muscle;
  std::string region;            // brow, eyes, lids, nose, cheeks, mouth, lips, jaw, chin, head, gaze, ...
  bool sides = true;             // Can be scored on one side (L12).
  std::vector<int> excludes;     // Physically exclusive: never active together.
  std::vector<int> antagonists;  // Antagonistic but combinable.
  std::string module;
  SourceRange range;
};

// Which side(s) an entry's AU drives. Both expands to Left and Right for AUs with sides.
enum class Laterality { Both, Left, Right };

// One AU of an expression's syntax with its peak intensity in [0,1].
struct AuSpec {
  int au = 0;
  Laterality laterality = Laterality::Both;
  double intensity = 1.0;
  SourceRange range;
};

// Where an expression belongs in a sentence or turn (the grammar's placement rules).
enum class Placement { Any, TurnStart, TurnEnd, SentenceStart, SentenceEnd, QuestionEnd };
const char* PlacementName(Placement placement);
std::optional<Placement> ParsePlacement(const std::string& text);

// One dictionary entry.
struct Expression {
  std::string name;                  // Canonical name; also an emblem.
  std::vector<std::string> emblems;  // Further emblems (synonyms).
  std::vector<std::string> aliases;  // Emoticons (":-)").
  std::vector<AuSpec> aus;
  double onset = 0.3, apex = 1.0, offset = 0.5;  // Default timing, seconds.
  std::string category = "emotion";
  std::string meaning, usage, source;
  std::vector<std::string> opposes;  // Semantic opposites (entry names).
  std::vector<std::string> follows;  // "Usually follows" hints (entry names).
  Placement placement = Placement::Any;
  std::optional<double> max_hold;  // Longest plausible apex; default by category.
  std::string module;              // Module that defined it.
  bool is_override = false;
  SourceRange range;                                   // The entry's name in its module.
  std::map<std::string, SourceRange> relation_ranges;  // Where each relation target was written.
};

// Default longest plausible apex (seconds) for a category.
double DefaultMaxHold(const std::string& category);

// Entries per dictionary, whatever they are read from (definitions, JSON): far above any real one
// (the stdlib has a few hundred), low enough that lookups and checks stay fast on hostile input.
inline constexpr size_t kMaxDictionaryEntries = 100000;

// The catalogue plus the entries, indexed for lookup.
class Dictionary {
 public:
  // Adds or replaces (override) an entry; keeps the index current, the new entry taking over
  // names, emblems and aliases it shares with earlier ones. Returns its index.
  int Add(Expression entry);
  void AddAu(AuInfo info);

  // Entry by name, emblem or alias, compared case-insensitively; nullptr if none.
  const Expression* Lookup(const std::string& name) const;
  // Entry by canonical name only (case-insensitive).
  const Expression* FindByName(const std::string& name) const;
  const AuInfo* FindAu(int au) const;
  // Up to `max` names, emblems or aliases closest to `name` by edit distance (for "did you mean").
  std::vector<std::string> Suggest(const std::string& name, size_t max = 3) const;
  // Whether AUs a and b are physically exclusive (either lists the other).
  bool Excludes(int a, int b) const;
  bool Antagonistic(int a, int b) const;

  const std::vector<Expression>& entries() const { return entries_; }
  const std::map<int, AuInfo>& aus() const { return aus_; }
  std::vector<std::string>& modules() { return modules_; }
  const std::vector<std::string>& modules() const { return modules_; }

 private:
  void Index(int index);
  std::vector<Expression> entries_;
  std::map<int, AuInfo> aus_;
  std::map<std::string, int> by_key_;   // lowercased name/emblem/alias -> entry index
  std::map<std::string, int> by_name_;  // lowercased canonical name -> entry index
  std::vector<std::string> modules_;    // In load order.
};

// One entry found by SearchEntries or EntriesWithAu, with how well it matched.
struct SearchHit {
  const Expression* entry = nullptr;
  int score = 0;  // Higher is better: a name or emblem match outranks a word of the meaning.
};

// Entries for a writer's words (`mien dict search`), best first: a name or emblem equal to a
// word of `query` first, then names and emblems containing it, then entries whose meaning and
// usage mention it. Words are compared by stem ("excited" finds "excitement"), and common
// words a writer uses map to the dictionary's terms ("jealous" -> envy, contempt; "not sure" ->
// doubt, uncertainty), which count for less than the word itself.
std::vector<SearchHit> SearchEntries(const Dictionary& dictionary, const std::string& query);

// Entries that drive AU `au`, strongest first (`mien dict search --au 12`).
std::vector<SearchHit> EntriesWithAu(const Dictionary& dictionary, int au);

// The categories the entries use, sorted (for listings and "no entry has category X" messages).
std::vector<std::string> Categories(const Dictionary& dictionary);

// Lowercases ASCII letters (names are ASCII by the grammar; aliases are compared byte-wise).
std::string Fold(const std::string& text);

// Levenshtein distance, bounded: returns a value > limit as soon as it exceeds `limit`.
size_t EditDistance(const std::string& a, const std::string& b, size_t limit);

// FACS intensity letter A-E as a weight in [0,1]: A 0.2, B 0.4, C 0.6, D 0.8, E 1.0.
std::optional<double> IntensityFromLetter(char letter);

}  // namespace mien
