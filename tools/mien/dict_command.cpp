// `mien dict list|show|search|check|export|sheet`: the nonverbal dictionary from the command line,
// and (with the runtime) pictures of its entries on the face through the preview page.
#include <algorithm>
#include <iostream>

#include <fmt/format.h>

#include "mien/dictionary/check.h"
#include "mien/dictionary/json_io.h"
#include "cli_common.h"
#include "command.h"
#ifdef MIEN_WITH_RUNTIME
#include "preview_support.h"
#endif

namespace mien::cli {
namespace {

std::string AuList(const Expression& e) {
  std::string out;
  for (const AuSpec& a : e.aus) {
    if (!out.empty()) out += "+";
    if (a.laterality == Laterality::Left) out += "L";
    if (a.laterality == Laterality::Right) out += "R";
    out += std::to_string(a.au);
    // Print the FACS letter when the intensity is one of A-E, else the number.
    int level = static_cast<int>(a.intensity * 5 + 0.5);
    if (level >= 1 && std::abs(level / 5.0 - a.intensity) < 1e-9) out += static_cast<char>('A' + level - 1);
    else out += fmt::format("@{:g}", a.intensity);
  }
  return out;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

class DictCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.require_subcommand(1);
    auto modules = [this](CLI::App* sub) {
      sub->add_option("-m,--module", modules_, "Modules or dictionary files to load (default: stdlib)");
      common_.Register(*sub);
    };
    CLI::App* list = app.add_subcommand("list", "List the entries: name, category, AUs, emblems");
    list->add_option("--category", category_, "Only entries of this category");
    modules(list);
    list->callback([this] { action_ = "list"; });
    CLI::App* show = app.add_subcommand("show", "Show one entry in full");
    show->add_option("name", query_, "Name, emblem or alias")->required();
    modules(show);
#ifdef MIEN_WITH_RUNTIME
    show->add_option("--still", still_, "Also write a PNG of the entry at its apex on the face");
    preview_.Register(*show, /*with_face=*/false);
    CLI::App* sheet =
        app.add_subcommand("sheet", "A contact sheet of every entry at its apex on the face (PNG; headless Chromium)");
    sheet->add_option("-o,--output", sheet_output_, "The PNG to write")->required();
    sheet->add_option("--category", category_, "Only entries of this category");
    modules(sheet);
    preview_.Register(*sheet, /*with_face=*/false);
    sheet->callback([this] { action_ = "sheet"; });
#endif
    show->callback([this] { action_ = "show"; });
    CLI::App* search = app.add_subcommand("search", "Find entries whose names, meaning or usage mention a word");
    search->add_option("text", query_, "Words to look for (case-insensitive; synonyms and word forms count)");
    search->add_option("--au", au_, "Entries that drive this AU, strongest first")->check(CLI::Range(1, 99));
    modules(search);
    search->callback([this] { action_ = "search"; });
    CLI::App* check =
        app.add_subcommand("check", "Lint a dictionary: duplicates, unknown AUs, exclusive AUs, relations ...");
    check->add_option("modules", modules_, "Modules or files to check (default: stdlib)");
    common_.Register(*check);
    check->callback([this] { action_ = "check"; });
    CLI::App* exp = app.add_subcommand("export", "Write the dictionary as JSON (schema: docs/dictionary-format.md)");
    exp->add_option("-o,--output", output_, "Output file ('-' for standard output)")->capture_default_str();
    modules(exp);
    exp->callback([this] { action_ = "export"; });
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    std::vector<std::string> names = modules_.empty() ? std::vector<std::string>{"stdlib"} : modules_;
    LoadResult loaded = LoadModules(names, sources, diagnostics, common_.Search());
    const Dictionary& dict = loaded.dictionary;
    files_read_ = loaded.files_read;
    int status = kExitOk;
    if (action_ == "check") {
      CheckDictionary(dict, diagnostics);
      if (!diagnostics.has_errors()) {
        std::cout << fmt::format("{} entries and {} AUs in {} module{}: no errors\n", dict.entries().size(),
                                 dict.aus().size(), dict.modules().size(), dict.modules().size() == 1 ? "" : "s");
      }
    } else if (!diagnostics.has_errors()) {
      if (action_ == "list") status = List(dict, diagnostics);
      else if (action_ == "show") status = Show(dict, diagnostics);
      else if (action_ == "search") status = Search(dict, diagnostics);
      else if (action_ == "export") status = Export(dict, diagnostics);
#ifdef MIEN_WITH_RUNTIME
      else if (action_ == "sheet") status = Sheet(dict, sources, diagnostics);
      if (action_ == "show" && status == kExitOk && !still_.empty()) status = ShowStill(dict, sources, diagnostics);
#endif
    }
    PrintDiagnostics(diagnostics, common_);
    if (diagnostics.has_errors()) return kExitInputError;
    return status;
  }

