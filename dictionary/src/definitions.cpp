#include "mien/dictionary/definitions.h"

#include <algorithm>

#include <fmt/format.h>

#include "mien/syntax/values.h"

namespace mien {
namespace {

using Kind = ValueToken::Kind;

// Reads one block's fields into an entry, reporting what does not fit.
class FieldReader {
 public:
  FieldReader(const Field& field, Diagnostics& diagnostics) : field_(field), diagnostics_(diagnostics) {}

  // The values between commas, as groups ("AU6 C" is one group of two tokens).
  std::vector<std::vector<const ValueToken*>> Groups() const {
    std::vector<std::vector<const ValueToken*>> groups(1);
    for (const ValueToken& v : field_.values) {
      if (v.kind == Kind::Comma) groups.emplace_back();
      else groups.back().push_back(&v);
    }
    if (groups.back().empty()) groups.pop_back();
    return groups;
  }

  bool Names(std::vector<std::string>& out) {
    for (const auto& group : Groups()) {
      if (group.size() != 1 || group[0]->kind != Kind::Ident) return Bad(group, "a name");
      out.push_back(group[0]->text);
    }
    return Nonempty();
  }
  bool Strings(std::vector<std::string>& out) {
    for (const auto& group : Groups()) {
      if (group.size() != 1 || group[0]->kind != Kind::String) return Bad(group, "a quoted string");
      out.push_back(group[0]->text);
    }
    return Nonempty();
  }
  bool String(std::string& out) {
    auto groups = Groups();
    if (groups.size() != 1 || groups[0].size() != 1 || groups[0][0]->kind != Kind::String)
      return Bad(groups.empty() ? std::vector<const ValueToken*>{} : groups[0], "one quoted string");
    out = groups[0][0]->text;
    return true;
  }
  bool Ident(std::string& out) {
    auto groups = Groups();
    if (groups.size() != 1 || groups[0].size() != 1 || groups[0][0]->kind != Kind::Ident)
      return Bad(groups.empty() ? std::vector<const ValueToken*>{} : groups[0], "one name");
    out = groups[0][0]->text;
    return true;
  }
  bool Duration(double& out) {
    auto groups = Groups();
    if (groups.size() != 1 || groups[0].size() != 1 || groups[0][0]->kind != Kind::Duration)
      return Bad(groups.empty() ? std::vector<const ValueToken*>{} : groups[0], "a duration such as 0.4s or 400ms");
    auto v = ParseDurationText(groups[0][0]->text);
    if (!v || *v < 0 || *v > 3600) {
      diagnostics_.Emit(DiagKind::BadTiming, groups[0][0]->range,
                        fmt::format("'{}' must be a duration between 0s and 3600s", field_.key));
      return false;
    }
    out = *v;
    return true;
  }
  bool Integers(std::vector<int>& out) {
    for (const auto& group : Groups()) {
      std::optional<AuRefText> ref;
      if (group.size() == 1 && (group[0]->kind == Kind::Number || group[0]->kind == Kind::AuRef))
        ref = ParseAuRefText(group[0]->text);
      if (!ref || ref->side || ref->letter) return Bad(group, "an AU number");
      out.push_back(ref->au);
    }
    return Nonempty();
  }
  bool Bool(bool& out) {
    std::string word;
    if (!Ident(word)) return false;
    if (word == "yes" || word == "true") out = true;
    else if (word == "no" || word == "false") out = false;
    else return Bad({&field_.values[0]}, "yes or no");
    return true;
  }
  // "AU6 C", "L12 B", "AU12D", "AU25", "AU1 0.5", "AU4 70%".
  bool Aus(std::vector<AuSpec>& out) {
    for (const auto& group : Groups()) {
      std::optional<AuRefText> ref;
      if (!group.empty() && (group[0]->kind == Kind::AuRef || group[0]->kind == Kind::Number))
        ref = ParseAuRefText(group[0]->text);
      if (!ref || group.size() > 2) return Bad(group, "an AU with an optional intensity, such as AU12 D or L12 0.5");
      AuSpec spec;
      spec.au = ref->au;
      spec.laterality = ref->side == 'L' ? Laterality::Left : ref->side == 'R' ? Laterality::Right : Laterality::Both;
      spec.range = group[0]->range;
      std::optional<double> intensity = 1.0;
      if (ref->letter) intensity = IntensityFromLetter(ref->letter);
      if (group.size() == 2) {
        const ValueToken& v = *group[1];
        spec.range.end = v.range.end;
        if (ref->letter) return Bad(group, "one intensity, not two");
        if (v.kind == Kind::Ident && v.text.size() == 1) intensity = IntensityFromLetter(v.text[0]);
        else if (v.kind == Kind::Number) intensity = ParseNumberText(v.text);
        else if (v.kind == Kind::Percent) intensity = ParsePercentText(v.text);
        else intensity.reset();
        if (!intensity) return Bad(group, "an intensity: a letter A-E, a number in [0,1] or a percentage");
      }
      spec.intensity = *intensity;
      out.push_back(spec);
    }
    return Nonempty();
  }

