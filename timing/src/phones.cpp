// Phones for speech that has none of its own: English spelling rules to ARPAbet, and spreading a
// word's phones over its interval.
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "mien/timing/timing.h"
#include "timing_internal.h"

namespace mien {
namespace {

struct Rule {
  const char* letters;
  const char* phones;  // Space-separated ARPAbet; empty: silent.
};

// Longest match first; the order within one length does not matter. The vowels are the short
// ones (a as in "cat"), since the rules see no syllable structure; the mouth shape, not the
// pronunciation, is what the visemes need, and a wrong vowel is still an open mouth.
constexpr Rule kRules[] = {
    {"tch", "CH"}, {"igh", "AY"}, {"sch", "S K"}, {"th", "TH"},   {"sh", "SH"},   {"ch", "CH"}, {"ph", "F"},
    {"wh", "W"},   {"ng", "NG"},  {"ck", "K"},    {"qu", "K W"},  {"kn", "N"},    {"wr", "R"},  {"gh", ""},
    {"ee", "IY"},  {"ea", "IY"},  {"ie", "IY"},   {"oo", "UW"},   {"ou", "AW"},   {"ow", "OW"}, {"oa", "OW"},
    {"ai", "EY"},  {"ay", "EY"},  {"ei", "EY"},   {"oi", "OY"},   {"oy", "OY"},   {"au", "AO"}, {"aw", "AO"},
    {"er", "ER"},  {"ir", "ER"},  {"ur", "ER"},   {"ar", "AA R"}, {"or", "AO R"}, {"a", "AE"},  {"e", "EH"},
    {"i", "IH"},   {"o", "AA"},   {"u", "AH"},    {"y", "IY"},    {"b", "B"},     {"c", "K"},   {"d", "D"},
    {"f", "F"},    {"g", "G"},    {"h", "HH"},    {"j", "JH"},    {"k", "K"},     {"l", "L"},   {"m", "M"},
    {"n", "N"},    {"p", "P"},    {"q", "K"},     {"r", "R"},     {"s", "S"},     {"t", "T"},   {"v", "V"},
    {"w", "W"},    {"x", "K S"},  {"z", "Z"},
};

// A phone whose first two letters are an ARPAbet vowel's ("AH", "AH0"). Runs twice per phone of
// every word: two bytes compared to the vowels' pairs, without a string comparison each.
bool IsVowelPhone(const std::string& phone) {
  static constexpr char kVowels[][2] = {{'A', 'A'}, {'A', 'E'}, {'A', 'H'}, {'A', 'O'}, {'A', 'W'},
                                        {'A', 'Y'}, {'E', 'H'}, {'E', 'R'}, {'E', 'Y'}, {'I', 'H'},
                                        {'I', 'Y'}, {'O', 'W'}, {'O', 'Y'}, {'U', 'H'}, {'U', 'W'}};
  if (phone.size() < 2) return false;
  for (const auto& v : kVowels)
    if (phone[0] == v[0] && phone[1] == v[1]) return true;
  return false;
}

void Append(std::vector<std::string>& out, const char* phones) {
  for (const char* p = phones; *p;) {
    const char* space = std::strchr(p, ' ');
    size_t n = space ? static_cast<size_t>(space - p) : std::strlen(p);
    // A doubled letter ("ll", "mm") is one sound.
    std::string phone(p, n);
    if (out.empty() || out.back() != phone) out.push_back(std::move(phone));
    p += n + (space ? 1 : 0);
  }
}

}  // namespace

std::vector<std::string> LetterPhones(const std::string& word) {
  std::vector<std::string> out;
  for (const std::string& part : timing::SpokenParts(word)) {
    // SpokenParts gives lowercase letter runs; anything beyond ASCII letters has no rule and is skipped.
    std::string letters;
    for (char c : part)
      if (c >= 'a' && c <= 'z') letters += c;
    // A final e after a consonant is silent ("made", "time"), unless it is the only vowel ("me").
    if (letters.size() > 2 && letters.back() == 'e' && std::strchr("aeiouy", letters[letters.size() - 2]) == nullptr &&
        letters.find_first_of("aiouy") != std::string::npos)
      letters.pop_back();
    for (size_t i = 0; i < letters.size();) {
      // y starts a word as a consonant ("yes").
      if (i == 0 && letters[i] == 'y' && letters.size() > 1) {
        Append(out, "Y");
        ++i;
        continue;
      }
      size_t matched = 0;
      const std::string_view rest = std::string_view(letters).substr(i);
      for (const Rule& rule : kRules) {
        // The first letter decides most rules: no length or comparison for the others.
        if (rule.letters[0] != rest[0]) continue;
        const std::string_view rule_letters(rule.letters);
        if (rest.substr(0, rule_letters.size()) == rule_letters) {
          matched = rule_letters.size();
          Append(out, rule.phones);
          break;
        }
      }
      i += matched ? matched : 1;
    }
  }
  return out;
}

std::vector<TimedPhone> SpreadPhones(const std::vector<std::string>& phones, double start, double end, int word) {
  std::vector<TimedPhone> out;
  if (phones.empty() || !(end > start)) return out;
  double total = 0;
  for (const std::string& p : phones) total += IsVowelPhone(p) ? 2 : 1;
  double acc = 0, t = start;
  for (size_t i = 0; i < phones.size(); ++i) {
    acc += IsVowelPhone(phones[i]) ? 2 : 1;
    double next = i + 1 == phones.size() ? end : start + (end - start) * acc / total;
    if (next > t) out.push_back(TimedPhone{phones[i], t, next, word});
    t = next;
  }
  return out;
}

}  // namespace mien