 private:
  int List(const Dictionary& dict, Diagnostics& diagnostics) {
    std::vector<std::string> categories = Categories(dict);
    if (!category_.empty() && std::find(categories.begin(), categories.end(), category_) == categories.end()) {
      diagnostics.EmitForPath(
          DiagKind::BadDirectiveValue, "mien dict list",
          fmt::format("no entry has the category '{}'; the categories are {}", category_, Join(categories)));
      return kExitInputError;
    }
    int shown = 0;
    std::cout << fmt::format("{:<28} {:<15} {:<24} {}\n", "NAME", "CATEGORY", "AUS", "EMBLEMS AND ALIASES");
    for (const Expression& e : dict.entries()) {
      if (!category_.empty() && e.category != category_) continue;
      std::vector<std::string> also = e.emblems;
      also.insert(also.end(), e.aliases.begin(), e.aliases.end());
      std::cout << fmt::format("{:<28} {:<15} {:<24} {}\n", e.name, e.category, AuList(e), Join(also));
      ++shown;
    }
    std::cout << fmt::format("{} entries\n", shown);
    return kExitOk;
  }

  int Show(const Dictionary& dict, Diagnostics& diagnostics) {
    const Expression* e = dict.Lookup(query_);
    if (!e) {
      auto suggestions = dict.Suggest(query_);
      std::string message = fmt::format("no entry is named '{}'", query_);
      if (!suggestions.empty()) message += fmt::format("; did you mean '{}'?", suggestions[0]);
      diagnostics.EmitForPath(DiagKind::UnknownEmblem, "mien dict show", message);
      return kExitInputError;
    }
    std::cout << fmt::format("{}  ({}, module {})\n", e->name, e->category, e->module);
    if (!e->emblems.empty()) std::cout << fmt::format("  emblems:   {}\n", Join(e->emblems));
    if (!e->aliases.empty()) std::cout << fmt::format("  aliases:   {}\n", Join(e->aliases));
    std::cout << "  AUs:       ";
    for (size_t i = 0; i < e->aus.size(); ++i) {
      const AuSpec& a = e->aus[i];
      const AuInfo* info = dict.FindAu(a.au);
      std::cout << fmt::format("{}{}AU{} {} at {:.2f}", i ? "\n             " : "",
                               a.laterality == Laterality::Left    ? "L"
                               : a.laterality == Laterality::Right ? "R"
                                                                   : "",
                               a.au, info ? "(" + info->name + ")" : "(not in the catalogue)", a.intensity);
    }
    std::cout << "\n";
    std::cout << fmt::format("  timing:    onset {:g}s, apex {:g}s, offset {:g}s; longest plausible hold {:g}s\n",
                             e->onset, e->apex, e->offset, e->max_hold.value_or(DefaultMaxHold(e->category)));
    std::cout << fmt::format("  placement: {}\n", PlacementName(e->placement));
    if (!e->opposes.empty()) std::cout << fmt::format("  opposes:   {}\n", Join(e->opposes));
    if (!e->follows.empty()) std::cout << fmt::format("  follows:   {}\n", Join(e->follows));
    std::cout << fmt::format("  meaning:   {}\n  usage:     {}\n", e->meaning, e->usage);
    if (!e->source.empty()) std::cout << fmt::format("  source:    {}\n", e->source);
    return kExitOk;
  }

