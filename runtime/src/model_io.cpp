#include "mien/runtime/model_io.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/base/file_io.h"
#include "mien/base/json_sax.h"
#include "mien/runtime/mesh_io.h"

namespace mien::runtime {
namespace {

using nlohmann::json;

constexpr size_t kMaxUnits = 10000;
// Values inside at most 64 containers; duplicate keys refused.
constexpr JsonDomOptions kModelJson{/*max_depth=*/64, /*containers_count_themselves=*/false,
                                    /*refuse_duplicate_keys=*/true};

// Versions this build reads: 1 (linear and rotation) and 2 (adds "sampled").
constexpr int kOldestReadableVersion = 1;

json Vec(const Eigen::Vector3d& v) { return json::array({v(0), v(1), v(2)}); }

// Reads members with JSON-path messages; the first problem is kept.
class Reader {
 public:
  std::string error;

  bool Fail(const std::string& where, const std::string& what) {
    if (error.empty()) error = where + ": " + what;
    return false;
  }
  bool Number(const json& obj, const std::string& where, const char* key, double& out) {
    auto it = obj.find(key);
    if (it == obj.end()) return Fail(where, fmt::format("missing \"{}\"", key));
    if (!it->is_number()) return Fail(where + "." + key, "not a number (NaN and infinity are written as null)");
    out = it->get<double>();
    if (!std::isfinite(out)) return Fail(where + "." + key, "not finite");
    return true;
  }
  bool Array(const json& value, const std::string& where, int n, double* out) {
    if (!value.is_array() || static_cast<int>(value.size()) != n)
      return Fail(where, fmt::format("expected an array of {} numbers", n));
    for (int i = 0; i < n; ++i) {
      if (!value[static_cast<size_t>(i)].is_number()) return Fail(fmt::format("{}[{}]", where, i), "not a number");
      out[i] = value[static_cast<size_t>(i)].get<double>();
      if (!std::isfinite(out[i])) return Fail(fmt::format("{}[{}]", where, i), "not finite");
    }
    return true;
  }
  bool Vector3(const json& obj, const std::string& where, const char* key, Eigen::Vector3d& out) {
    auto it = obj.find(key);
    if (it == obj.end()) return Fail(where, fmt::format("missing \"{}\"", key));
    return Array(*it, where + "." + key, 3, out.data());
  }
  template <int R, int C>
  bool Matrix(const json& obj, const std::string& where, const char* key, Eigen::Matrix<double, R, C>& out) {
    auto it = obj.find(key);
    if (it == obj.end()) return Fail(where, fmt::format("missing \"{}\"", key));
    if (!it->is_array() || it->size() != R) return Fail(where + "." + key, fmt::format("expected {} rows", R));
    for (int r = 0; r < R; ++r) {
      double row[C];
      if (!Array((*it)[static_cast<size_t>(r)], fmt::format("{}.{}[{}]", where, key, r), C, row)) return false;
      for (int c = 0; c < C; ++c) out(r, c) = row[c];
    }
    return true;
  }
  const json* Object(const json& obj, const std::string& where, const char* key) {
    auto it = obj.find(key);
    if (it == obj.end()) {
      Fail(where, fmt::format("missing \"{}\"", key));
      return nullptr;
    }
    if (!it->is_object()) {
      Fail(where + "." + key, "not an object");
      return nullptr;
    }
    return &*it;
  }
};

bool ReadDensity(Reader& rd, const json& obj, const std::string& where, Density& phi) {
  if (!rd.Number(obj, where, "eta", phi.eta) || !rd.Vector3(obj, where, "m", phi.m) ||
      !rd.Matrix(obj, where, "B", phi.B))
    return false;
  const Eigen::Matrix3d& B = phi.B;
  if ((B - B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, B.cwiseAbs().maxCoeff()))
    return rd.Fail(where + ".B", "not symmetric");
  if (B.llt().info() != Eigen::Success) return rd.Fail(where + ".B", "not positive definite");
  return true;
}

// A strictly increasing array of vertex indices below `vertex_count`, at most `vertex_count` long.
bool ReadIndices(Reader& rd, const json& obj, const std::string& where, const char* key, int vertex_count,
                 std::vector<int>& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return rd.Fail(where, fmt::format("missing \"{}\"", key));
  if (!it->is_array()) return rd.Fail(where + "." + key, "not an array");
  if (it->size() > static_cast<size_t>(vertex_count))
    return rd.Fail(where + "." + key, fmt::format("more than vertex_count ({}) entries", vertex_count));
  out.reserve(it->size());
  for (size_t j = 0; j < it->size(); ++j) {
    const json& x = (*it)[j];
    if (!x.is_number_integer()) return rd.Fail(fmt::format("{}.{}[{}]", where, key, j), "not an integer");
    long long i = x.get<long long>();
    if (i < 0 || i >= vertex_count)
      return rd.Fail(fmt::format("{}.{}[{}]", where, key, j),
                     fmt::format("{} is not a vertex index below {}", i, vertex_count));
    if (!out.empty() && i <= out.back())
      return rd.Fail(fmt::format("{}.{}[{}]", where, key, j), "indices must be strictly increasing");
    out.push_back(static_cast<int>(i));
  }
  return true;
}

// An array of exactly `n` finite numbers.
bool ReadNumbers(Reader& rd, const json& obj, const std::string& where, const char* key, size_t n,
                 std::vector<double>& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return rd.Fail(where, fmt::format("missing \"{}\"", key));
  if (!it->is_array() || it->size() != n)
    return rd.Fail(where + "." + key, fmt::format("expected an array of {} numbers", n));
  out.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const json& x = (*it)[j];
    if (!x.is_number()) return rd.Fail(fmt::format("{}.{}[{}]", where, key, j), "not a number");
    out[j] = x.get<double>();
    if (!std::isfinite(out[j])) return rd.Fail(fmt::format("{}.{}[{}]", where, key, j), "not finite");
  }
  return true;
}

bool ReadSampled(Reader& rd, const json& s, const std::string& w, SampledField& f) {
  auto vc = s.find("vertex_count");
  if (vc == s.end() || !vc->is_number_integer()) return rd.Fail(w, "\"vertex_count\" must be an integer");
  long long n = vc->get<long long>();
  if (n < 1 || n > kMaxMeshVertices)
    return rd.Fail(w + ".vertex_count", fmt::format("{} is not 1-{}", n, kMaxMeshVertices));
  f.vertex_count = static_cast<int>(n);
  if (!ReadIndices(rd, s, w, "indices", f.vertex_count, f.indices)) return false;
  std::vector<double> deltas;
  if (!ReadNumbers(rd, s, w, "deltas", 3 * f.indices.size(), deltas)) return false;
  f.deltas.resize(static_cast<Eigen::Index>(f.indices.size()), 3);
  for (size_t j = 0; j < deltas.size(); ++j)
    f.deltas(static_cast<Eigen::Index>(j / 3), static_cast<Eigen::Index>(j % 3)) = static_cast<float>(deltas[j]);
  if (s.contains("screw")) {
    const json* screw = rd.Object(s, w, "screw");
    const std::string sw = w + ".screw";
    if (!screw || !rd.Vector3(*screw, sw, "pivot", f.pivot) || !rd.Vector3(*screw, sw, "axis", f.axis) ||
        !rd.Number(*screw, sw, "angle_rad", f.angle_rad) || !rd.Number(*screw, sw, "slide", f.slide) ||
        !ReadIndices(rd, *screw, sw, "indices", f.vertex_count, f.turn_indices))
      return false;
    if (!(f.axis.norm() > 1e-12)) return rd.Fail(sw + ".axis", "zero vector");
    f.axis.normalize();
    std::vector<double> weights;
    if (!ReadNumbers(rd, *screw, sw, "weights", f.turn_indices.size(), weights)) return false;
    for (size_t j = 0; j < weights.size(); ++j) {
      if (weights[j] < 0 || weights[j] > 1) return rd.Fail(fmt::format("{}.weights[{}]", sw, j), "not in [0, 1]");
      f.turn_weights.push_back(static_cast<float>(weights[j]));
    }
  }
  return true;
}

bool ReadUnit(Reader& rd, const json& u, const std::string& where, AuUnit& unit, int version) {
  if (!u.is_object()) return rd.Fail(where, "not an object");
  auto au = u.find("au");
  if (au == u.end() || !au->is_number_integer()) return rd.Fail(where, "\"au\" must be an integer");
  long long au_number = au->get<long long>();
  if (au_number < 1 || au_number > 99)
    return rd.Fail(where + ".au", fmt::format("{} is not an AU number 1-99", au_number));
  unit.au = static_cast<int>(au_number);
  auto side = u.find("side");
  std::string side_text = side != u.end() && side->is_string() ? side->get<std::string>() : "?";
  if (side_text == "L") unit.side = Side::Left;
  else if (side_text == "R") unit.side = Side::Right;
  else if (side_text.empty()) unit.side = Side::None;
  else return rd.Fail(where + ".side", "must be \"L\", \"R\" or \"\"");
  auto form = u.find("form");
  std::string form_text = form != u.end() && form->is_string() ? form->get<std::string>() : "?";
  if (form_text == "linear") {
    unit.form = AuForm::Linear;
    const json* psi = rd.Object(u, where, "psi");
    if (!psi || !rd.Matrix(*psi, where + ".psi", "A", unit.psi.A)) return false;
    auto c = psi->find("c");
    if (c == psi->end()) return rd.Fail(where + ".psi", "missing \"c\"");
    if (!rd.Array(*c, where + ".psi.c", 2, unit.psi.c.data())) return false;
    const json* phi = rd.Object(u, where, "phi");
    if (!phi || !ReadDensity(rd, *phi, where + ".phi", unit.phi)) return false;
  } else if (form_text == "rotation") {
    unit.form = AuForm::Rotation;
    const json* r = rd.Object(u, where, "rotation");
    std::string w = where + ".rotation";
    Rotation& rot = unit.rotation;
    if (!r || !rd.Vector3(*r, w, "pivot", rot.pivot) || !rd.Vector3(*r, w, "axis", rot.axis) ||
        !rd.Number(*r, w, "max_angle_rad", rot.max_angle_rad) ||
        !rd.Vector3(*r, w, "falloff_direction", rot.falloff_direction) || !rd.Number(*r, w, "full_at", rot.full_at) ||
        !rd.Number(*r, w, "zero_at", rot.zero_at))
      return false;
    if (!(rot.axis.norm() > 1e-12)) return rd.Fail(w + ".axis", "zero vector");
    if (!(rot.falloff_direction.norm() > 1e-12)) return rd.Fail(w + ".falloff_direction", "zero vector");
    rot.axis.normalize();
    rot.falloff_direction.normalize();
    if (r->contains("region")) {
      const json* region = rd.Object(*r, w, "region");
      if (!region || !ReadDensity(rd, *region, w + ".region", rot.region)) return false;
      rot.has_region = true;
    }
  } else if (form_text == "sampled" && version >= 2) {
    unit.form = AuForm::Sampled;
    const json* sampled = rd.Object(u, where, "sampled");
    if (!sampled || !ReadSampled(rd, *sampled, where + ".sampled", unit.sampled)) return false;
  } else {
    return rd.Fail(where + ".form", version >= 2 ? "must be \"linear\", \"rotation\" or \"sampled\""
                                                 : "must be \"linear\" or \"rotation\" (version 1)");
  }
  auto fit = u.find("fit");
  if (fit != u.end()) {
    if (!fit->is_object()) return rd.Fail(where + ".fit", "not an object");
    FitStats& s = unit.fit;
    if (fit->contains("method") && (*fit)["method"].is_string()) s.method = (*fit)["method"].get<std::string>();
    if (fit->contains("points") && (*fit)["points"].is_string()) s.points = (*fit)["points"].get<std::string>();
    if (fit->contains("point_count") && (*fit)["point_count"].is_number_integer()) {
      long long n = (*fit)["point_count"].get<long long>();
      if (n < 0 || n > kMaxMeshVertices) return rd.Fail(where + ".fit.point_count", "out of range");
      s.point_count = static_cast<int>(n);
    }
    if (fit->contains("mean_error") && (*fit)["mean_error"].is_number())
      s.mean_error = (*fit)["mean_error"].get<double>();
    if (fit->contains("evaluations") && (*fit)["evaluations"].is_number_integer()) {
      long long n = (*fit)["evaluations"].get<long long>();
      s.evaluations = n < 0 || n > 2'000'000'000 ? 0 : static_cast<int>(n);
    }
    if (fit->contains("seconds") && (*fit)["seconds"].is_number()) s.seconds = (*fit)["seconds"].get<double>();
  }
  return true;
}

}  // namespace

