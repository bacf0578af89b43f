// Speech on the real face (issue 18): a compiled sentence moves the default head (ICT-FaceKit) by
// the same path as `mien render` (timeline -> CombineSpeech -> UnitDrive -> Deformer), and the
// lips close on every /m b p/ and open on the open vowels; a smile during speech keeps the mouth
// corners raised while the lips still close.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mien/runtime/animate.h"
#include "mien/runtime/default_face.h"
#include "mien/runtime/deform.h"
#include "support/compile_helpers.h"

namespace mien::runtime {
namespace {

// The mouth's midline lips, from the ICT topology. ICT's skin is mirror-symmetric with its
// midline vertices at x = 0 exactly. Cut out the mouth region (-7 < y < 0 cm: below the nose tip,
// above the chin; z > 6 cm: the front of the face), the midline vertices joined by mesh edges form
// exactly two chains, because the mouth slit separates the upper lip's surface from the lower
// lip's (they meet only at the corners): the chain that reaches up to the nose is the upper lip
// (philtrum, red of the lip, curling into the mouth), the other the lower lip (chin, red of the
// lip, into the mouth). The lip gap is the smallest distance between a vertex of one chain and a
// vertex of the other: where the lips touch when they are closed, the inner lip line's middle.
struct Lips {
  std::vector<int> upper, lower;
  int corner_left = -1, corner_right = -1;
};

Lips FindLips(const DefaultFace& face, const Deformer& deformer) {
  const Positions& X = face.mesh.vertices;
  std::set<int> midline;
  for (int i = 0; i < X.rows(); ++i)
    if (face.parts[static_cast<size_t>(i)] == HeadPart::Skin && std::abs(X(i, 0)) < 1e-6 && X(i, 1) > -7 &&
        X(i, 1) < 0 && X(i, 2) > 6)
      midline.insert(i);
  std::map<int, std::set<int>> next;
  for (const auto& f : face.mesh.faces)
    for (size_t k = 0; k < f.size(); ++k) {
      int a = f[k], b = f[(k + 1) % f.size()];
      if (midline.count(a) && midline.count(b)) next[a].insert(b), next[b].insert(a);
    }
  std::vector<std::vector<int>> chains;
  std::set<int> seen;
  for (int start : midline) {
    if (seen.count(start)) continue;
    std::vector<int> chain, todo{start};
    seen.insert(start);
    while (!todo.empty()) {
      int v = todo.back();
      todo.pop_back();
      chain.push_back(v);
      for (int w : next[v])
        if (seen.insert(w).second) todo.push_back(w);
    }
    chains.push_back(chain);
  }
  Lips lips;
  if (chains.size() != 2) return lips;
  auto top = [&](const std::vector<int>& c) {
    double y = -1e9;
    for (int v : c) y = std::max(y, X(v, 1));
    return y;
  };
  const bool first_is_upper = top(chains[0]) > top(chains[1]);
  lips.upper = chains[first_is_upper ? 0 : 1];
  lips.lower = chains[first_is_upper ? 1 : 0];
  // The mouth corners: the skin vertex each side's smile unit (ICT's mouthSmile_L / _R, AU12 at
  // intensity 1) moves farthest, which is where the upper and lower lips meet (ICT vertices 6156
  // and 5651, at x = +-2.43 cm).
  for (Side side : {Side::Left, Side::Right}) {
    const int u = deformer.IndexOf(12, side);
    if (u < 0) continue;
    std::vector<double> tau(deformer.units().size(), 0.0);
    tau[static_cast<size_t>(u)] = 1;
    std::vector<float> xyz(3 * static_cast<size_t>(X.rows()));
    deformer.Apply(tau, xyz.data());
    int best = -1;
    double most = 0;
    for (int i = 0; i < X.rows(); ++i) {
      if (face.parts[static_cast<size_t>(i)] != HeadPart::Skin) continue;
      const double moved = (Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - X.row(i).transpose()).norm();
      if (moved > most) most = moved, best = i;
    }
    (side == Side::Left ? lips.corner_left : lips.corner_right) = best;
  }
  return lips;
}

// Millimetres between the lips (the model is in cm).
double LipGapMm(const Lips& lips, const std::vector<float>& xyz) {
  double gap = 1e9;
  auto at = [&](int v) { return Eigen::Vector3d(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]); };
  for (int a : lips.upper)
    for (int b : lips.lower) gap = std::min(gap, (at(a) - at(b)).norm());
  return 10 * gap;
}

// The default head, built once (a few seconds).
struct Head {
  DefaultFace face = MakeDefaultFace();
  Deformer deformer{face.model, face.mesh.vertices};
  Lips lips = FindLips(face, deformer);
};
const Head& TheHead() {
  static const Head* head = new Head;
  return *head;
}

// A compiled script shown on the head, frame by frame, as `mien render` shows it.
struct Shown {
  test::Compiled compiled;
  Timeline combined;
  const Timeline* timeline = nullptr;
  std::unique_ptr<UnitDrive> drive;