  int Search(const Dictionary& dict, Diagnostics& diagnostics) {
    if (query_.empty() && au_ == 0) {
      diagnostics.EmitForPath(DiagKind::BadDirectiveValue, "mien dict search",
                              "give words to look for, or --au N for the entries that drive AU N");
      return kExitUsage;
    }
    std::vector<SearchHit> hits = au_ ? EntriesWithAu(dict, au_) : SearchEntries(dict, query_);
    for (const SearchHit& h : hits)
      std::cout << fmt::format("{:<28} {:<24} {}\n", h.entry->name, AuList(*h.entry), h.entry->meaning);
    std::string what = au_ ? fmt::format("drive AU{}", au_) : fmt::format("match '{}'", query_);
    std::cout << fmt::format("{} entr{} {}\n", hits.size(), hits.size() == 1 ? "y" : "ies", what);
    return hits.empty() ? kExitInputError : kExitOk;
  }

  int Export(const Dictionary& dict, Diagnostics& diagnostics) {
    std::string json = ExportDictionaryJson(dict);
    if (output_ == "-") {
      std::cout << json;
      return kExitOk;
    }
    std::string error;
    // The JSON never replaces a module it was made from.
    if (!CheckOutputs({{"-o", output_}}, files_read_, diagnostics)) return kExitInputError;
    if (!WriteFileAtomically(output_, json, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, output_, error);
      return kExitInputError;
    }
    return kExitOk;
  }

#ifdef MIEN_WITH_RUNTIME
  // One entry alone on the face: "[NAME] Ah." compiled with the standard library (the name is
  // the entry's canonical one, which every script can write), so the picture is what a script
  // that writes the emblem shows. False with the compile's diagnostics.
  bool CompileEntry(const Expression& e, Timeline& timeline, Diagnostics& diagnostics) {
    SourceManager scratch_sources;
    Diagnostics scratch(scratch_sources);
    CompileOptions options;
    options.search = common_.Search();
    options.find_project = false;
    std::string text = fmt::format("[{}] Ah, {}.\n", e.name, e.placement == Placement::QuestionEnd ? "well?" : "yes");
    CompileResult result = CompileText("dict-" + e.name + ".mien", text, options, scratch_sources, scratch);
    if (scratch.has_errors() || !result.produced || result.timeline.tracks.empty() ||
        result.timeline.tracks[0].instances.empty()) {
      // The compile's own errors, by the scratch script's name (its text is printed with them).
      for (const Diagnostic& d : scratch.all())
        if (d.severity == Severity::Error)
          diagnostics.EmitForPath(d.kind, "dict-" + e.name + ".mien",
                                  fmt::format("'{}' cannot be shown alone in '{}': {}", e.name,
                                              text.substr(0, text.size() - 1), d.message));
      if (!scratch.has_errors())
        diagnostics.EmitForPath(DiagKind::TimelineMalformed, "dict-" + e.name + ".mien",
                                fmt::format("'{}' alone places no instance", e.name));
      return false;
    }
    timeline = std::move(result.timeline);
    return true;
  }

  int ShowStill(const Dictionary& dict, SourceManager& sources, Diagnostics& diagnostics) {
    const Expression* e = dict.Lookup(query_);
    Timeline timeline;
    if (!CheckOutputs({{"--still", still_}}, files_read_, diagnostics)) return kExitInputError;
    if (!e || !CompileEntry(*e, timeline, diagnostics)) return kExitInputError;
    const double apex = timeline.tracks[0].instances[0].attack_peak;
    std::string page;
    if (!MakePreviewPage(timeline, preview_, PreviewScript{}, "", "", e->name, still_, page, nullptr, sources,
                         diagnostics) ||
        !RenderPageStill(page, StillHash(apex, preview_), preview_, still_, diagnostics))
      return kExitInputError;
    std::cout << fmt::format("  still:     {} at its apex, {:.2f} s\n", still_, apex);
    return kExitOk;
  }

