#include "mien/dictionary/json_io.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "mien/base/json_sax.h"

namespace mien {
namespace {

using nlohmann::json;
constexpr int kFormatVersion = 1;
// Bounds the depth (copies and dumps of deep values recurse) as json::parse's callback did, and
// refuses duplicate keys, which nlohmann would otherwise resolve silently in favour of the last one.
constexpr JsonDomOptions kDictionaryJson{/*max_depth=*/64, /*containers_count_themselves=*/false,
                                         /*refuse_duplicate_keys=*/true};

const char* LateralityName(Laterality l) { return l == Laterality::Left ? "L" : l == Laterality::Right ? "R" : "both"; }

// A semantic error in the document: reported with the JSON path of the offending member.
struct JsonError {
  std::string message;
};

const json& Member(const json& object, const char* key, const std::string& path) {
  auto it = object.find(key);
  if (it == object.end()) throw JsonError{fmt::format("{}: '{}' is missing", path, key)};
  return *it;
}

std::string Str(const json& object, const char* key, const std::string& path, bool required = false) {
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) throw JsonError{fmt::format("{}: '{}' is missing", path, key)};
    return "";
  }
  if (!it->is_string()) throw JsonError{fmt::format("{}.{} must be a string", path, key)};
  return it->get<std::string>();
}

double Num(const json& object, const char* key, const std::string& path, double fallback) {
  auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_number()) throw JsonError{fmt::format("{}.{} must be a number", path, key)};
  double v = it->get<double>();
  if (!std::isfinite(v)) throw JsonError{fmt::format("{}.{} must be finite", path, key)};
  return v;
}

std::vector<std::string> Strings(const json& object, const char* key, const std::string& path) {
  std::vector<std::string> out;
  auto it = object.find(key);
  if (it == object.end()) return out;
  if (!it->is_array()) throw JsonError{fmt::format("{}.{} must be an array of strings", path, key)};
  for (const json& v : *it) {
    if (!v.is_string()) throw JsonError{fmt::format("{}.{} must be an array of strings", path, key)};
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::vector<int> Ints(const json& object, const char* key, const std::string& path) {
  std::vector<int> out;
  auto it = object.find(key);
  if (it == object.end()) return out;
  if (!it->is_array()) throw JsonError{fmt::format("{}.{} must be an array of AU numbers", path, key)};
  for (const json& v : *it) {
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 99)
      throw JsonError{fmt::format("{}.{} must hold AU numbers from 1 to 99", path, key)};
    out.push_back(v.get<int>());
  }
  return out;
}

}  // namespace

std::string ExportDictionaryJson(const Dictionary& dictionary) {
  json doc;
  doc["format"] = "mien-dictionary";
  doc["version"] = kFormatVersion;
  doc["modules"] = dictionary.modules();
  json aus = json::array();
  for (const auto& [number, info] : dictionary.aus()) {
    aus.push_back({{"au", info.au},
                   {"name", info.name},
                   {"muscle", info.muscle},
                   {"region", info.region},
                   {"sides", info.sides},
                   {"excludes", info.excludes},
                   {"antagonists", info.antagonists},
                   {"module", info.module}});
  }
  doc["aus"] = std::move(aus);
  json entries = json::array();
  for (const Expression& e : dictionary.entries()) {
    json spec = json::array();
    for (const AuSpec& a : e.aus)
      spec.push_back({{"au", a.au}, {"side", LateralityName(a.laterality)}, {"intensity", a.intensity}});
    json entry = {{"name", e.name},
                  {"module", e.module},
                  {"emblems", e.emblems},
                  {"aliases", e.aliases},
                  {"aus", std::move(spec)},
                  {"timing", {{"onset", e.onset}, {"apex", e.apex}, {"offset", e.offset}}},
                  {"category", e.category},
                  {"meaning", e.meaning},
                  {"usage", e.usage},
                  {"source", e.source},
                  {"opposes", e.opposes},
                  {"follows", e.follows},
                  {"placement", PlacementName(e.placement)}};
    entry["max_hold"] = e.max_hold ? json(*e.max_hold) : json(nullptr);
    entries.push_back(std::move(entry));
  }
  doc["expressions"] = std::move(entries);
  return doc.dump(2) + "\n";
}

