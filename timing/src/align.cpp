// Aligning the script's words to a timing file's words: a global edit-distance alignment over
// normalised words, then interpolation for the script words the file does not time.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "timing_internal.h"

namespace mien {
namespace timing {

std::string NormaliseWord(std::string_view word) {
  std::string out;
  for (const std::string& part : SpokenParts(word)) out += part;
  return out;
}

namespace {

// Costs, scaled to integers. A similar-word substitution must be cheaper than a deletion plus an
// insertion (2 + 2), and a split/merged match cheaper than a substitution, so the alignment
// prefers exact evidence.
constexpr int kMatch = 0, kMerge = 1, kSubstitute = 3, kDelete = 2, kInsert = 2;
constexpr int kMaxParts = 3;  // "forty two" vs "42": up to 3 words on either side of a merge.
// Backpointer cells of one dynamic-programming table: 10 MB. Larger inputs are aligned in blocks.
constexpr size_t kMaxCells = 10000000;
constexpr int kBlock = 2000;               // Script words per block.
constexpr int kWindow = 2 * kBlock + 500;  // Timed words a block may reach.

enum Move : uint8_t { None, Exact, Substitute, Delete, Insert, Merge2, Merge3, Split2, Split3 };

struct Word {
  std::string norm;
  int id = -1;           // Equal ids for equal non-empty normal forms; -1 when empty.
  uint32_t letters = 0;  // Bit set of a-z present, a cheap filter before the edit distance.
};

Word MakeWord(std::string_view text, std::unordered_map<std::string, int>& ids) {
  Word w;
  w.norm = NormaliseWord(text);
  if (!w.norm.empty()) w.id = ids.emplace(w.norm, static_cast<int>(ids.size())).first->second;
  for (char c : w.norm)
    if (c >= 'a' && c <= 'z') w.letters |= 1u << (c - 'a');
  return w;
}

// Levenshtein distance if it is at most `limit`, else limit + 1. Runs per table cell, so short
// words use stack rows.
int BoundedDistance(const std::string& a, const std::string& b, int limit) {
  int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > limit) return limit + 1;
  constexpr int kStack = 48;
  int prev_stack[kStack + 1], cur_stack[kStack + 1];
  std::vector<int> prev_heap, cur_heap;
  int* prev = prev_stack;
  int* cur = cur_stack;
  if (m > kStack) {
    prev_heap.resize(m + 1);
    cur_heap.resize(m + 1);
    prev = prev_heap.data();
    cur = cur_heap.data();
  }
  for (int j = 0; j <= m; ++j) prev[j] = j;
  for (int i = 1; i <= n; ++i) {
    cur[0] = i;
    int best = cur[0];
    for (int j = 1; j <= m; ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      best = std::min(best, cur[j]);
    }
    if (best > limit) return limit + 1;
    std::swap(prev, cur);
  }
  return prev[m];
}

// Words longer than this match only exactly: the edit distance runs per table cell and costs
// length squared, so 3,000 x 3,000 long words once took 30 s. No spoken word is this long.
constexpr size_t kMaxSimilarLength = 40;

bool Similar(const Word& a, const Word& b) {
  if (a.norm.size() > kMaxSimilarLength || b.norm.size() > kMaxSimilarLength) return false;
  int limit = static_cast<int>(std::max(a.norm.size(), b.norm.size()) / 3);
  if (limit == 0 || a.norm.empty() || b.norm.empty()) return false;
  if (__builtin_popcount(a.letters ^ b.letters) > 2 * limit) return false;
  return BoundedDistance(a.norm, b.norm, limit) <= limit;
}

// True when `whole` is the concatenation of parts[first .. first + count).
bool IsConcat(const std::string& whole, const std::vector<Word>& parts, int first, int count) {
  size_t length = 0;
  for (int k = 0; k < count; ++k) {
    if (parts[first + k].norm.empty()) return false;
    length += parts[first + k].norm.size();
  }
  if (length != whole.size() || whole.empty()) return false;
  size_t at = 0;
  for (int k = 0; k < count; ++k) {
    const std::string& p = parts[first + k].norm;
    if (whole.compare(at, p.size(), p) != 0) return false;
    at += p.size();
  }
  return true;
}

struct Op {
  Move move;
  int script_count, timed_count;
};

// What AlignBlock reuses from one block to the next: its tables, and Similar's answers by the
// words' ids (Similar depends on the normal forms only, and equal ids are equal forms).
struct AlignScratch {
  std::vector<uint8_t> back;
  std::vector<int> similar_row;        // The script word's id for which similar_value[c] was found ...
  std::vector<uint8_t> similar_value;  // ... Similar(that word, word of id c), by c.
};

// A polynomial hash of a normal form (mod 2^64), for which the hash of a concatenation follows
// from its parts': Hash(x + y) = Hash(x) * Power(y) + Hash(y), with Power(y) = kBase^|y|.
constexpr uint64_t kBase = 0x100000001b3ULL;
uint64_t Hash(const std::string& text) {
  uint64_t h = 0;
  for (char c : text) h = h * kBase + static_cast<unsigned char>(c);
  return h;
}
uint64_t Power(const std::string& text) {
  uint64_t p = 1;
  for (size_t k = 0; k < text.size(); ++k) p *= kBase;
  return p;
}

// The concatenation of the `k` words ending before `end` in words[begin, ...): its length, or
// -1 when there are fewer than k or one is empty (an empty word takes part in no merge), and its
// hash. A merge is tried only where both agree with the word it would match, and IsConcat then
// confirms it, so the hash only saves comparisons (lengths alone agree for most short words).
struct Joined {
  int64_t length = -1;
  uint64_t hash = 0;
};
Joined Join(const std::vector<Word>& words, int begin, int end, int k) {
  Joined out;
  if (end - begin < k) return out;
  int64_t length = 0;
  for (int q = end - k; q < end; ++q) {
    if (words[q].norm.empty()) return out;
    length += static_cast<int64_t>(words[q].norm.size());
    out.hash = out.hash * Power(words[q].norm) + Hash(words[q].norm);
  }
  out.length = length;
  return out;
}

// Aligns s[s0, s0 + n) to t[t0, t0 + m). With `free_end` the alignment may stop before the end of
// the timed words (the block's text may end anywhere in the window). Returns the moves in order.
// Per cell the moves are offered in a fixed order (exact, merge and split of 2 then of 3, delete,
// insert, substitute) and the first of equal costs is kept, so the table and the path it gives
// are a function of the words alone. The loop works on per-row and per-column facts computed
// once (ids, lengths, the lengths of 2 and 3 joined words), since it runs for every cell of
// 2,000 x 4,500 per block: through the words themselves it was half of a 16,000-word compile.
std::vector<Op> AlignBlock(const std::vector<Word>& s, int s0, int n, const std::vector<Word>& t, int t0, int m,
                           bool free_end, AlignScratch& scratch) {
  const int width = m + 1;
  std::vector<uint8_t>& back = scratch.back;
  back.assign(static_cast<size_t>(n + 1) * width, None);
  // Rows i, i-1, ..., i-kMaxParts of costs, as a ring.
  constexpr int kInf = INT_MAX / 2;
  std::vector<std::vector<int>> rows(kMaxParts + 1, std::vector<int>(width, kInf));
  // Per timed column j (the word t[t0 + j - 1]): its id and length, and the lengths of it joined
  // with the one or two words before it (-1 where that is no merge).
  std::vector<int> t_id(width, -1);
  std::vector<int64_t> t_len(width, 0);
  std::vector<uint64_t> t_hash(width, 0);
  std::vector<Joined> t_cat2(width), t_cat3(width);
  for (int j = 1; j <= m; ++j) {
    const Word& c = t[t0 + j - 1];
    t_id[j] = c.id;
    t_len[j] = static_cast<int64_t>(c.norm.size());
    t_hash[j] = Hash(c.norm);
    t_cat2[j] = Join(t, t0, t0 + j, 2);
    t_cat3[j] = Join(t, t0, t0 + j, 3);
  }
  size_t ids = 0;
  for (const std::vector<Word>* words : {&s, &t})
    for (const Word& w : *words) ids = std::max(ids, static_cast<size_t>(w.id + 1));
  if (scratch.similar_row.size() < ids) {
    scratch.similar_row.assign(ids, -1);
    scratch.similar_value.assign(ids, 0);
  }
  int* const similar_row = scratch.similar_row.data();
  uint8_t* const similar_value = scratch.similar_value.data();
  // Row 0: inserts only.
  {
    std::vector<int>& cur = rows[0];
    cur[0] = 0;
    for (int j = 1; j <= m; ++j) {
      cur[j] = cur[j - 1] + kInsert;
      back[j] = Insert;
    }
  }
  for (int i = 1; i <= n; ++i) {
    int* const cur = rows[i % (kMaxParts + 1)].data();
    const int* const up1 = rows[(i - 1) % (kMaxParts + 1)].data();
    const int* const up2 = rows[(i + kMaxParts + 1 - 2) % (kMaxParts + 1)].data();  // Read only when i >= 2.
    const int* const up3 = rows[(i + kMaxParts + 1 - 3) % (kMaxParts + 1)].data();  // Read only when i >= 3.
    uint8_t* const b = &back[static_cast<size_t>(i) * width];
    const Word& a = s[s0 + i - 1];
    const int a_id = a.id;
    const int64_t a_len = static_cast<int64_t>(a.norm.size());
    const uint64_t a_hash = Hash(a.norm);
    const Joined s_cat2 = Join(s, s0, s0 + i, 2), s_cat3 = Join(s, s0, s0 + i, 3);
    cur[0] = up1[0] + kDelete;
    b[0] = Delete;
    for (int j = 1; j <= m; ++j) {
      const int diagonal = up1[j - 1];
      const int c_id = t_id[j];
      const bool exact = a_id >= 0 && a_id == c_id;
      int best = exact ? diagonal + kMatch : kInf;
      uint8_t move = exact ? Exact : None;
      auto offer = [&](int cost, Move what) {
        if (cost < best) {
          best = cost;
          move = what;
        }
      };
      // Merges and splits are rare: one test of the four hashes before any of them is tried.
      if ((t_cat2[j].hash == a_hash) | (s_cat2.hash == t_hash[j]) | (t_cat3[j].hash == a_hash) |
          (s_cat3.hash == t_hash[j])) {
        if (t_cat2[j].hash == a_hash && t_cat2[j].length == a_len && IsConcat(a.norm, t, t0 + j - 2, 2))
          offer(up1[j - 2] + kMerge, Merge2);
        if (s_cat2.hash == t_hash[j] && s_cat2.length == t_len[j] && IsConcat(t[t0 + j - 1].norm, s, s0 + i - 2, 2))
          offer(up2[j - 1] + kMerge, Split2);
        if (t_cat3[j].hash == a_hash && t_cat3[j].length == a_len && IsConcat(a.norm, t, t0 + j - 3, 3))
          offer(up1[j - 3] + kMerge, Merge3);
        if (s_cat3.hash == t_hash[j] && s_cat3.length == t_len[j] && IsConcat(t[t0 + j - 1].norm, s, s0 + i - 3, 3))
          offer(up3[j - 1] + kMerge, Split3);
      }
      // Delete and insert as selects, not branches (which way they go is data, not pattern).
      const int deleted = up1[j] + kDelete;
      move = deleted < best ? static_cast<uint8_t>(Delete) : move;
      best = deleted < best ? deleted : best;
      const int inserted = cur[j - 1] + kInsert;
      move = inserted < best ? static_cast<uint8_t>(Insert) : move;
      best = inserted < best ? inserted : best;
      // The edit distance is the expensive test: only when a substitution would win.
      if (diagonal + kSubstitute < best && a_id != c_id && a_id >= 0 && c_id >= 0) {
        if (similar_row[c_id] != a_id) {
          similar_row[c_id] = a_id;
          similar_value[c_id] = Similar(a, t[t0 + j - 1]) ? 1 : 0;
        }
        if (similar_value[c_id]) offer(diagonal + kSubstitute, Substitute);
      }
      cur[j] = best;
      b[j] = move;
    }
  }
  int i = n, j = m;
  if (free_end) {
    const std::vector<int>& last = rows[n % (kMaxParts + 1)];
    j = static_cast<int>(std::min_element(last.begin(), last.end()) - last.begin());
  }
  std::vector<Op> ops;
  while (i > 0 || j > 0) {
    Move move = static_cast<Move>(back[static_cast<size_t>(i) * width + j]);
    Op op{move, 0, 0};
    switch (move) {
      case Exact:
      case Substitute: op.script_count = op.timed_count = 1; break;
      case Delete: op.script_count = 1; break;
      case Insert: op.timed_count = 1; break;
      case Merge2: op.script_count = 1, op.timed_count = 2; break;
      case Merge3: op.script_count = 1, op.timed_count = 3; break;
      case Split2: op.script_count = 2, op.timed_count = 1; break;
      case Split3: op.script_count = 3, op.timed_count = 1; break;
      case None: op = i > 0 ? Op{Delete, 1, 0} : Op{Insert, 0, 1}; break;  // Unreachable guard.
    }
    ops.push_back(op);
    i -= op.script_count;
    j -= op.timed_count;
  }
  std::reverse(ops.begin(), ops.end());
  return ops;
}

// The whole alignment, in bounded memory: one table when it fits in kMaxCells, else blocks of
// kBlock script words against a window of timed words, keeping the first half of each block's
// alignment (its end is least certain) and continuing from there.
std::vector<Op> AlignAll(const std::vector<Word>& s, const std::vector<Word>& t) {
  std::vector<Op> all;
  AlignScratch scratch;
  int i0 = 0, j0 = 0;
  const int n = static_cast<int>(s.size()), m = static_cast<int>(t.size());
  while (true) {
    int rn = n - i0, rm = m - j0;
    if (rn == 0) {
      all.insert(all.end(), static_cast<size_t>(rm), Op{Insert, 0, 1});
      return all;
    }
    if (static_cast<size_t>(rn + 1) * static_cast<size_t>(rm + 1) <= kMaxCells) {
      std::vector<Op> ops = AlignBlock(s, i0, rn, t, j0, rm, false, scratch);
      all.insert(all.end(), ops.begin(), ops.end());
      return all;
    }
    int bn = std::min(rn, kBlock);
    int bm = std::min(rm, kWindow);
    std::vector<Op> ops = AlignBlock(s, i0, bn, t, j0, bm, true, scratch);
    int keep = bn == rn ? bn : bn / 2;
    int si = 0, tj = 0;
    for (const Op& op : ops) {
      if (si >= keep) break;
      // A merge spanning the cut is kept whole: blocks never split an op.
      all.push_back(op);
      si += op.script_count;
      tj += op.timed_count;
    }
    i0 += si;
    j0 += tj;
  }
}

}  // namespace
}  // namespace timing