 private:
  bool Nonempty() {
    if (!field_.values.empty()) return true;
    diagnostics_.Emit(DiagKind::BadField, field_.key_range, fmt::format("'{}' needs a value", field_.key));
    return false;
  }
  bool Bad(const std::vector<const ValueToken*>& group, const char* expected) {
    SourceRange range = group.empty() ? field_.range : group.front()->range;
    if (!group.empty()) range.end = group.back()->range.end;
    diagnostics_.Emit(DiagKind::BadField, range, fmt::format("'{}' expects {}", field_.key, expected));
    return false;
  }

  const Field& field_;
  Diagnostics& diagnostics_;
};

const char* const kExpressionFields[] = {"emblem",  "alias", "au",     "onset",   "apex",    "offset",    "category",
                                         "meaning", "usage", "source", "opposes", "follows", "placement", "max-hold"};
const char* const kAuFields[] = {"name", "muscle", "region", "sides", "excludes", "antagonist"};

template <size_t N>
void UnknownField(const Field& field, const char* const (&known)[N], const char* what, Diagnostics& diagnostics) {
  std::string list, near;
  size_t limit = std::clamp<size_t>(field.key.size() / 3, 1, 3), best = limit + 1;
  for (const char* k : known) {
    list += (list.empty() ? "" : ", ") + std::string(k);
    size_t d = EditDistance(Fold(field.key), k, limit);
    if (d < best) {
      best = d;
      near = k;
    }
  }
  if (near.empty()) {
    diagnostics.Emit(DiagKind::BadField, field.key_range,
                     fmt::format("unknown field '{}' in {}; known fields: {}", field.key, what, list));
    return;
  }
  Diagnostic& d = diagnostics.Emit(DiagKind::BadField, field.key_range,
                                   fmt::format("unknown field '{}' in {}; did you mean '{}'?", field.key, what, near));
  d.fix = FixIt{field.key_range, near};
}

void AddExpression(const Directive& d, const std::string& module, Dictionary& dictionary, Diagnostics& diagnostics) {
  if (dictionary.entries().size() >= kMaxDictionaryEntries) {
    diagnostics.Emit(
        DiagKind::TooManyEntries, d.name_range,
        fmt::format("the dictionary already has {} entries, the limit; this one is dropped", kMaxDictionaryEntries));
    return;
  }
  if (d.args.empty() || d.args[0].kind != Kind::Ident) {
    diagnostics.Emit(DiagKind::BadDirectiveValue, d.name_range,
                     "@expression needs a name, e.g. '@expression smile { ... }'");
    return;
  }
  Expression e;
  e.name = d.args[0].text;
  e.range = d.args[0].range;
  e.module = module;
  for (size_t i = 1; i < d.args.size(); ++i) {
    if (d.args[i].kind == Kind::Ident && d.args[i].text == "override") e.is_override = true;
    else diagnostics.Emit(DiagKind::BadDirectiveValue, d.args[i].range, "expected '{' or 'override' after the name");
  }
  if (!d.has_block) {
    diagnostics.Emit(DiagKind::BadDirectiveValue, d.range,
                     fmt::format("@expression {} needs a {{ ... }} block", e.name));
    return;
  }
  bool category_set = false;
  for (const Field& f : d.fields) {
    FieldReader r(f, diagnostics);
    const std::string& k = f.key;
    if (k == "emblem") r.Names(e.emblems);
    else if (k == "alias") r.Strings(e.aliases);
    else if (k == "au") r.Aus(e.aus);
    else if (k == "onset") r.Duration(e.onset);
    else if (k == "apex") r.Duration(e.apex);
    else if (k == "offset") r.Duration(e.offset);
    else if (k == "category") category_set = r.Ident(e.category);
    else if (k == "meaning") r.String(e.meaning);
    else if (k == "usage") r.String(e.usage);
    else if (k == "source") r.String(e.source);
    else if (k == "opposes" || k == "follows") {
      std::vector<std::string>& list = k == "opposes" ? e.opposes : e.follows;
      size_t before = list.size();
      r.Names(list);
      size_t g = 0;
      for (const auto& group : r.Groups()) {
        if (before + g < list.size()) e.relation_ranges[k + ":" + Fold(list[before + g])] = group[0]->range;
        ++g;
      }
    } else if (k == "placement") {
      std::string p;
      if (r.Ident(p)) {
        if (auto placement = ParsePlacement(p)) e.placement = *placement;
        else
          diagnostics.Emit(DiagKind::BadField, f.values[0].range,
                           fmt::format("unknown placement '{}'; use any, turn-start, turn-end, sentence-start, "
                                       "sentence-end or question-end",
                                       p));
      }
    } else if (k == "max-hold") {
      double hold = 0;
      if (r.Duration(hold)) e.max_hold = hold;
    } else {
      // An unclosed block reads the rest of the file as fields: only the '{' is worth reporting.
      if (!d.block_unclosed) UnknownField(f, kExpressionFields, "@expression", diagnostics);
    }
  }
  (void)category_set;
  const Expression* existing = dictionary.FindByName(e.name);
  if (existing && existing->module == module) {
    // Same module twice: keep the first; `dict check` reports duplicates by scanning modules.
    Diagnostic& diag = diagnostics.Emit(DiagKind::DuplicateName, e.range,
                                        fmt::format("expression '{}' is defined twice in module {}", e.name, module));
    diag.notes.push_back({existing->range, "first defined here"});
    return;
  }
  if (existing && !e.is_override) {
    Diagnostic& diag = diagnostics.Emit(
        DiagKind::Redefinition, e.range,
        fmt::format("'{}' redefines the entry from module {}; write '@expression {} override {{' if that is intended",
                    e.name, existing->module, e.name));
    diag.notes.push_back({existing->range, "the imported definition is here"});
  } else if (!existing && e.is_override) {
    diagnostics.Emit(DiagKind::OverrideNothing, e.range,
                     fmt::format("'{}' is marked 'override' but no imported entry has that name", e.name));
  }
  // Keys this entry takes over from other entries (a same-named entry is replaced, not shadowed).
  auto shadow = [&](const std::string& key, const char* what) {
    const Expression* other = dictionary.Lookup(key);
    if (!other || Fold(other->name) == Fold(e.name)) return;
    Diagnostic& diag = diagnostics.Emit(DiagKind::ShadowedName, e.range,
                                        fmt::format("{} '{}' of '{}' was '{}' (module {}); scripts now get '{}'", what,
                                                    key, e.name, other->name, other->module, e.name));
    diag.notes.push_back({other->range, fmt::format("'{}' is defined here", other->name)});
  };
  if (!existing) shadow(e.name, "the name");
  for (const std::string& emblem : e.emblems) shadow(emblem, "emblem");
  for (const std::string& alias : e.aliases) shadow(alias, "alias");
  dictionary.Add(std::move(e));
}

void AddAu(const Directive& d, const std::string& module, Dictionary& dictionary, Diagnostics& diagnostics) {
  std::optional<AuRefText> ref;
  if (d.args.size() == 1 && (d.args[0].kind == Kind::Number || d.args[0].kind == Kind::AuRef))
    ref = ParseAuRefText(d.args[0].text);
  if (!ref || ref->side || ref->letter || ref->au < 1 || ref->au > 99) {
    diagnostics.Emit(DiagKind::BadDirectiveValue, d.args.empty() ? d.name_range : d.args[0].range,
                     "@au needs an AU number from 1 to 99, e.g. '@au 12 { ... }'");
    return;
  }
  AuInfo info;
  info.au = ref->au;
  info.module = module;
  info.range = d.args[0].range;
  for (const Field& f : d.fields) {
    FieldReader r(f, diagnostics);
    const std::string& k = f.key;
    if (k == "name") r.String(info.name);
    else if (k == "muscle") r.String(info.muscle);
    else if (k == "region") r.Ident(info.region);
    else if (k == "sides") r.Bool(info.sides);
    else if (k == "excludes") r.Integers(info.excludes);
    else if (k == "antagonist") r.Integers(info.antagonists);
    else if (!d.block_unclosed) UnknownField(f, kAuFields, "@au", diagnostics);
  }
  dictionary.AddAu(std::move(info));
}

}  // namespace

void AddDefinitions(const Script& script, const std::string& module, Dictionary& dictionary, Diagnostics& diagnostics) {
  for (const Directive& d : script.directives) {
    if (d.name == "expression") AddExpression(d, module, dictionary, diagnostics);
    else if (d.name == "au") AddAu(d, module, dictionary, diagnostics);
  }
}

}  // namespace mien