  // Every entry (of --category) compiled alone and laid end to end on one timeline, 0.5 s apart,
  // and one contact-sheet cell per entry at its apex.
  int Sheet(const Dictionary& dict, SourceManager& sources, Diagnostics& diagnostics) {
    // Before the entries are compiled and a browser started: the sheet never replaces a module.
    if (!CheckOutputs({{"-o", sheet_output_}}, files_read_, diagnostics)) return kExitInputError;
    Timeline all;
    Track merged;
    merged.speaker = "main";
    std::vector<SheetCell> cells;
    double offset = 0;
    for (const Expression& e : dict.entries()) {
      if (!category_.empty() && e.category != category_) continue;
      Timeline one;
      if (!CompileEntry(e, one, diagnostics)) return kExitInputError;
      all.fps = one.fps;
      const Track& track = one.tracks[0];
      const int base = static_cast<int>(merged.instances.size());
      for (TimedWord w : track.words) {
        w.start += offset, w.end += offset;
        merged.words.push_back(w);
      }
      for (InstanceRecord r : track.instances) {
        r.start += offset, r.attack_peak += offset, r.relax += offset, r.end += offset;
        merged.instances.push_back(r);
      }
      cells.push_back({track.instances[0].attack_peak + offset, e.name});
      for (const Channel& c : track.channels) {
        auto it = std::find_if(merged.channels.begin(), merged.channels.end(),
                               [&](const Channel& m) { return m.au == c.au && m.side == c.side; });
        if (it == merged.channels.end()) {
          merged.channels.push_back({c.au, c.side, {}, {}});
          it = merged.channels.end() - 1;
        }
        for (Curve curve : c.curves) {
          if (curve.instance >= 0) curve.instance += base;
          for (Key& k : curve.keys) k.time += offset;
          it->curves.push_back(curve);
        }
      }
      offset += one.duration + 0.5;
    }
    if (cells.empty()) {
      diagnostics.EmitForPath(DiagKind::BadDirectiveValue, "mien dict sheet",
                              fmt::format("no entry has the category '{}'", category_));
      return kExitInputError;
    }
    std::sort(merged.channels.begin(), merged.channels.end(), [](const Channel& a, const Channel& b) {
      return a.au != b.au ? a.au < b.au : static_cast<int>(a.side) < static_cast<int>(b.side);
    });
    all.duration = offset;
    all.source = "mien dict sheet";
    all.tracks.push_back(std::move(merged));
    if (cells.size() > 256) {
      diagnostics.EmitForPath(
          DiagKind::OutputTooLarge, sheet_output_,
          fmt::format("{} entries; a contact sheet holds at most 256 cells (use --category)", cells.size()));
      return kExitInputError;
    }
    PreviewOptions options = preview_;
    if (options.size.empty()) options.size = "200x200";  // 241 stdlib cells: a 3200x3200 sheet.
    std::string page;
    if (!MakePreviewPage(all, options, PreviewScript{}, "", "", "dictionary", sheet_output_, page, nullptr, sources,
                         diagnostics) ||
        !RenderPageStill(page, SheetHash(cells, options), options, sheet_output_, diagnostics,
                         SheetTimeoutMs(cells.size())))
      return kExitInputError;
    std::cout << fmt::format("contact sheet of {} entries: {}\n", cells.size(), sheet_output_);
    return kExitOk;
  }

  std::string still_, sheet_output_;
  PreviewOptions preview_;
#endif

  std::vector<std::string> modules_;
  std::string action_, query_, category_, output_ = "-";
  int au_ = 0;
  std::vector<std::string> files_read_;  // The modules loaded: no output may replace one.
  CommonOptions common_;
};

}  // namespace

std::unique_ptr<Command> MakeDictCommand() { return std::make_unique<DictCommand>(); }

}  // namespace mien::cli