WordAlignment AlignWords(const std::vector<SpeechToken>& tokens, const std::vector<TimedWord>& timed,
                         const SpeechRate& rate) {
  using namespace timing;
  WordAlignment result;
  std::vector<const SpeechToken*> script;
  for (const SpeechToken& token : tokens)
    if (token.kind == SpeechToken::Kind::Word) script.push_back(&token);
  const int n = static_cast<int>(script.size());
  std::vector<Word> s, t;
  s.reserve(n);
  t.reserve(timed.size());
  std::unordered_map<std::string, int> ids;
  for (const SpeechToken* token : script) s.push_back(MakeWord(token->text, ids));
  for (const TimedWord& w : timed) t.push_back(MakeWord(w.text, ids));

  result.times.resize(n);
  std::vector<bool> anchored(n, false);
  std::vector<int> syllables(n);
  for (int i = 0; i < n; ++i) {
    result.times[i].text = script[i]->text;
    syllables[i] = std::max(1, CountSyllables(script[i]->text));
  }
  int i = 0, j = 0;
  for (const Op& op : AlignAll(s, t)) {
    if (op.move == Insert) {
      result.extra.push_back(j);
    } else if (op.move != Delete) {
      double start = timed[j].start, end = timed[j + op.timed_count - 1].end;
      if (std::isfinite(start) && std::isfinite(end) && start <= end) {
        // Several script words in one timed word share it by syllables.
        int total = 0;
        for (int k = 0; k < op.script_count; ++k) total += syllables[i + k];
        int done = 0;
        for (int k = 0; k < op.script_count; ++k) {
          TimedWord& w = result.times[i + k];
          w.start = start + (end - start) * done / total;
          done += syllables[i + k];
          w.end = start + (end - start) * done / total;
          anchored[i + k] = true;
        }
      }
    }
    i += op.script_count;
    j += op.timed_count;
  }
  for (int k = 0; k < n; ++k)
    if (!anchored[k]) result.missing.push_back(k);

  if (result.missing.size() == static_cast<size_t>(n)) {
    // Nothing to hold on to: the text model times everything.
    std::vector<TimedWord> model = TimeByTextModel(tokens, rate);
    for (int k = 0; k < n; ++k) result.times[k] = model[k];
    return result;
  }
  const double per_second = ModelRate(rate);
  for (int a = 0; a < n;) {
    if (anchored[a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b < n && !anchored[b]) ++b;
    int run = 0;
    for (int k = a; k < b; ++k) run += syllables[k];
    double from, to;
    if (a > 0 && b < n) {
      from = result.times[a - 1].end;
      to = std::max(from, result.times[b].start);
    } else if (a > 0) {
      from = result.times[a - 1].end;  // After the last timed word: the model's rate.
      to = from + run / per_second;
    } else {
      to = result.times[b].start;  // Before the first timed word: the model's rate, not before 0.
      from = std::max(0.0, to - run / per_second);
    }
    int done = 0;
    for (int k = a; k < b; ++k) {
      result.times[k].start = from + (to - from) * done / run;
      done += syllables[k];
      result.times[k].end = from + (to - from) * done / run;
    }
    a = b;
  }
  return result;
}

}  // namespace mien