std::string ModelToJson(const AuModel& model) {
  json doc;
  doc["format"] = "mien-au-model";
  doc["version"] = AuModel::kFormatVersion;
  doc["units"] = model.units;
  doc["mm_per_unit"] = model.mm_per_unit;
  json aus = json::array();
  for (const AuUnit& unit : model.units_list) {
    json u;
    u["au"] = unit.au;
    u["side"] = SideSuffix(unit.side);
    u["form"] = AuFormName(unit.form);
    if (unit.form == AuForm::Linear) {
      u["psi"] = {{"A", json::array({json::array({unit.psi.A(0, 0), unit.psi.A(0, 1), unit.psi.A(0, 2)}),
                                     json::array({unit.psi.A(1, 0), unit.psi.A(1, 1), unit.psi.A(1, 2)})})},
                  {"c", json::array({unit.psi.c(0), unit.psi.c(1)})}};
      json B = json::array();
      for (int r = 0; r < 3; ++r) B.push_back(json::array({unit.phi.B(r, 0), unit.phi.B(r, 1), unit.phi.B(r, 2)}));
      u["phi"] = {{"eta", unit.phi.eta}, {"m", Vec(unit.phi.m)}, {"B", B}};
    } else if (unit.form == AuForm::Sampled) {
      const SampledField& f = unit.sampled;
      json deltas = json::array();
      for (Eigen::Index j = 0; j < f.deltas.rows(); ++j)
        for (int k = 0; k < 3; ++k) deltas.push_back(f.deltas(j, k));
      u["sampled"] = {{"vertex_count", f.vertex_count}, {"indices", f.indices}, {"deltas", deltas}};
      if (f.has_screw())
        u["sampled"]["screw"] = {{"pivot", Vec(f.pivot)}, {"axis", Vec(f.axis)},       {"angle_rad", f.angle_rad},
                                 {"slide", f.slide},      {"indices", f.turn_indices}, {"weights", f.turn_weights}};
    } else {
      const Rotation& r = unit.rotation;
      u["rotation"] = {{"pivot", Vec(r.pivot)},
                       {"axis", Vec(r.axis)},
                       {"max_angle_rad", r.max_angle_rad},
                       {"falloff_direction", Vec(r.falloff_direction)},
                       {"full_at", r.full_at},
                       {"zero_at", r.zero_at}};
      if (r.has_region) {
        json B = json::array();
        for (int k = 0; k < 3; ++k) B.push_back(json::array({r.region.B(k, 0), r.region.B(k, 1), r.region.B(k, 2)}));
        u["rotation"]["region"] = {{"eta", r.region.eta}, {"m", Vec(r.region.m)}, {"B", B}};
      }
    }
    u["fit"] = {{"method", unit.fit.method},           {"points", unit.fit.points},
                {"point_count", unit.fit.point_count}, {"mean_error", unit.fit.mean_error},
                {"evaluations", unit.fit.evaluations}, {"seconds", unit.fit.seconds}};
    aus.push_back(u);
  }
  doc["aus"] = aus;
  return doc.dump(2) + "\n";
}