  explicit Shown(const std::string& script) : compiled(test::CompileString(script)) {
    timeline = &CombineSpeech(compiled.result.timeline, combined);
    drive = std::make_unique<UnitDrive>(TheHead().face.model, TheHead().deformer.units(), timeline->tracks.at(0));
  }
  std::vector<float> Frame(int f) const {
    std::vector<double> tau;
    drive->Evaluate(*timeline, f, tau);
    std::vector<float> xyz(3 * static_cast<size_t>(TheHead().deformer.vertex_count()));
    TheHead().deformer.Apply(tau, xyz.data());
    return xyz;
  }
  // The middle frame of each run of frames where viseme `name` has (nearly) all the weight; for
  // the closure viseme PP the weight is exactly 1 over the middle half of each /p b m/.
  std::vector<int> Apexes(const std::string& name, double least) const {
    const Track& track = compiled.result.timeline.tracks.at(0);
    const VisemeCurve* v = nullptr;
    for (const VisemeCurve& c : track.visemes)
      if (c.viseme == name) v = &c;
    std::vector<int> out;
    if (!v) return out;
    const int frames = compiled.result.timeline.frame_count();
    const double fps = compiled.result.timeline.fps;
    int run = -1;
    double best = 0;
    int best_frame = -1;
    for (int f = 0; f <= frames; ++f) {
      const double w = f < frames ? EvaluateCurve(Curve{-1, v->keys}, f / fps) : 0;
      if (w >= least) {
        if (run < 0) run = f, best = -1;
        if (w > best + 1e-12) best = w, best_frame = f;
      } else if (run >= 0) {
        // PP: the run's middle (the weight is 1 all along it); an open vowel: its heaviest frame.
        out.push_back(least >= 1 - 1e-12 ? (run + f - 1) / 2 : best_frame);
        run = -1;
      }
    }
    return out;
  }
};

TEST(SpeechOnTheFace, TheLipsAreTwoMidlineChains) {
  const Lips& lips = TheHead().lips;
  ASSERT_FALSE(lips.upper.empty());
  ASSERT_FALSE(lips.lower.empty());
  ASSERT_GE(lips.corner_left, 0);
  ASSERT_GE(lips.corner_right, 0);
  const Positions& X = TheHead().face.mesh.vertices;
  // The corners mirror each other at the height of the lip line.
  EXPECT_NEAR(X(lips.corner_left, 0), -X(lips.corner_right, 0), 1e-4);
  EXPECT_GT(X(lips.corner_left, 0), 2);
  // ICT's neutral mouth is closed but not sealed: 0.8 mm between the lips.
  std::vector<float> neutral(X.rows() * 3);
  for (int i = 0; i < X.rows(); ++i)
    for (int k = 0; k < 3; ++k) neutral[3 * static_cast<size_t>(i) + k] = static_cast<float>(X(i, k));
  EXPECT_NEAR(LipGapMm(lips, neutral), 0.81, 0.01);
}

// Bounds: closed is under 1 mm (the figure; the neutral lips are 0.81 mm apart, the lip
// pressor of PP brings them closer); open is at least 8 mm at the heaviest frame of each /a/, a
// mouth plainly open to a viewer (ICT's full jawOpen parts the lips by about 35 mm).
constexpr double kClosedMm = 1.0;
constexpr double kOpenMm = 8.0;

TEST(SpeechOnTheFace, TheLipsCloseOnEveryBilabialAndOpenOnTheVowels) {
  Shown shown("@fps 100\nMama may buy a map.\n");
  ASSERT_EQ(shown.compiled.Codes(), "") << shown.compiled.Text();
  const Lips& lips = TheHead().lips;
  std::vector<int> closed = shown.Apexes("PP", 1 - 1e-12);
  // M-a-m-a m-ay b-uy a m-a-p: six bilabials.
  ASSERT_EQ(closed.size(), 6u);
  for (int f : closed) EXPECT_LT(LipGapMm(lips, shown.Frame(f)), kClosedMm) << "frame " << f;
  std::vector<int> open = shown.Apexes("aa", 0.5);
  ASSERT_GE(open.size(), 3u);  // The a's of "mama", "map" at least.
  for (int f : open) EXPECT_GE(LipGapMm(lips, shown.Frame(f)), kOpenMm) << "frame " << f;
}

TEST(SpeechOnTheFace, ASmileKeepsTheCornersUpWhileTheLipsClose) {
  Shown plain("@fps 100\nMama may buy a map.\n");
  Shown smiling("@fps 100\n{smile: Mama may buy a map.}\n");
  ASSERT_EQ(smiling.compiled.Codes(), "") << smiling.compiled.Text();
  const Lips& lips = TheHead().lips;
  const Positions& X = TheHead().face.mesh.vertices;
  std::vector<int> closed = smiling.Apexes("PP", 1 - 1e-12);
  ASSERT_EQ(closed.size(), 6u);
  ASSERT_EQ(closed, plain.Apexes("PP", 1 - 1e-12));  // The smile does not move the speech.
  for (int f : closed) {
    SCOPED_TRACE("frame " + std::to_string(f));
    std::vector<float> xyz = smiling.Frame(f), rest = plain.Frame(f);
    EXPECT_LT(LipGapMm(lips, xyz), kClosedMm);
    // The corners are raised: at least 3 mm above the neutral face's (a full AU12 lifts them 10 mm)
    // and above the same frame without the smile, on both sides. The first /m/ is on the smile's
    // onset, so only the frames past its attack are held to the bound.
    for (int corner : {lips.corner_left, lips.corner_right}) {
      const double lift_mm = 10 * (xyz[3 * static_cast<size_t>(corner) + 1] - X(corner, 1));
      const double plain_mm = 10 * (rest[3 * static_cast<size_t>(corner) + 1] - X(corner, 1));
      const double au12 = EvaluateChannel(
          *smiling.compiled.result.timeline.tracks[0].Find(12, corner == lips.corner_left ? Side::Left : Side::Right),
          f / smiling.timeline->fps, smiling.timeline->blend);
      if (au12 > 0.5) {
        EXPECT_GT(lift_mm, 3);
        EXPECT_GT(lift_mm - plain_mm, 3);
      }
    }
  }
}

}  // namespace
}  // namespace mien::runtime