bool ImportDictionaryJson(FileId file, Diagnostics& diagnostics, Dictionary& dictionary) {
  const std::string& text = diagnostics.sources().file(file).text();
  SourceRange start{file, 0, 0};
  JsonDom dom;
  JsonDomError dom_error;
  if (!ParseJsonDom(text, kDictionaryJson, dom.root(), dom_error)) {
    using Kind = JsonDomError::Kind;
    if (dom_error.kind == Kind::Syntax) {
      const size_t byte = dom_error.byte;
      uint32_t at = static_cast<uint32_t>(std::min<size_t>(byte > 0 ? byte - 1 : 0, text.size()));
      std::string what = dom_error.message;
      if (size_t colon = what.find("syntax error"); colon != std::string::npos) what = what.substr(colon);
      diagnostics.Emit(DiagKind::BadDictionaryJson, {file, at, at}, fmt::format("not valid JSON: {}", what));
    } else if (dom_error.kind == Kind::Depth || dom_error.kind == Kind::DuplicateKey) {
      diagnostics.Emit(DiagKind::BadDictionaryJson, start, dom_error.message);
    } else {
      diagnostics.Emit(DiagKind::BadDictionaryJson, start, fmt::format("not valid JSON: {}", dom_error.message));
    }
    return false;
  }
  const json& doc = dom.root();
  try {
    if (!doc.is_object()) throw JsonError{"the document must be a JSON object"};
    if (Str(doc, "format", "document", true) != "mien-dictionary")
      throw JsonError{"document: 'format' must be \"mien-dictionary\""};
    const json& version = Member(doc, "version", "document");
    if (!version.is_number_integer() || version.get<long long>() < 1 || version.get<long long>() > kFormatVersion)
      throw JsonError{fmt::format("document: 'version' must be an integer from 1 to {}", kFormatVersion)};
    Dictionary staged = dictionary;
    if (auto aus = doc.find("aus"); aus != doc.end()) {
      if (!aus->is_array()) throw JsonError{"document.aus must be an array"};
      for (size_t i = 0; i < aus->size(); ++i) {
        const json& a = (*aus)[i];
        std::string path = fmt::format("aus[{}]", i);
        if (!a.is_object()) throw JsonError{path + " must be an object"};
        AuInfo info;
        const json& au = Member(a, "au", path);
        if (!au.is_number_integer() || au.get<long long>() < 1 || au.get<long long>() > 99)
          throw JsonError{path + ".au must be an AU number from 1 to 99"};
        info.au = au.get<int>();
        info.name = Str(a, "name", path);
        info.muscle = Str(a, "muscle", path);
        info.region = Str(a, "region", path);
        if (auto sides = a.find("sides"); sides != a.end()) {
          if (!sides->is_boolean()) throw JsonError{path + ".sides must be true or false"};
          info.sides = sides->get<bool>();
        }
        info.excludes = Ints(a, "excludes", path);
        info.antagonists = Ints(a, "antagonists", path);
        info.module = Str(a, "module", path);
        info.range = start;
        staged.AddAu(std::move(info));
      }
    }
    const json& entries = Member(doc, "expressions", "document");
    if (!entries.is_array()) throw JsonError{"document.expressions must be an array"};
    if (entries.size() > kMaxDictionaryEntries) {
      diagnostics.Emit(
          DiagKind::TooManyEntries, start,
          fmt::format("document.expressions has {} entries; the limit is {}", entries.size(), kMaxDictionaryEntries));
      return false;
    }
    for (size_t i = 0; i < entries.size(); ++i) {
      const json& j = entries[i];
      std::string path = fmt::format("expressions[{}]", i);
      if (!j.is_object()) throw JsonError{path + " must be an object"};
      Expression e;
      e.name = Str(j, "name", path, true);
      if (e.name.empty()) throw JsonError{path + ".name must not be empty"};
      e.module = Str(j, "module", path);
      e.emblems = Strings(j, "emblems", path);
      e.aliases = Strings(j, "aliases", path);
      if (auto aus = j.find("aus"); aus != j.end()) {
        if (!aus->is_array()) throw JsonError{path + ".aus must be an array"};
        for (size_t k = 0; k < aus->size(); ++k) {
          const json& a = (*aus)[k];
          std::string apath = fmt::format("{}.aus[{}]", path, k);
          if (!a.is_object()) throw JsonError{apath + " must be an object"};
          AuSpec spec;
          const json& au = Member(a, "au", apath);
          if (!au.is_number_integer() || au.get<long long>() < 1 || au.get<long long>() > 99)
            throw JsonError{apath + ".au must be an AU number from 1 to 99"};
          spec.au = au.get<int>();
          std::string side = Str(a, "side", apath);
          if (side.empty() || side == "both") spec.laterality = Laterality::Both;
          else if (side == "L") spec.laterality = Laterality::Left;
          else if (side == "R") spec.laterality = Laterality::Right;
          else throw JsonError{apath + ".side must be \"both\", \"L\" or \"R\""};
          spec.intensity = Num(a, "intensity", apath, 1.0);
          spec.range = start;
          e.aus.push_back(spec);
        }
      }
      if (auto timing = j.find("timing"); timing != j.end()) {
        if (!timing->is_object()) throw JsonError{path + ".timing must be an object"};
        e.onset = Num(*timing, "onset", path + ".timing", e.onset);
        e.apex = Num(*timing, "apex", path + ".timing", e.apex);
        e.offset = Num(*timing, "offset", path + ".timing", e.offset);
        // The bound a .mien definition has (definitions.cpp): a JSON entry once asked for 1e6 s
        // and the compiler for gigabytes of samples.
        for (const auto& [name, value] :
             {std::pair<const char*, double>{"onset", e.onset}, {"apex", e.apex}, {"offset", e.offset}})
          if (!(value >= 0 && value <= 3600))
            throw JsonError{path + ".timing." + name + " must be a duration between 0 and 3600 seconds"};
      }
      e.category = j.contains("category") ? Str(j, "category", path) : e.category;
      e.meaning = Str(j, "meaning", path);
      e.usage = Str(j, "usage", path);
      e.source = Str(j, "source", path);
      e.opposes = Strings(j, "opposes", path);
      e.follows = Strings(j, "follows", path);
      if (j.contains("placement")) {
        auto placement = ParsePlacement(Str(j, "placement", path));
        if (!placement) throw JsonError{path + ".placement is not a known placement"};
        e.placement = *placement;
      }
      if (auto hold = j.find("max_hold"); hold != j.end() && !hold->is_null()) {
        e.max_hold = Num(j, "max_hold", path, 0);
        if (!(*e.max_hold >= 0 && *e.max_hold <= 3600))
          throw JsonError{path + ".max_hold must be a duration between 0 and 3600 seconds"};
      }
      e.range = start;
      staged.Add(std::move(e));
    }
    for (const std::string& m : Strings(doc, "modules", "document")) {
      auto& list = staged.modules();
      if (std::find(list.begin(), list.end(), m) == list.end()) list.push_back(m);
    }
    dictionary = std::move(staged);
  } catch (const JsonError& e) {
    diagnostics.Emit(DiagKind::BadDictionaryJson, start, e.message);
    return false;
  } catch (const json::exception& e) {
    diagnostics.Emit(DiagKind::BadDictionaryJson, start, fmt::format("malformed dictionary: {}", e.what()));
    return false;
  }
  return true;
}

}  // namespace mien
