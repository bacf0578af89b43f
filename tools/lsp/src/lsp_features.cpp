#include "lsp_features.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "mien/base/explain.h"
#include "mien/base/file_io.h"
#include "mien/format/format.h"
#include "mien/syntax/parse.h"
#include "mien/syntax/values.h"
#include "mien/timeline/timeline.h"

namespace fs = std::filesystem;

namespace mien::lsp {

namespace {

// LSP's CompletionItemKind, SymbolKind and DiagnosticSeverity values used here.
enum CompletionKind {
  kCiField = 5,
  kCiFunction = 3,
  kCiModule = 9,
  kCiProperty = 10,
  kCiValue = 12,
  kCiKeyword = 14,
  kCiConstant = 21
};
enum SymbolKind { kSkFunction = 12, kSkConstant = 14, kSkEvent = 24, kSkProperty = 7 };

json Range(const LineIndex& index, size_t begin, size_t end) {
  Position a = index.ToPosition(begin), b = index.ToPosition(end);
  return {{"start", {{"line", a.line}, {"character", a.character}}},
          {"end", {{"line", b.line}, {"character", b.character}}}};
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool StartsWithFolded(const std::string& text, const std::string& prefix) {
  if (prefix.size() > text.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != std::tolower(static_cast<unsigned char>(prefix[i])))
      return false;
  }
  return true;
}

std::string Seconds(double s) { return fmt::format("{:g} s", std::round(s * 1000) / 1000); }

// "C (0.6)" for intensities on the FACS letter scale, "0.55" otherwise.
std::string IntensityText(double v) {
  double steps = v * 5;
  if (std::fabs(steps - std::round(steps)) < 1e-9 && steps >= 1 && steps <= 5)
    return fmt::format("{} ({:g})", static_cast<char>('A' + static_cast<int>(std::round(steps)) - 1), v);
  return fmt::format("{:g}", v);
}

std::string AuName(const Dictionary& dict, int au) {
  const AuInfo* info = dict.FindAu(au);
  return info ? info->name : "";
}

std::string SideText(Laterality l) { return l == Laterality::Left ? "L" : l == Laterality::Right ? "R" : ""; }

// The Markdown description of a dictionary entry (hover and completion documentation).
std::string EntryMarkdown(const Expression& e, const Dictionary& dict) {
  std::string out = fmt::format("**{}** · {} · module `{}`\n\n", e.name, e.category, e.module);
  if (!e.emblems.empty()) {
    out += "Emblems:";
    for (const std::string& n : e.emblems) out += " `" + n + "`";
    out += "\n\n";
  }
  if (!e.aliases.empty()) {
    out += "Emoticons:";
    for (const std::string& a : e.aliases) out += " `" + a + "`";
    out += "\n\n";
  }
  out += "| AU | FACS name | intensity |\n|---|---|---|\n";
  for (const AuSpec& a : e.aus)
    out += fmt::format("| {}AU{} | {} | {} |\n", SideText(a.laterality), a.au, AuName(dict, a.au),
                       IntensityText(a.intensity));
  out += fmt::format("\nTiming: onset {}, apex {}, offset {}; placement {}\n", Seconds(e.onset), Seconds(e.apex),
                     Seconds(e.offset), PlacementName(e.placement));
  if (!e.meaning.empty()) out += "\n" + e.meaning + "\n";
  if (!e.usage.empty()) out += "\n*Usage:* " + e.usage + "\n";
  if (!e.source.empty()) out += "\n*Source:* " + e.source + "\n";
  return out;
}

std::string AuMarkdown(const AuInfo& info) {
  std::string out = fmt::format("**AU{}** {}\n", info.au, info.name);
  if (!info.muscle.empty()) out += "\nMuscle: " + info.muscle + "\n";
  if (!info.region.empty())
    out += "\nRegion: " + info.region + (info.sides ? "; can be scored L/R" : "; no sides") + "\n";
  return out;
}

// The emblem name under `offset`: which use and which of its names.
struct RefAt {
  const EmblemUse* use = nullptr;
  const ValueToken* ref = nullptr;
};

RefAt FindRef(const Script& script, size_t offset) {
  for (const EmblemUse& use : script.emblems) {
    if (offset + 1 < use.range.begin || offset > use.range.end + 1) continue;
    for (const ValueToken& ref : use.refs) {
      if (offset >= ref.range.begin && offset <= ref.range.end) return {&use, &ref};
    }
  }
  return {};
}

const Expression* EntryOf(const Dictionary& dict, const ValueToken& ref) {
  if (ref.kind == ValueToken::Kind::AuRef || ref.kind == ValueToken::Kind::Number) return nullptr;
  return dict.Lookup(ref.text);
}

std::optional<int> RawAu(const ValueToken& ref) {
  if (ref.kind != ValueToken::Kind::AuRef) return std::nullopt;
  auto parsed = ParseAuRefText(ref.text);
  if (!parsed) return std::nullopt;
  return parsed->au;
}

// LSP locations of ranges in the files of `sources`, each file's line index made once: made per
// location, a 1 MiB script's notes or references indexed the whole text again for each
// (size_sweep_bench's didOpen spent 55% of its time there).
class Locator {
 public:
  explicit Locator(const SourceManager& sources) : sources_(sources) {}
  json operator()(const SourceRange& range) {
    const SourceFile& file = sources_.file(range.file);
    std::unique_ptr<LineIndex>& index = indexes_[range.file];
    if (!index) index = std::make_unique<LineIndex>(file.text());
    return {{"uri", UriFromPath(file.path())}, {"range", Range(*index, range.begin, range.end)}};
  }