std::optional<AuModel> ParseModel(const std::string& path, const std::string& text, SourceManager& sources,
                                  Diagnostics& diagnostics) {
  // Depth limit and duplicate keys, which nlohmann would otherwise accept (last one wins).
  JsonDom dom;
  JsonDomError dom_error;
  if (!ParseJsonDom(text, kModelJson, dom.root(), dom_error)) {
    if (dom_error.kind == JsonDomError::Kind::Syntax) {
      FileId id = sources.Add(path, text);
      // Within the text as SourceFile keeps it, which drops a UTF-8 byte-order mark.
      const size_t kept = sources.file(id).text().size(), bom = text.size() - kept;
      const size_t byte = dom_error.byte ? dom_error.byte - 1 : 0;
      uint32_t at = static_cast<uint32_t>(std::min(byte > bom ? byte - bom : 0, kept));
      diagnostics.Emit(DiagKind::ModelMalformed, SourceRange{id, at, at},
                       fmt::format("invalid JSON: {}", dom_error.message));
    } else if (dom_error.kind == JsonDomError::Kind::Depth || dom_error.kind == JsonDomError::Kind::DuplicateKey) {
      diagnostics.EmitForPath(DiagKind::ModelMalformed, path, dom_error.message);
    } else {
      diagnostics.EmitForPath(DiagKind::ModelMalformed, path, fmt::format("invalid JSON: {}", dom_error.message));
    }
    return std::nullopt;
  }
  json& doc = dom.root();
  Reader rd;
  AuModel model;
  if (!doc.is_object() || doc.value("format", std::string()) != "mien-au-model") {
    diagnostics.EmitForPath(DiagKind::ModelMalformed, path, "not a mien AU model (\"format\": \"mien-au-model\")");
    return std::nullopt;
  }
  const long long version =
      doc.contains("version") && doc["version"].is_number_integer() ? doc["version"].get<long long>() : 0;
  if (version < kOldestReadableVersion || version > AuModel::kFormatVersion) {
    diagnostics.EmitForPath(
        DiagKind::ModelMalformed, path,
        fmt::format("version: this build reads versions {} to {}", kOldestReadableVersion, AuModel::kFormatVersion));
    return std::nullopt;
  }
  if (doc.contains("units") && doc["units"].is_string()) model.units = doc["units"].get<std::string>();
  if (doc.contains("mm_per_unit")) {
    if (!rd.Number(doc, "$", "mm_per_unit", model.mm_per_unit) || !(model.mm_per_unit > 0))
      rd.Fail("mm_per_unit", "must be a positive number");
  }
  auto aus = doc.find("aus");
  if (rd.error.empty() && (aus == doc.end() || !aus->is_array())) rd.Fail("$", "missing array \"aus\"");
  if (rd.error.empty() && aus->size() > kMaxUnits) rd.Fail("aus", fmt::format("more than {} units", kMaxUnits));
  if (rd.error.empty()) {
    for (size_t i = 0; i < aus->size() && rd.error.empty(); ++i) {
      AuUnit unit;
      std::string where = fmt::format("aus[{}]", i);
      if (!ReadUnit(rd, (*aus)[i], where, unit, static_cast<int>(version))) break;
      if (model.Find(unit.au, unit.side)) {
        rd.Fail(where, fmt::format("AU{}{}{} appears twice", unit.au, unit.side == Side::None ? "" : "_",
                                   SideSuffix(unit.side)));
        break;
      }
      model.units_list.push_back(std::move(unit));
    }
  }
  if (!rd.error.empty()) {
    diagnostics.EmitForPath(DiagKind::ModelMalformed, path, rd.error);
    return std::nullopt;
  }
  return model;
}

std::optional<AuModel> LoadModel(const std::string& path, SourceManager& sources, Diagnostics& diagnostics) {
  std::optional<std::string> text = ReadFileBytes(path, diagnostics);
  if (!text) return std::nullopt;
  return ParseModel(path, *text, sources, diagnostics);
}

bool WriteModel(const std::string& path, const AuModel& model, Diagnostics& diagnostics) {
  std::string error;
  if (WriteFileAtomically(path, ModelToJson(model), error)) return true;
  diagnostics.EmitForPath(DiagKind::OutputNotWritable, path, error);
  return false;
}

}  // namespace mien::runtime
