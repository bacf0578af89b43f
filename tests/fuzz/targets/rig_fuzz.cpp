// Fuzzes the --rig reader and writer (runtime/gltf: AnimateRig) on any bytes as a .glb or .gltf
// rig, with a fixed timeline that smiles, opens the jaw and turns the head. A refusal must be an
// error message (valid UTF-8) and no bytes; an accepted rig's output must be read again by the same reader,
// which then adds one more animation.
#include <string>

#include "mien/gltf/gltf_rig.h"
#include "fuzz_target.h"

namespace {

const mien::Timeline& FuzzTimeline() {
  static const mien::Timeline timeline = [] {
    mien::Timeline t;
    t.source = "/fuzz/talk.mien";
    t.fps = 10;
    t.duration = 0.5;
    mien::Track track;
    for (int au : {12, 26, 51}) {
      mien::Channel channel;
      channel.au = au;
      channel.curves.push_back({0, {{0.0, 0.0}, {0.5, 1.0}}});
      track.channels.push_back(channel);
    }
    t.tracks.push_back(track);
    return t;
  }();
  return timeline;
}

const mien::interop::ArkitMapping& FuzzMapping() {
  static const mien::interop::ArkitMapping mapping = [] {
    mien::interop::ArkitMapping m;
    m.rows = {{12, mien::Side::None, mien::interop::FindArkitShape("mouthSmileLeft"), 1.0, true},
              {26, mien::Side::None, mien::interop::FindArkitShape("jawOpen"), 1.0, true}};
    return m;
  }();
  return mapping;
}

// Whether `text` is well-formed UTF-8 (the messages quote parts of the input).
bool IsUtf8(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    size_t n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : 9;
    if (n == 9 || i + n >= text.size() + (n ? 0 : 1)) return false;
    for (size_t k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 2) return false;
    i += n + 1;
  }
  return true;
}

bool HasError(const mien::runtime::RigResult& result) {
  for (const auto& m : result.messages)
    if (mien::InfoOf(m.kind).default_severity == mien::Severity::Error) return true;
  return false;
}

void FuzzRig(std::string_view input) {
  using namespace mien::runtime;
  RigOptions options;
  options.binary = !input.empty() && (static_cast<unsigned char>(input.back()) & 1);
  options.rig_path = "/nonexistent-mien-fuzz/rig.gltf";  // External files are never found.
  options.output_path = "/nonexistent-mien-fuzz/out.gltf";
  RigResult result = AnimateRig(FuzzTimeline(), std::string(input), FuzzMapping(), options);
  if (result.ok == HasError(result)) mien::fuzz::Fail("rig", "ok disagrees with the messages");
  for (const auto& m : result.messages)
    if (m.message.empty() || !IsUtf8(m.message)) mien::fuzz::Fail("rig", "a message is empty or not UTF-8");
  if (!result.ok) {
    if (!result.bytes.empty()) mien::fuzz::Fail("rig", "a refused rig produced bytes");
    return;
  }
  RigResult again = AnimateRig(FuzzTimeline(), result.bytes, FuzzMapping(), options);
  if (!again.ok) mien::fuzz::Fail("rig", "the output of an accepted rig is refused: " + again.messages.back().message);
}

}  // namespace

MIEN_FUZZ_TARGET(rig, FuzzRig)