 private:
  const SourceManager& sources_;
  std::map<FileId, std::unique_ptr<LineIndex>> indexes_;
};

// "file:line:col" of a range in any file of `sources`.
json Location(const SourceManager& sources, const SourceRange& range) { return Locator(sources)(range); }

std::string ExplainLink(const FeatureContext& ctx, DiagKind kind) {
  if (ctx.explain_dir.empty()) return "";
  const DiagKindInfo& info = InfoOf(kind);
  std::string path = ctx.explain_dir + "/" + info.code + ".txt";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    fs::create_directories(ctx.explain_dir, ec);
    std::string error;
    if (!WriteFileAtomically(path, ExplainText(kind), error)) return "";
  }
  return UriFromPath(path);
}

int LspSeverity(Severity s) { return s == Severity::Error ? 1 : s == Severity::Warning ? 2 : 3; }

// ---- module names for @import and definition

std::vector<std::string> StdlibModules(const std::string& stdlib_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(stdlib_dir, ec)) {
    if (e.path().extension() != ".mien") continue;
    std::string stem = e.path().stem().string();
    out.push_back(stem == "stdlib" ? "stdlib" : "stdlib." + stem);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Modules beside the document (and in -I folders), named as @import names them: folders become
// dots. At most three folders deep and 500 files: completion must stay fast in a big tree.
std::vector<std::string> UserModules(const std::vector<std::string>& roots, const std::string& self) {
  std::set<std::string> out;
  size_t seen = 0;
  for (const std::string& root : roots) {
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
    for (; !ec && it != end && seen < 500; it.increment(ec)) {
      if (it.depth() > 2) {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file(ec) || it->path().extension() != ".mien") continue;
      ++seen;
      if (fs::equivalent(it->path(), self, ec)) continue;
      std::string rel = fs::relative(it->path(), root, ec).replace_extension().string();
      std::replace(rel.begin(), rel.end(), '/', '.');
      out.insert(rel);
    }
  }
  return {out.begin(), out.end()};
}

std::string DirOf(const std::string& path) {
  std::string dir = fs::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

// The file an @import argument of the document at `doc_path` names, as the compiler resolves it;
// empty when there is none or the path policy keeps the script from it (E0213).
std::string ResolveModulePath(const ValueToken& arg, const std::string& doc_path, const ModuleSearchPath& search) {
  std::string path = ResolveModule(arg.text, arg.kind == ValueToken::Kind::String, DirOf(doc_path), search);
  return !path.empty() && ScriptPathPolicy(search, doc_path).Allows(path) ? path : "";
}

json Item(const std::string& label, int kind, const std::string& detail, const std::string& doc, const LineIndex& index,
          size_t from, size_t to, const std::string& insert = "") {
  json item = {{"label", label}, {"kind", kind}};
  if (!detail.empty()) item["detail"] = detail;
  if (!doc.empty()) item["documentation"] = {{"kind", "markdown"}, {"value", doc}};
  item["textEdit"] = {{"range", Range(index, from, to)}, {"newText", insert.empty() ? label : insert}};
  return item;
}

// The settings of @set (docs/language.md#header-directives) with their values.
struct SettingDoc {
  const char* name;
  const char* values;
  const char* doc;
};
const SettingDoc kSettings[] = {
    {"blend", "max sum", "How overlapping curves of one AU combine: `max` (default) or `sum`."},
    {"opposing.seconds", "2s", "W0502 opposing-nearby: starts closer than this (default 2s)."},
    {"opposing.words", "4", "W0502 opposing-nearby: fewer words apart than this (default 4)."},
    {"follows.seconds", "5s", "N0507 usually-follows looks this far back (default 5s)."},
    {"placement.words", "1", "W0503 misplaced: how many words from the edge still count as the edge (default 1)."},
    {"timing.comma-pause", "0.25s", "Pause for , ; : - and dashes (default 0.25s)."},
    {"timing.sentence-pause", "0.5s", "Pause for . ! ? … (default 0.5s)."},
    {"timing.turn-pause", "0.8s", "Pause between turns (default 0.8s)."},
    {"timing.lead-in", "0.2s", "Silence before the first word (default 0.2s)."},
    {"speech.voice", "en-us", "espeak-ng voice that times the words (default en-us)."},
    {"speech.wpm", "175", "espeak-ng speaking rate in words per minute, 80-450 (default 175)."},
};

struct DirectiveDoc {
  const char* name;
  const char* doc;
};
const DirectiveDoc kDirectives[] = {
    {"fps", "`@fps N`: samples per second in the timeline, 1-1000 (default 30)."},
    {"rate", "`@rate N [sps|wpm]`: the text speech model's rate (default 4.5 syllables per second)."},
    {"timing", "`@timing \"file\"`: a word-timing file (TextGrid, JSON word list, WebVTT, SRT)."},
    {"rule", "`@rule NAME SEVERITY`: a diagnostic's severity (off, note, warning, error)."},
    {"set", "`@set NAME VALUE`: a setting (blend, opposing.seconds, timing.turn-pause, ...)."},
    {"import", "`@import NAME, ...` or `@import \"file.mien\"`: load modules (stdlib, stdlib.emotions, ...)."},
    {"module", "`@module NAME`: names this module (first directive of a module file)."},
    {"expression", "`@expression NAME [override] { ... }`: define a dictionary entry."},
    {"au", "`@au N { ... }`: define an Action Unit of the FACS catalogue."},
};

struct ModifierDoc {
  const char* label;
  const char* doc;
};
const ModifierDoc kModifiers[] = {
    {"left", "Side: the expression's bilateral AUs on the left only."},
    {"right", "Side: the expression's bilateral AUs on the right only."},
    {"both", "Side: both sides (the default)."},
    {"A", "Intensity A (0.2, trace)."},
    {"B", "Intensity B (0.4, slight)."},
    {"C", "Intensity C (0.6, marked)."},
    {"D", "Intensity D (0.8, severe)."},
    {"E", "Intensity E (1.0, maximum)."},
    {"intensity=", "Multiplies every AU intensity: 0..1, a percentage or a letter A-E."},
    {"side=", "left, right or both."},
    {"shift=", "Moves the instance later (+) or earlier (-): shift=0.2s."},
    {"dur=", "Total length: dur=1.5s."},
    {"hold=", "The apex (plateau) length: hold=0.4s."},
    {"apex=", "The apex (plateau) length, as hold=."},
    {"onset=", "Neutral to apex time: onset=80ms."},
    {"offset=", "Apex to neutral time: offset=0.2s."},
};

}  // namespace

// ---- analysis

const Document::Analysis& Analyze(Document& doc, const FeatureContext& ctx) {
  if (doc.analysis) return *doc.analysis;
  auto a = std::make_unique<Document::Analysis>();
  CompileOptions options;
  options.search = ctx.search;
  options.find_project = true;  // mien.project beside or above the document, as the CLI finds it.
  options.speech = SpeechSource::Text;
  options.speech_channels = false;  // Diagnostics need the mouth the rules judge, not its channels.
  a->result = CompileText(doc.path, doc.text, options, *a->sources, *a->diagnostics);
  a->file = a->sources->size() > 0 ? 0 : kNoFile;  // CompileText registers the script first.
  doc.analysis = std::move(a);
  return *doc.analysis;
}

const Document::Knowledge& Know(Document& doc, const FeatureContext& ctx) {
  if (doc.knowledge) return *doc.knowledge;
  auto k = std::make_unique<Document::Knowledge>();
  k->file = k->sources->Add(doc.path, doc.text);
  k->script = Parse(k->file, *k->diagnostics);
  if (!k->script.parse_failed)
    k->loaded = LoadDictionaryFor(k->script, doc.path, *k->sources, *k->diagnostics, ctx.search);
  doc.knowledge = std::move(k);
  return *doc.knowledge;
}

namespace {
json DiagnosticsJson(Document& doc, const FeatureContext& ctx) {
  const Document::Analysis& a = Analyze(doc, ctx);
  const LineIndex& index = doc.Index();
  Locator locate(*a.sources);
  json list = json::array();
  for (const Diagnostic& d : a.diagnostics->all()) {
    if (d.severity == Severity::Ignored) continue;
    const DiagKindInfo& info = InfoOf(d.kind);
    json out = {{"severity", LspSeverity(d.severity)}, {"code", info.code}, {"source", "mien"}};
    std::string message = d.message;
    json related = json::array();
    if (d.range.valid() && d.range.file == a.file) {
      out["range"] = Range(index, d.range.begin, d.range.end);
    } else {
      // Elsewhere (a module, the project file) or no place at all: the top of the document,
      // with the real place as related information.
      out["range"] = Range(index, 0, 0);
      if (d.range.valid()) {
        const SourceFile& f = a.sources->file(d.range.file);
        LineColumn lc = f.Locate(d.range.begin);
        message = fmt::format("{}:{}:{}: {}", f.path(), lc.line, lc.column, message);
        related.push_back({{"location", locate(d.range)}, {"message", d.message}});
      } else if (!d.path.empty() && d.path != doc.path) {
        message = d.path + ": " + message;
      }
    }
    out["message"] = message;
    for (const DiagNote& n : d.notes) {
      if (!n.range.valid()) continue;
      related.push_back({{"location", locate(n.range)}, {"message", n.message}});
    }
    if (!related.empty()) out["relatedInformation"] = related;
    std::string link = ExplainLink(ctx, d.kind);
    if (!link.empty()) out["codeDescription"] = {{"href", link}};
    if (d.fix && d.fix->range.file == a.file) {
      out["data"] = {
          {"fix", {{"range", Range(index, d.fix->range.begin, d.fix->range.end)}, {"newText", d.fix->replacement}}}};
    }
    list.push_back(std::move(out));
  }
  return list;
}
}  // namespace

json PublishDiagnostics(Document& doc, const FeatureContext& ctx) {
  json list = DiagnosticsJson(doc, ctx);
  doc.dirty = false;
  return {{"uri", doc.uri}, {"version", doc.version}, {"diagnostics", list}};
}

// ---- completion

json Completion(Document& doc, const FeatureContext& ctx, Position at) {
  const LineIndex& index = doc.Index();
  size_t cursor = index.ToOffset(at);
  size_t line_start = index.ToOffset(Position{at.line, 0});
  std::string before = doc.text.substr(line_start, cursor - line_start);
  json items = json::array();
  auto done = [&]() { return json{{"isIncomplete", true}, {"items", items}}; };

  if (!before.empty() && before[0] == '@') {
    // A directive line: its name, then its arguments.
    std::vector<std::pair<size_t, std::string>> words;  // (offset in line, text)
    size_t i = 1;
    while (i < before.size()) {
      while (i < before.size() && (before[i] == ' ' || before[i] == '\t' || before[i] == ',')) ++i;
      size_t s = i;
      while (i < before.size() && before[i] != ' ' && before[i] != '\t' && before[i] != ',') ++i;
      if (s < i) words.push_back({s, before.substr(s, i - s)});
    }
    bool open = !before.empty() && before.back() != ' ' && before.back() != '\t' && before.back() != ',';
    std::string prefix = open && !words.empty() ? words.back().second : "";
    size_t from = cursor - prefix.size();
    size_t complete = words.size() - (open && !words.empty() ? 1 : 0);  // Finished words.
    if (complete == 0) {
      for (const DirectiveDoc& d : kDirectives)
        if (StartsWithFolded(d.name, prefix)) items.push_back(Item(d.name, kCiKeyword, "", d.doc, index, from, cursor));
      return done();
    }
    const std::string name = words[0].second;
    if (name == "set" && complete == 1) {
      for (const SettingDoc& s : kSettings)
        if (StartsWithFolded(s.name, prefix))
          items.push_back(Item(s.name, kCiProperty, std::string("values: ") + s.values, s.doc, index, from, cursor));
    } else if (name == "set" && complete == 2) {
      for (const SettingDoc& s : kSettings) {
        if (words[1].second != s.name) continue;
        std::string values = s.values;
        size_t p = 0;
        while (p < values.size()) {
          size_t q = values.find(' ', p);
          if (q == std::string::npos) q = values.size();
          std::string v = values.substr(p, q - p);
          if (StartsWithFolded(v, prefix)) items.push_back(Item(v, kCiValue, s.name, s.doc, index, from, cursor));
          p = q + 1;
        }
      }
    } else if (name == "rule" && complete == 1) {
      for (const DiagKindInfo& info : AllDiagKinds()) {
        for (const char* label : {info.slug, info.code}) {
          if (StartsWithFolded(label, prefix))
            items.push_back(Item(label, kCiConstant,
                                 fmt::format("{} {}", info.code, SeverityName(info.default_severity)), info.summary,
                                 index, from, cursor));
        }
      }
    } else if (name == "rule" && complete == 2) {
      for (const char* s : {"off", "note", "warning", "error"})
        if (StartsWithFolded(s, prefix)) items.push_back(Item(s, kCiValue, "severity", "", index, from, cursor));
    } else if (name == "import") {
      std::vector<std::string> modules = StdlibModules(ctx.search.stdlib_dir);
      std::vector<std::string> roots{DirOf(doc.path)};
      roots.insert(roots.end(), ctx.search.dirs.begin(), ctx.search.dirs.end());
      for (const std::string& m : UserModules(roots, doc.path)) modules.push_back(m);
      for (const std::string& m : modules)
        if (StartsWithFolded(m, prefix)) items.push_back(Item(m, kCiModule, "module", "", index, from, cursor));
    }
    return done();
  }

  // Inside "[..." or "{...:" on this line (not escaped, not closed before the cursor)?
  size_t open = std::string::npos;
  bool escaped = false;
  for (size_t i = 0; i < before.size(); ++i) {
    char c = before[i];
    if (escaped) {
      escaped = false;
      continue;
    }
    if (c == '\\') escaped = true;
    else if (c == '[' || c == '{') open = i;
    else if (open != std::string::npos && (c == ']' || (before[open] == '{' && c == ':'))) open = std::string::npos;
  }
  if (open == std::string::npos) return done();
  std::string inner = before.substr(open + 1);
  // The word being typed starts after the last blank or '+'; it is a name if only blanks
  // separate it from the bracket or from a '+', and a modifier otherwise.
  size_t word_start = inner.find_last_of(" \t+");
  std::string prefix = word_start == std::string::npos ? inner : inner.substr(word_start + 1);
  size_t before_word = word_start == std::string::npos ? std::string::npos : inner.find_last_not_of(" \t", word_start);
  bool in_names = before_word == std::string::npos || inner[before_word] == '+';
  size_t from = cursor - prefix.size();
  const Document::Knowledge& k = Know(doc, ctx);
  const Dictionary& dict = k.loaded.dictionary;
  if (in_names) {
    for (const Expression& e : dict.entries()) {
      std::string doc_md = EntryMarkdown(e, dict);
      std::string aus;
      for (const AuSpec& a : e.aus)
        aus += (aus.empty() ? "" : " + ") + fmt::format("{}AU{}", SideText(a.laterality), a.au);
      if (StartsWithFolded(e.name, prefix))
        items.push_back(Item(e.name, kCiFunction, aus, doc_md, index, from, cursor));
      for (const std::string& n : e.emblems)
        if (StartsWithFolded(n, prefix))
          items.push_back(Item(n, kCiFunction, e.name + ": " + aus, doc_md, index, from, cursor));
      for (const std::string& alias : e.aliases) {
        std::string quoted = "\"" + alias + "\"";
        if (StartsWithFolded(quoted, prefix) || StartsWithFolded(alias, prefix))
          items.push_back(Item(quoted, kCiConstant, e.name + ": " + aus, doc_md, index, from, cursor, quoted));
      }
    }
    for (const auto& [au, info] : dict.aus()) {
      std::string label = "AU" + std::to_string(au);
      if (StartsWithFolded(label, prefix))
        items.push_back(Item(label, kCiValue, info.name, AuMarkdown(info), index, from, cursor));
    }
  } else {
    if (prefix.find('=') != std::string::npos) return done();
    for (const ModifierDoc& m : kModifiers)
      if (StartsWithFolded(m.label, prefix))
        items.push_back(Item(m.label, kCiField, "modifier", m.doc, index, from, cursor));
  }
  return done();
}

// ---- hover

json Hover(Document& doc, const FeatureContext& ctx, Position at) {
  const LineIndex& index = doc.Index();
  size_t offset = index.ToOffset(at);
  std::string md;
  json range;
  const Document::Knowledge& k = Know(doc, ctx);
  const Dictionary& dict = k.loaded.dictionary;
  RefAt hit = FindRef(k.script, offset);
  if (hit.ref) {
    range = Range(index, hit.ref->range.begin, hit.ref->range.end);
    const Expression* e = EntryOf(dict, *hit.ref);
    if (e) {
      md = EntryMarkdown(*e, dict);
    } else if (auto au = RawAu(*hit.ref)) {
      const AuInfo* info = dict.FindAu(*au);
      md = info ? AuMarkdown(*info) : fmt::format("**AU{}** is not in the FACS catalogue", *au);
    }
    // This emblem's instances in the compiled timeline: their times in seconds.
    const Document::Analysis& a = Analyze(doc, ctx);
    LineColumn lc = k.sources->file(k.file).Locate(hit.use->range.begin);
    std::string times;
    for (const Track& track : a.result.timeline.tracks) {
      for (const InstanceRecord& r : track.instances) {
        if (r.line != lc.line || r.column != lc.column) continue;
        if (e && Lower(r.expression) != Lower(e->name)) continue;
        times += fmt::format("\n- `{}` ({}): start {}, peak {}, relax {}, end {}", r.expression, track.speaker,
                             Seconds(r.start), Seconds(r.attack_peak), Seconds(r.relax), Seconds(r.end));
      }
    }
    if (!times.empty()) md += "\n**This instance:**" + times + "\n";
  }
  // Diagnostics here: their rationale, from `mien explain`.
  const Document::Analysis& a = Analyze(doc, ctx);
  std::set<DiagKind> explained;
  for (const Diagnostic& d : a.diagnostics->all()) {
    if (d.severity == Severity::Ignored || !d.range.valid() || d.range.file != a.file) continue;
    if (offset < d.range.begin || offset > d.range.end) continue;
    const DiagKindInfo& info = InfoOf(d.kind);
    md += fmt::format("\n---\n**{} {}**: {}\n", info.code, info.slug, d.message);
    if (explained.insert(d.kind).second) md += "\n```text\n" + ExplainText(d.kind) + "\n```\n";
    if (range.is_null()) range = Range(index, d.range.begin, d.range.end);
  }
  if (md.empty()) return nullptr;
  json out = {{"contents", {{"kind", "markdown"}, {"value", md}}}};
  if (!range.is_null()) out["range"] = range;
  return out;
}

// ---- go to definition

json Definition(Document& doc, const FeatureContext& ctx, Position at) {
  const LineIndex& index = doc.Index();
  size_t offset = index.ToOffset(at);
  const Document::Knowledge& k = Know(doc, ctx);
  const Dictionary& dict = k.loaded.dictionary;
  RefAt hit = FindRef(k.script, offset);
  if (hit.ref) {
    if (const Expression* e = EntryOf(dict, *hit.ref); e && e->range.valid()) return Location(*k.sources, e->range);
    if (auto au = RawAu(*hit.ref)) {
      const AuInfo* info = dict.FindAu(*au);
      if (info && info->range.valid()) return Location(*k.sources, info->range);
    }
    return nullptr;
  }
  for (const Directive& d : k.script.directives) {
    if (offset < d.range.begin || offset > d.range.end) continue;
    auto file_location = [](const std::string& path) {
      return json{{"uri", UriFromPath(path)},
                  {"range", {{"start", {{"line", 0}, {"character", 0}}}, {"end", {{"line", 0}, {"character", 0}}}}}};
    };
    if (d.name == "import") {
      for (const ValueToken& arg : d.args) {
        if (arg.kind == ValueToken::Kind::Comma) continue;
        // The name under the cursor, or the first one when the cursor is on "@import".
        if ((offset >= arg.range.begin && offset <= arg.range.end) || offset < d.args[0].range.begin) {
          std::string path = ResolveModulePath(arg, doc.path, ctx.search);
          return path.empty() ? json(nullptr) : file_location(path);
        }
      }
    } else if (d.name == "timing" && !d.args.empty()) {
      fs::path p = fs::path(DirOf(doc.path)) / d.args[0].text;
      std::error_code ec;
      bool allowed = ScriptPathPolicy(ctx.search, doc.path).Allows(p.string());
      return allowed && fs::exists(p, ec) ? file_location(p.string()) : json(nullptr);
    }
  }
  return nullptr;
}

// ---- find references

namespace {

// An entry's identity across documents, whose dictionaries are loaded apart: where its
// @expression is (file and offset), or its name when it has no place.
std::string EntryKey(const SourceManager& sources, const Expression& e) {
  if (!e.range.valid()) return "name:" + Lower(e.name);
  return fmt::format("{}:{}", sources.file(e.range.file).path(), e.range.begin);
}

}  // namespace

json References(Document& doc, const std::vector<Document*>& open, const FeatureContext& ctx, Position at,
                bool include_declaration) {
  const size_t offset = doc.Index().ToOffset(at);
  const Document::Knowledge& k = Know(doc, ctx);
  const Expression* target = nullptr;
  if (RefAt hit = FindRef(k.script, offset); hit.ref) target = EntryOf(k.loaded.dictionary, *hit.ref);
  if (!target) {
    // The name of an @expression this document defines (a module being edited).
    for (const Expression& e : k.loaded.dictionary.entries())
      if (e.range.valid() && e.range.file == k.file && offset >= e.range.begin && offset <= e.range.end) target = &e;
  }
  json out = json::array();
  if (!target) return out;
  const std::string key = EntryKey(*k.sources, *target);
  if (include_declaration && target->range.valid()) out.push_back(Location(*k.sources, target->range));
  for (Document* other : open) {
    const Document::Knowledge& ok = Know(*other, ctx);
    Locator locate(*ok.sources);
    for (const EmblemUse& use : ok.script.emblems)
      for (const ValueToken& ref : use.refs)
        if (const Expression* e = EntryOf(ok.loaded.dictionary, ref); e && EntryKey(*ok.sources, *e) == key)
          out.push_back(locate(ref.range));
  }
  return out;
}

// ---- document symbols

json DocumentSymbols(Document& doc, const FeatureContext& ctx) {
  const LineIndex& index = doc.Index();
  const Document::Knowledge& k = Know(doc, ctx);
  const Script& s = k.script;
  json out = json::array();
  // Turns: from their speaker tag (or first word) to the start of the next turn.
  std::vector<size_t> starts(s.turn_speaker.size(), std::string::npos);
  for (size_t t = 0; t < s.turn_ranges.size() && t < starts.size(); ++t)
    if (s.turn_ranges[t].valid() && s.turn_ranges[t].end > s.turn_ranges[t].begin) starts[t] = s.turn_ranges[t].begin;
  size_t w = 0;
  for (const SpeechToken& tok : s.speech) {
    if (tok.kind != SpeechToken::Kind::Word) continue;
    size_t t = static_cast<size_t>(s.word_turn[w++]);
    if (t < starts.size() && starts[t] == std::string::npos) starts[t] = tok.range.begin;
  }
  for (size_t t = 0; t < starts.size(); ++t) {
    if (starts[t] == std::string::npos) continue;
    size_t end = doc.text.size();
    for (size_t u = t + 1; u < starts.size(); ++u)
      if (starts[u] != std::string::npos) {
        end = starts[u];
        break;
      }
    while (end > starts[t] && (doc.text[end - 1] == '\n' || doc.text[end - 1] == '\r' || doc.text[end - 1] == ' '))
      --end;
    size_t sel_end = s.turn_ranges[t].valid() && s.turn_ranges[t].begin == starts[t] ? s.turn_ranges[t].end : starts[t];
    std::string name = s.speakers[static_cast<size_t>(s.turn_speaker[t])];
    std::string detail = doc.text.substr(starts[t], std::min<size_t>(end - starts[t], 60));
    std::replace(detail.begin(), detail.end(), '\n', ' ');
    out.push_back({{"name", name},
                   {"detail", detail},
                   {"kind", kSkEvent},
                   {"range", Range(index, starts[t], end)},
                   {"selectionRange", Range(index, starts[t], sel_end)}});
  }
  for (const Directive& d : s.directives) {
    int kind = d.name == "expression" ? kSkFunction : d.name == "au" ? kSkConstant : kSkProperty;
    std::string name = "@" + d.name;
    if ((d.name == "expression" || d.name == "au") && !d.args.empty()) name += " " + d.args[0].text;
    else if (!d.args.empty()) name += " " + d.args[0].text;
    out.push_back({{"name", name},
                   {"kind", kind},
                   {"range", Range(index, d.range.begin, d.range.end)},
                   {"selectionRange", Range(index, d.range.begin, d.name_range.end)}});
  }
  return out;
}

// ---- semantic tokens

json SemanticTokenLegend() {
  return {{"tokenTypes", {"keyword", "function", "parameter", "class", "comment", "string", "number", "property"}},
          {"tokenModifiers", json::array()}};
}

namespace {
enum TokenType { kTkDirective, kTkEmblem, kTkModifier, kTkSpeaker, kTkComment, kTkString, kTkNumber, kTkField };

// Comments, found as the lexer's three modes find them (grammar/MienLexer.g4): '#' in dialogue
// (unless escaped), in directive lines and in blocks, but not inside strings or emblems.
void FindComments(const std::string& text, std::vector<std::tuple<size_t, size_t, int>>& out) {
  enum Mode { kText, kEmblem, kDirective, kBlock } mode = kText;
  bool line_start = true;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    bool was_start = line_start;
    line_start = c == '\n' || c == '\r';
    if (mode == kText) {
      if (was_start && c == '@') mode = kDirective;
      else if (c == '\\') ++i;
      else if (c == '[' || c == '{') mode = kEmblem;
    } else if (mode == kEmblem) {
      if (c == ']' || c == ':' || c == '\n' || c == '\r') mode = kText;
      else if (c == '"') {
        for (++i; i < text.size() && text[i] != '"' && text[i] != '\n'; ++i)
          if (text[i] == '\\') ++i;
      }
      continue;
    } else if (mode == kDirective || mode == kBlock) {
      if (c == '"') {
        for (++i; i < text.size() && text[i] != '"' && text[i] != '\n'; ++i)
          if (text[i] == '\\') ++i;
        continue;
      }
      if (mode == kDirective && c == '{') mode = kBlock;
      else if (mode == kBlock && c == '}') mode = kDirective;
      else if (mode == kDirective && (c == '\n' || c == '\r')) mode = kText;
    }
    if (c == '#' && mode != kEmblem) {
      size_t end = i;
      while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
      out.emplace_back(i, end, kTkComment);
      i = end - 1;
    }
  }
}
}  // namespace

json SemanticTokens(Document& doc, const FeatureContext& ctx) {
  const LineIndex& index = doc.Index();
  const Document::Knowledge& k = Know(doc, ctx);
  const Script& s = k.script;
  std::vector<std::tuple<size_t, size_t, int>> tokens;
  auto value_type = [](const ValueToken& v) -> int {
    if (v.kind == ValueToken::Kind::String) return kTkString;
    if (v.kind == ValueToken::Kind::Number || v.kind == ValueToken::Kind::Duration ||
        v.kind == ValueToken::Kind::Percent)
      return kTkNumber;
    return -1;
  };
  for (const Directive& d : s.directives) {
    tokens.emplace_back(d.range.begin, d.name_range.end, kTkDirective);
    for (const ValueToken& v : d.args)
      if (int t = value_type(v); t >= 0) tokens.emplace_back(v.range.begin, v.range.end, t);
    for (const Field& f : d.fields) {
      tokens.emplace_back(f.key_range.begin, f.key_range.end, kTkField);
      for (const ValueToken& v : f.values)
        if (int t = value_type(v); t >= 0) tokens.emplace_back(v.range.begin, v.range.end, t);
    }
  }
  for (const EmblemUse& e : s.emblems) {
    for (const ValueToken& r : e.refs) tokens.emplace_back(r.range.begin, r.range.end, kTkEmblem);
    for (const RawModifier& m : e.modifiers) tokens.emplace_back(m.range.begin, m.range.end, kTkModifier);
  }
  for (const SourceRange& r : s.turn_ranges)
    if (r.valid() && r.end > r.begin && doc.text[r.end - 1] == ':') tokens.emplace_back(r.begin, r.end, kTkSpeaker);
  FindComments(doc.text, tokens);
  std::sort(tokens.begin(), tokens.end());
  json data = json::array();
  Position prev{0, 0};
  size_t last_end = 0;
  for (const auto& [begin, end, type] : tokens) {
    if (begin < last_end || end <= begin) continue;  // Overlaps: the first one wins.
    Position a = index.ToPosition(begin), b = index.ToPosition(end);
    if (b.line != a.line) continue;  // Tokens are single-line; none of these spans lines.
    data.push_back(a.line - prev.line);
    data.push_back(a.line == prev.line ? a.character - prev.character : a.character);
    data.push_back(b.character - a.character);
    data.push_back(type);
    data.push_back(0);
    prev = a;
    last_end = end;
  }
  return {{"data", data}};
}

// ---- code actions

json CodeActions(Document& doc, const FeatureContext& ctx, Position start, Position end) {
  const LineIndex& index = doc.Index();
  size_t from = index.ToOffset(start), to = index.ToOffset(end);
  const Document::Analysis& a = Analyze(doc, ctx);
  json published = DiagnosticsJson(doc, ctx);
  json out = json::array();
  size_t n = 0;
  for (const Diagnostic& d : a.diagnostics->all()) {
    if (d.severity == Severity::Ignored) continue;
    size_t i = n++;
    if (!d.fix || !d.range.valid() || d.range.file != a.file || d.fix->range.file != a.file) continue;
    if (d.range.end < from || d.range.begin > to) continue;
    json edit = {{"range", Range(index, d.fix->range.begin, d.fix->range.end)}, {"newText", d.fix->replacement}};
    std::string old = doc.text.substr(d.fix->range.begin, d.fix->range.end - d.fix->range.begin);
    out.push_back({{"title", fmt::format("Replace '{}' with '{}'", old, d.fix->replacement)},
                   {"kind", "quickfix"},
                   {"isPreferred", true},
                   {"diagnostics", json::array({published[i]})},
                   {"edit", {{"changes", {{doc.uri, json::array({edit})}}}}}});
  }
  return out;
}

// ---- formatting

json Formatting(Document& doc, bool ranged, Position start, Position end) {
  const LineIndex& index = doc.Index();
  SourceManager sources;
  Diagnostics diagnostics(sources);
  format::FormatResult r = format::FormatText(doc.path, doc.text, sources, diagnostics);
  json out = json::array();
  if (!r.ok) return out;
  std::vector<format::TextEdit> edits = format::LineEdits(doc.text, r.text);
  if (ranged) edits = format::EditsTouching(edits, index.ToOffset(start), index.ToOffset(end));
  for (const format::TextEdit& e : edits) out.push_back({{"range", Range(index, e.begin, e.end)}, {"newText", e.text}});
  return out;
}

}  // namespace mien::lsp
