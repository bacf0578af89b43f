// Runtime benchmark (issue #3), one run:
//  1. fit time per AU: our two-step Nelder-Mead against scipy's (Debian /usr/bin/python3) on the
//     same 600 points from the same start, with final objectives (converging at least as well);
//  2. deformation throughput on the ICT mesh with 20 active AUs: the precomputed Deformer against
//     a naive per-frame evaluation of form (1), and against memory bandwidth measured here.
// Usage: runtime_bench [--quick]   (MIEN_SHARED_DATA overrides the data folder)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compiler/diagnostics/render.h"
#include "mien/runtime/au_targets.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/fit.h"
#include "mien/runtime/mesh_io.h"

using namespace mien;
using namespace mien::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Best-of-5 single-threaded copy of 256 MiB: bytes read + written per second.
double MemoryBandwidth() {
  const size_t n = size_t(256) << 20;
  std::vector<char> a(n, 1), b(n, 2);
  double best = 1e9;
  for (int r = 0; r < 5; ++r) {
    auto t = Clock::now();
    std::memcpy(b.data(), a.data(), n);
    best = std::min(best, Since(t));
    a[r] = b[n - 1 - r];  // Keep the copies observable.
  }
  return 2.0 * n / best;
}

nlohmann::json Rows(const Positions& p) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < p.rows(); ++i) rows.push_back({p(i, 0), p(i, 1), p(i, 2)});
  return rows;
}
std::vector<double> Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const char* env = std::getenv("MIEN_SHARED_DATA");
  std::string data = env && *env ? env : MIEN_SHARED_DATA_DEFAULT;
  std::string dir = data + "/ict-facekit";
  SourceManager sources;
  Diagnostics diagnostics(sources);
  std::vector<TargetSpec> specs;
  std::string error;
  IctTargetSpecs(dir, "all", specs, error);
  AuInputs inputs;
  if (!LoadAuInputs(IctNeutralPath(dir), specs, sources, diagnostics, inputs)) {
    fmt::print(stderr, "{}", RenderText(diagnostics));
    return 1;
  }
  const double bandwidth = MemoryBandwidth();
  fmt::print("memory bandwidth (memcpy, 1 thread): {:.1f} GB/s\n\n", bandwidth / 1e9);

  // ---- 1. Fit time per AU against scipy.
  PointSelection selection;
  selection.begin = kIctFaceBegin;
  selection.end = kIctFaceEnd;
  NelderMeadOptions options;
  const std::vector<std::string>& reference = IctReferenceShapes();
  nlohmann::json problems = nlohmann::json::array();
  std::vector<MeasuredPoints> measured;
  std::vector<std::string> names;
  for (const AuTarget& t : inputs.targets) {
    if (std::find(reference.begin(), reference.end(), t.spec.name) == reference.end()) continue;
    MeasuredPoints points = SelectPoints(inputs.neutral.vertices, t.displacement, selection);
    TwoStepStart start = MakeTwoStepStart(points);
    // scipy's tolerances are absolute; ours relative to max(1, |x|) and |f|: give scipy the same
    // x tolerance and an f tolerance at our relative level times the start value.
    problems.push_back({{"name", t.spec.name},
                        {"positions", Rows(points.positions)},
                        {"displacements", Rows(points.displacements)},
                        {"phi0", Vec(start.phi0)},
                        {"phi_step", Vec(start.phi_step)},
                        {"psi0", Vec(start.psi0)},
                        {"psi_step", Vec(start.psi_step)},
                        {"xatol", options.x_tolerance},
                        {"fatol", 1e-12},
                        {"maxfev", options.max_evaluations}});
    measured.push_back(points);
    names.push_back(t.spec.name);
  }
  std::string problem_path = (std::filesystem::temp_directory_path() / "mien_bench_problems.json").string();
  std::ofstream(problem_path) << nlohmann::json{{"problems", problems}}.dump();
  std::string command = fmt::format("/usr/bin/python3 {}/scipy_fit.py {} {}", MIEN_BENCH_DIR, problem_path, quick ? 1 : 3);
  std::map<std::string, nlohmann::json> scipy;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char line[4096];
    while (std::fgets(line, sizeof line, pipe)) {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object()) scipy[j["name"].get<std::string>()] = j;
    }
    pclose(pipe);
  }
  std::remove(problem_path.c_str());
  fmt::print("Two-step fit (phi by eq. 6, then Psi by eq. 4), 600 points each, same start:\n");
  fmt::print("{:<16} {:>9} {:>9} {:>8} | {:>12} {:>12} {:>12} {:>12} | {:>7} {:>7}\n", "shape", "ours ms", "scipy ms",
             "speedup", "E_phi ours", "E_phi scipy", "E_psi ours", "E_psi scipy", "evl us", "evl sp");
  std::vector<double> speedups;
  int not_worse = 0;
  for (size_t i = 0; i < measured.size(); ++i) {
    FitReport report;
    double best = 1e9;
    for (int r = 0; r < (quick ? 1 : 5); ++r) {
      auto t = Clock::now();
      FitLinearTwoStep(1, Side::None, measured[i], options, &report);
      best = std::min(best, Since(t));
    }
    auto it = scipy.find(names[i]);
    if (it == scipy.end()) {
      fmt::print("{:<16} {:>9.2f}  (scipy run failed: is python3-scipy installed for /usr/bin/python3?)\n", names[i], 1e3 * best);
      continue;
    }
    const nlohmann::json& s = it->second;
    double speedup = s["seconds"].get<double>() / best;
    speedups.push_back(speedup);
    double pv = s["phi_value"].get<double>(), sv = s["psi_value"].get<double>();
    // "At least as well": our objective no higher than scipy's beyond rounding (1e-9 relative).
    bool ok = report.phi_objective <= pv * (1 + 1e-9) + 1e-15 && report.psi_objective <= sv * (1 + 1e-9) + 1e-15;
    not_worse += ok;
    fmt::print("{:<16} {:>9.2f} {:>9.2f} {:>7.1f}x | {:>12.6g} {:>12.6g} {:>12.6g} {:>12.6g} | {:>7} {:>7}{}\n", names[i],
               1e3 * best, 1e3 * s["seconds"].get<double>(), speedup, report.phi_objective, pv, report.psi_objective, sv,
               report.phi_evaluations + report.psi_evaluations,
               s["phi_nfev"].get<int>() + s["psi_nfev"].get<int>(), ok ? "" : "  (ours higher)");
  }
  if (!speedups.empty()) {
    std::sort(speedups.begin(), speedups.end());
    fmt::print("speedup over scipy: median {:.1f}x, min {:.1f}x, max {:.1f}x; objectives no worse than scipy's on {} of {}\n\n",
               speedups[speedups.size() / 2], speedups.front(), speedups.back(), not_worse, speedups.size());
  }

  // ---- 2. Deformation throughput, 20 active AUs on the full ICT mesh.
  AuModel model;
  AuFitter fitter;
  for (const AuTarget& t : inputs.targets) {
    if (model.units_list.size() == 20) break;
    if (ChooseForm(t.spec.au, FormChoice::Auto) != AuForm::Linear) continue;
    MeasuredPoints points = SelectPoints(inputs.neutral.vertices, t.displacement, selection);
    FitOptions fast;
    fast.refine = false;
    model.units_list.push_back(AuFitter(fast).Fit(t.spec.au, t.spec.side, points).chosen);
  }
  const Positions& vertices = inputs.neutral.vertices;
  const int frames = quick ? 30 : 300;
  const int units = static_cast<int>(model.units_list.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<std::vector<double>> taus(frames, std::vector<double>(units));
  for (auto& tau : taus)
    for (double& t : tau) t = u(rng);
  auto t0 = Clock::now();
  Deformer deformer(model, vertices);
  double precompute = Since(t0);
  std::vector<float> out(3 * vertices.rows());
  double best = 1e9;
  for (int r = 0; r < 3; ++r) {
    auto t = Clock::now();
    for (const auto& tau : taus) deformer.Apply(tau, out.data());
    best = std::min(best, Since(t));
  }
  const int naive_frames = quick ? 3 : 10;
  Positions naive_out;
  auto tn = Clock::now();
  for (int f = 0; f < naive_frames; ++f) DeformNaive(model, vertices, deformer.units(), taus[f], naive_out);
  double naive = Since(tn) / naive_frames;
  double per_frame = best / frames;
  double nominal = double(vertices.rows()) * units;
  double stored = double(deformer.stored_products());
  // Bytes a frame must move at least: the neutral positions and the output (12 B per vertex each)
  // plus every stored field entry (12 B).
  double bytes = 24.0 * vertices.rows() + 12.0 * stored;
  fmt::print("Deformation: ICT mesh {} vertices, {} active linear AUs, {} frames (fields precomputed in {:.0f} ms; "
             "stored {:.0f} of {:.0f} vertex x AU entries after truncation)\n",
             vertices.rows(), units, frames, 1e3 * precompute, stored, nominal);
  fmt::print("  precomputed fields: {:.3f} ms/frame = {:.0f} frames/s, {:.2f} G vertex x AU products/s (nominal V x AUs)\n",
             1e3 * per_frame, 1 / per_frame, nominal / per_frame / 1e9);
  fmt::print("  naive form (1) per frame: {:.1f} ms/frame = {:.1f} frames/s, {:.3f} G products/s; precomputed is {:.0f}x faster\n",
             1e3 * naive, 1 / naive, nominal / naive / 1e9, naive / per_frame);
  fmt::print("  memory traffic {:.2f} MB/frame -> {:.1f} GB/s = {:.0f}% of the measured {:.1f} GB/s copy bandwidth\n",
             bytes / 1e6, bytes / per_frame / 1e9, 100 * bytes / per_frame / bandwidth, bandwidth / 1e9);
  return 0;
}
