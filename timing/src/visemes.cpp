// The viseme table's reader and the Cohen-Massaro coarticulation (docs/visemes.md).
#include "mien/timing/visemes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "mien/base/file_io.h"

namespace mien {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSilence = 0.25;       // Longest filled silence segment (MakeVisemeSegments).
constexpr double kReach = 1.0;             // Seconds beyond which a segment is left out.
constexpr double kClosureRamp = 0.03;      // Raised-cosine ramp of a closure window, each side.
constexpr double kMinWidth = 0.005;        // Dominance widths (before, after) of at least 5 ms ...
constexpr double kMaxWidth = 1.0;          // ... and at most 1 s.
constexpr size_t kMaxTableCells = 100000;  // Far above 15 visemes x 30 parameters, 300 phones x 3.

struct Cell {
  std::string text;
  int column = 1;  // 1-based, in bytes.
};

struct Row {
  int line = 0;
  std::vector<Cell> cells;
};

std::string_view TrimView(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits a table into rows of trimmed cells, skipping blank and '#' lines.
bool SplitTable(const std::string& text, const std::string& path, std::vector<Row>& rows, VisemeTableError& error) {
  size_t cells = 0;
  int line = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string_view content(text.data() + pos, eol - pos);
    ++line;
    std::string_view trimmed = TrimView(content);
    if (!trimmed.empty() && trimmed.front() != '#') {
      Row row;
      row.line = line;
      size_t start = 0;
      for (;;) {
        size_t comma = content.find(',', start);
        std::string_view raw =
            content.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        std::string_view cell = TrimView(raw);
        int column = static_cast<int>(start + static_cast<size_t>(cell.data() - raw.data())) + 1;
        row.cells.push_back(Cell{std::string(cell), column});
        if (++cells > kMaxTableCells) {
          error = {path, line, 1, "the table has more than " + std::to_string(kMaxTableCells) + " cells (the limit)"};
          return false;
        }
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      rows.push_back(std::move(row));
    }
    pos = eol + 1;
  }
  if (rows.empty()) {
    error = {path, 1, 1, "the table is empty: it needs a header row"};
    return false;
  }
  for (const Row& row : rows)
    if (row.cells.size() != rows.front().cells.size()) {
      error = {path, row.line, 1,
               "the row has " + std::to_string(row.cells.size()) + " cells, the header " +
                   std::to_string(rows.front().cells.size())};
      return false;
    }
  return true;
}

int ColumnOf(const Row& header, const std::string& name) {
  for (size_t i = 0; i < header.cells.size(); ++i)
    if (header.cells[i].text == name) return static_cast<int>(i);
  return -1;
}

bool Require(const Row& header, const std::vector<std::string>& names, const std::string& path,
             VisemeTableError& error) {
  for (const std::string& name : names)
    if (ColumnOf(header, name) < 0) {
      error = {path, header.line, 1, "the header has no column '" + name + "'"};
      return false;
    }
  return true;
}

// A number in [low, high] (an empty cell is `empty_value` when `empty_ok`).
bool Number(const Row& row, int column, const std::string& path, double low, double high, bool empty_ok, double& value,
            VisemeTableError& error, const std::string& name) {
  const Cell& cell = row.cells[static_cast<size_t>(column)];
  if (cell.text.empty() && empty_ok) {
    value = 0;
    return true;
  }
  double v = 0;
  auto [end, ec] = std::from_chars(cell.text.data(), cell.text.data() + cell.text.size(), v);
  if (cell.text.empty() || ec != std::errc() || end != cell.text.data() + cell.text.size() || !std::isfinite(v)) {
    error = {path, row.line, cell.column, "column '" + name + "': '" + cell.text + "' is not a number"};
    return false;
  }
  if (v < low || v > high) {
    error = {path, row.line, cell.column,
             fmt::format("column '{}': {} is outside [{:g}, {:g}]", name, cell.text, low, high)};
    return false;
  }
  value = v;
  return true;
}

bool IsAuName(const std::string& name) {
  if (name.size() < 3 || name.compare(0, 2, "AU") != 0) return false;
  return std::all_of(name.begin() + 2, name.end(), [](char c) { return c >= '0' && c <= '9'; }) && name.size() <= 4;
}

// An IPA phone without its modifier letters and combining marks: "tʲ" -> "t", "iː" -> "i", "n̩" -> "n".
std::string StripIpaModifiers(const std::string& phone) {
  std::string out;
  for (size_t i = 0; i < phone.size();) {
    unsigned char c = static_cast<unsigned char>(phone[i]);
    size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    n = std::min(n, phone.size() - i);
    char32_t cp = c;
    if (n == 2) cp = ((c & 0x1Fu) << 6) | (static_cast<unsigned char>(phone[i + 1]) & 0x3Fu);
    if (n == 3)
      cp = ((c & 0x0Fu) << 12) | ((static_cast<unsigned char>(phone[i + 1]) & 0x3Fu) << 6) |
           (static_cast<unsigned char>(phone[i + 2]) & 0x3Fu);
    // U+02B0-02FF spacing modifier letters (ʰ ʲ ʷ ː ˞), U+0300-036F combining marks.
    bool modifier = cp >= 0x02B0 && cp <= 0x036F;
    if (!modifier) out.append(phone, i, n);
    i += n;
  }
  return out;
}

double Dominance(const Viseme& v, double tau) {
  double w = tau < 0 ? v.before : v.after;
  double x = tau / w;
  return v.dominance * std::exp(-x * x);
}

// The closure window of a segment: 1 over its middle half, a raised cosine to 0 over kClosureRamp.
double ClosureWindow(const VisemeSegment& s, double t) {
  double middle = 0.5 * (s.start + s.end);
  double core = 0.25 * (s.end - s.start);
  double d = std::abs(t - middle) - core;
  if (d <= 0) return 1;
  if (d >= kClosureRamp) return 0;
  return 0.5 * (1 + std::cos(kPi * d / kClosureRamp));
}

}  // namespace

int VisemeTable::Find(const std::string& name) const {
  for (size_t i = 0; i < visemes.size(); ++i)
    if (visemes[i].name == name) return static_cast<int>(i);
  return -1;
}

int VisemeTable::AuOf(size_t index) const {
  const std::string& name = parameters[index];
  return IsAuName(name) ? std::stoi(name.substr(2)) : 0;
}

int VisemeTable::Lookup(const std::string& alphabet, const std::string& phone) const {
  auto find = [&](const std::string& name) {
    auto it = phones.find({alphabet, name});
    return it == phones.end() ? -2 : it->second;
  };
  int found = find(phone);
  if (found != -2) return found;
  if (alphabet == kPhonesArpabet) {
    std::string base = phone;
    while (!base.empty() && base.back() >= '0' && base.back() <= '9') base.pop_back();
    return find(base);
  }
  if (alphabet == kPhonesIpa) {
    std::string base = StripIpaModifiers(phone);
    return base == phone ? -2 : find(base);
  }
  return -2;
}

bool ParseVisemeTable(const std::string& visemes_text, const std::string& phones_text, VisemeTable& table,
                      VisemeTableError& error, const std::string& visemes_path, const std::string& phones_path) {
  table = VisemeTable{};
  std::vector<Row> rows;
  if (!SplitTable(visemes_text, visemes_path, rows, error)) return false;
  const Row& header = rows.front();
  if (!Require(header, {"viseme", "dominance", "before", "after", "closure"}, visemes_path, error)) return false;
  const int name_col = ColumnOf(header, "viseme"), dom_col = ColumnOf(header, "dominance"),
            before_col = ColumnOf(header, "before"), after_col = ColumnOf(header, "after"),
            closure_col = ColumnOf(header, "closure");
  std::vector<int> parameter_cols;
  std::set<std::string> seen_columns;
  for (size_t i = 0; i < header.cells.size(); ++i) {
    const Cell& cell = header.cells[i];
    if (!seen_columns.insert(cell.text).second) {
      error = {visemes_path, header.line, cell.column, "the column '" + cell.text + "' is given twice"};
      return false;
    }
    if (static_cast<int>(i) == name_col || static_cast<int>(i) == dom_col || static_cast<int>(i) == before_col ||
        static_cast<int>(i) == after_col || static_cast<int>(i) == closure_col)
      continue;
    if (cell.text.empty()) {
      error = {visemes_path, header.line, cell.column, "a column has no name"};
      return false;
    }
    if (cell.text.compare(0, 2, "AU") == 0 && !IsAuName(cell.text)) {
      error = {visemes_path, header.line, cell.column, "'" + cell.text + "' is not an AU column (AU1 to AU99)"};
      return false;
    }
    table.parameters.push_back(cell.text);
    parameter_cols.push_back(static_cast<int>(i));
  }
  for (size_t r = 1; r < rows.size(); ++r) {
    const Row& row = rows[r];
    Viseme v;
    const Cell& name = row.cells[static_cast<size_t>(name_col)];
    v.name = name.text;
    if (v.name.empty() || v.name == "next") {
      error = {visemes_path, row.line, name.column,
               v.name.empty() ? "the viseme has no name" : "'next' is not a viseme name (it means the next phone's)"};
      return false;
    }
    if (table.Find(v.name) >= 0) {
      error = {visemes_path, row.line, name.column, "the viseme '" + v.name + "' is given twice"};
      return false;
    }
    double closure = 0;
    if (!Number(row, dom_col, visemes_path, 1e-3, 1e3, false, v.dominance, error, "dominance") ||
        !Number(row, before_col, visemes_path, kMinWidth, kMaxWidth, false, v.before, error, "before") ||
        !Number(row, after_col, visemes_path, kMinWidth, kMaxWidth, false, v.after, error, "after") ||
        !Number(row, closure_col, visemes_path, 0, 1, false, closure, error, "closure"))
      return false;
    if (closure != 0 && closure != 1) {
      const Cell& cell = row.cells[static_cast<size_t>(closure_col)];
      error = {visemes_path, row.line, cell.column, "column 'closure': '" + cell.text + "' is not 0 or 1"};
      return false;
    }
    v.closure = closure == 1;
    for (size_t p = 0; p < parameter_cols.size(); ++p) {
      double target = 0;
      if (!Number(row, parameter_cols[p], visemes_path, 0, 1, true, target, error, table.parameters[p])) return false;
      v.targets.push_back(target);
    }
    table.visemes.push_back(std::move(v));
  }
  int sil = table.Find("sil");
  if (sil < 0) {
    error = {visemes_path, header.line, 1, "the table has no 'sil' viseme (the mouth at rest)"};
    return false;
  }
  std::rotate(table.visemes.begin(), table.visemes.begin() + sil, table.visemes.begin() + sil + 1);
  if (std::none_of(table.visemes.begin(), table.visemes.end(), [](const Viseme& v) { return v.closure; })) {
    error = {visemes_path, header.line, 1, "no viseme has closure 1: the lips would never close (PP, for p b m)"};
    return false;
  }

  std::vector<Row> phone_rows;
  if (!SplitTable(phones_text, phones_path, phone_rows, error)) return false;
  if (!Require(phone_rows.front(), {"alphabet", "phone", "viseme"}, phones_path, error)) return false;
  const int alphabet_col = ColumnOf(phone_rows.front(), "alphabet"), phone_col = ColumnOf(phone_rows.front(), "phone"),
            viseme_col = ColumnOf(phone_rows.front(), "viseme");
  for (size_t r = 1; r < phone_rows.size(); ++r) {
    const Row& row = phone_rows[r];
    const Cell& alphabet = row.cells[static_cast<size_t>(alphabet_col)];
    const Cell& phone = row.cells[static_cast<size_t>(phone_col)];
    const Cell& viseme = row.cells[static_cast<size_t>(viseme_col)];
    if (alphabet.text != kPhonesEspeak && alphabet.text != kPhonesArpabet && alphabet.text != kPhonesIpa) {
      error = {phones_path, row.line, alphabet.column,
               "unknown alphabet '" + alphabet.text + "'; expected espeak, arpabet or ipa"};
      return false;
    }
    if (phone.text.empty()) {
      error = {phones_path, row.line, phone.column, "the phone is empty"};
      return false;
    }
    int index = viseme.text == "next" ? VisemeTable::kNextViseme : table.Find(viseme.text);
    if (index == -1 && viseme.text != "next") {
      error = {phones_path, row.line, viseme.column, "'" + viseme.text + "' is not a viseme of " + visemes_path};
      return false;
    }
    if (!table.phones.emplace(std::make_pair(alphabet.text, phone.text), index).second) {
      error = {phones_path, row.line, phone.column,
               "the " + alphabet.text + " phone '" + phone.text + "' is given twice"};
      return false;
    }
  }
  return true;
}

bool LoadVisemeTable(const std::string& stdlib_dir, VisemeTable& table, VisemeTableError& error) {
  const std::string paths[2] = {stdlib_dir + "/visemes.csv", stdlib_dir + "/viseme_phones.csv"};
  std::string texts[2];
  for (int i = 0; i < 2; ++i) {
    ReadError read = ReadFileLimited(paths[i], texts[i], kMaxVisemeTableBytes);
    if (read != ReadError::None) {
      error = {paths[i], 0, 0, "cannot read the viseme table: " + ReadErrorText(read, kMaxVisemeTableBytes)};
      return false;
    }
  }
  return ParseVisemeTable(texts[0], texts[1], table, error, paths[0], paths[1]);
}

std::vector<VisemeSegment> MakeVisemeSegments(const VisemeTable& table, const std::vector<TimedPhone>& phones,
                                              const std::string& alphabet, double duration,
                                              std::vector<size_t>* unknown) {
  std::vector<VisemeSegment> out;
  auto silence = [&](double from, double to) {
    if (!(to - from > 1e-6)) return;
    int pieces = static_cast<int>(std::ceil((to - from) / kMaxSilence));
    for (int k = 0; k < pieces; ++k)
      out.push_back(VisemeSegment{0, from + (to - from) * k / pieces, from + (to - from) * (k + 1) / pieces, -1});
  };
  // "next": the viseme of the following known phone, or silence at the end.
  std::vector<int> visemes(phones.size());
  int following = 0;
  PhoneVisemes lookup(table, alphabet);
  for (size_t i = phones.size(); i-- > 0;) {
    int v = lookup(phones[i].name);
    if (v == VisemeTable::kNextViseme) v = following;
    visemes[i] = v;
    if (v >= 0 && phones[i].end > phones[i].start) following = v;
  }
  double t = 0;  // Where the last phone (known or not) ended.
  for (size_t i = 0; i < phones.size(); ++i) {
    const TimedPhone& p = phones[i];
    if (!(p.end > p.start) || p.start < t - 1e-9) continue;  // Overlapping or empty: not a shape of its own.
    silence(t, p.start);
    t = p.end;
    if (visemes[i] < 0) {
      if (unknown) unknown->push_back(i);
      continue;
    }
    out.push_back(VisemeSegment{visemes[i], p.start, p.end, static_cast<int>(i)});
  }
  silence(t, std::max(t, duration));
  return out;
}

MouthCurves Coarticulate(const VisemeTable& table, const std::vector<VisemeSegment>& segments, double duration,
                         double fps) {
  MouthCurves out;
  out.fps = fps;
  const size_t frames = static_cast<size_t>(std::floor(std::max(0.0, duration) * fps)) + 1;
  const size_t parameter_count = table.parameters.size();
  out.parameters.assign(parameter_count, std::vector<double>(frames, 0.0));
  out.weights.assign(table.visemes.size(), std::vector<double>(frames, 0.0));
  std::vector<double> sum(parameter_count), weight(table.visemes.size());
  size_t first = 0;  // Segments are in time order: the window [first, ...) slides forward.
  for (size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    while (first < segments.size() && segments[first].end < t - kReach) ++first;
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(weight.begin(), weight.end(), 0.0);
    double total = 0;
    for (size_t s = first; s < segments.size() && segments[s].start <= t + kReach; ++s) {
      const VisemeSegment& seg = segments[s];
      const Viseme& v = table.visemes[static_cast<size_t>(seg.viseme)];
      double d = Dominance(v, t - 0.5 * (seg.start + seg.end));
      total += d;
      weight[static_cast<size_t>(seg.viseme)] += d;
      for (size_t p = 0; p < parameter_count; ++p) sum[p] += d * v.targets[p];
    }
    if (!(total > 0)) {
      weight.assign(weight.size(), 0.0);  // Nothing near (no segments): the mouth at rest.
      weight[0] = 1;
      total = 1;
      std::fill(sum.begin(), sum.end(), 0.0);
      for (size_t p = 0; p < parameter_count; ++p) sum[p] = table.visemes[0].targets[p];
    }
    for (size_t p = 0; p < parameter_count; ++p) out.parameters[p][f] = sum[p] / total;
    for (size_t v = 0; v < weight.size(); ++v) out.weights[v][f] = weight[v] / total;
    // The lips close on a closure phone whatever its neighbours: pull towards its shape.
    for (size_t s = first; s < segments.size() && segments[s].start <= t + kReach; ++s) {
      const VisemeSegment& seg = segments[s];
      const Viseme& v = table.visemes[static_cast<size_t>(seg.viseme)];
      if (!v.closure) continue;
      double w = ClosureWindow(seg, t);
      if (w <= 0) continue;
      for (size_t p = 0; p < parameter_count; ++p) out.parameters[p][f] += w * (v.targets[p] - out.parameters[p][f]);
      for (size_t k = 0; k < weight.size(); ++k)
        out.weights[k][f] = (1 - w) * out.weights[k][f] + (k == static_cast<size_t>(seg.viseme) ? w : 0.0);
    }
  }
  return out;
}

}  // namespace mien
