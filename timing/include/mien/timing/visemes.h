// From the speech's phones to mouth shapes: the viseme table (stdlib/visemes.csv and
// stdlib/viseme_phones.csv, editable data) and Cohen-Massaro coarticulation into smooth curves of
// mouth AUs, ARKit weights and viseme weights (docs/visemes.md).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mien/timing/timing.h"  // TimedPhone

namespace mien {

// One viseme: its Cohen-Massaro dominance parameters and its target value per parameter.
struct Viseme {
  std::string name;
  double dominance = 1;         // Magnitude alpha > 0.
  double before = 0.06;         // Seconds: the dominance is alpha / e this long before the phone's middle.
  double after = 0.06;          // Seconds: ... and this long after it.
  bool closure = false;         // The lips close fully at the middle of each of its phones.
  std::vector<double> targets;  // One per VisemeTable::parameters, in [0,1].
};

// The viseme table: the visemes, their parameters (mouth AUs and ARKit weights) and the phone map.
struct VisemeTable {
  // Parameter names in column order: "AU25" for an AU, an ARKit name ("jawOpen") otherwise.
  std::vector<std::string> parameters;
  std::vector<Viseme> visemes;  // visemes[0] is the rest shape "sil".
  // (alphabet, phone) -> index into `visemes`, or kNextViseme for "next".
  std::map<std::pair<std::string, std::string>, int> phones;

  static constexpr int kNextViseme = -1;
  // Index of viseme `name`, or -1.
  int Find(const std::string& name) const;
  // The AU of parameter `index` ("AU25" -> 25), or 0 for an ARKit parameter.
  int AuOf(size_t index) const;
  // The viseme of `phone` in `alphabet` after the look-up rules of viseme_phones.csv (ARPAbet
  // stress digits dropped; IPA modifiers and length marks dropped on a miss): an index into
  // `visemes`, kNextViseme, or -2 when the table does not know the phone.
  int Lookup(const std::string& alphabet, const std::string& phone) const;
};

// VisemeTable::Lookup of one alphabet's phones, each distinct phone looked up once: a speech
// says a few dozen phones over and over, and each look-up compares strings in the table's map.
// `table` must outlive it.
class PhoneVisemes {
 public:
  PhoneVisemes(const VisemeTable& table, std::string alphabet) : table_(table), alphabet_(std::move(alphabet)) {}
  // table.Lookup(alphabet, phone).
  int operator()(const std::string& phone) {
    auto it = known_.find(phone);
    if (it == known_.end()) it = known_.emplace(phone, table_.Lookup(alphabet_, phone)).first;
    return it->second;
  }

 private:
  const VisemeTable& table_;
  std::string alphabet_;
  std::unordered_map<std::string, int> known_;
};

// Where a table file is wrong: 1-based line and column, and what is wrong.
struct VisemeTableError {
  std::string file;  // The path as given.
  int line = 0, column = 0;
  std::string message;
};

// Limits checked before the work: each table file is at most this large.
constexpr std::size_t kMaxVisemeTableBytes = std::size_t{1} << 20;

// Parses the two tables' texts (visemes.csv, then viseme_phones.csv; '#' comment lines, a header
// row, columns by name; no quoting). False with `error` set at the first problem: a missing
// column, a cell count that differs from the header, a number out of range, a duplicate viseme
// or phone, a phone mapped to a viseme the first table lacks, no "sil" viseme, and a table with
// no closure viseme.
bool ParseVisemeTable(const std::string& visemes_text, const std::string& phones_text, VisemeTable& table,
                      VisemeTableError& error, const std::string& visemes_path = "visemes.csv",
                      const std::string& phones_path = "viseme_phones.csv");

// Reads `stdlib_dir`/visemes.csv and `stdlib_dir`/viseme_phones.csv (each at most
// kMaxVisemeTableBytes) and parses them; false with `error` set when either cannot be read or parsed.
bool LoadVisemeTable(const std::string& stdlib_dir, VisemeTable& table, VisemeTableError& error);

// One phone as the coarticulation sees it: its viseme and time.
struct VisemeSegment {
  int viseme = 0;  // Index into VisemeTable::visemes.
  double start = 0, end = 0;
  int phone = -1;  // Index into the phones given to MakeVisemeSegments; -1 for a filled silence.
};

// The segments of `phones` (in time order, not overlapping): each phone's viseme ("next" takes
// the following phone's; a phone the table does not know is left out and its index added to
// `unknown`, leaving its time to its neighbours), with "sil" segments filling the silences
// from 0 to `duration` (split into pieces of at most 0.25 s, so that a dominance is never too
// small to represent).
std::vector<VisemeSegment> MakeVisemeSegments(const VisemeTable& table, const std::vector<TimedPhone>& phones,
                                              const std::string& alphabet, double duration,
                                              std::vector<size_t>* unknown = nullptr);

// The mouth over time, sampled at `fps` from t = 0: frames = floor(duration * fps) + 1.
struct MouthCurves {
  double fps = 0;
  std::vector<std::vector<double>> parameters;  // [parameter][frame], as VisemeTable::parameters.
  std::vector<std::vector<double>> weights;     // [viseme][frame]: each frame's weights sum to 1.
};

// Cohen-Massaro coarticulation (Cohen & Massaro 1993, docs/visemes.md): each segment s has a
// dominance D_s(t) = alpha_s exp(-(tau / w)^2), tau = t - middle of s, w = `before` for tau < 0
// and `after` for tau >= 0; each parameter is sum_s D_s T_s / sum_s D_s and each viseme's weight
// sum over its segments of D_s / sum_s D_s. Then, for each closure segment, the mouth is pulled
// to the closure viseme's shape by a window that is 1 over the middle half of the segment and
// falls to 0 by a raised cosine over the next 30 ms each side, so the lips are shut at the
// phone's time and the curves stay smooth. Segments more than 1 s away are left out (their
// dominance is below 1e-19 of any neighbour's).
MouthCurves Coarticulate(const VisemeTable& table, const std::vector<VisemeSegment>& segments, double duration,
                         double fps);

}  // namespace mien
