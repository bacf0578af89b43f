// The timeline as a new animation of a user's own glTF 2.0 / GLB rig: its ARKit-named morph
// targets (through the AU -> ARKit mapping) and its head joint, everything else in the file kept
// (docs/interop.md, "Animation onto your own rig").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/interop/arkit_mapping.h"
#include "mien/interop/livelink.h"
#include "mien/timeline/timeline.h"

namespace mien::runtime {

// Bounds on the rig file, checked before tinygltf parses it (docs/limits.md, "glTF rigs").
struct RigLimits {
  size_t max_file_bytes = size_t{256} << 20;      // The .glb or .gltf file itself.
  size_t max_json_bytes = size_t{64} << 20;       // Its JSON (the whole .gltf, a .glb's JSON chunk).
  size_t max_external_bytes = size_t{256} << 20;  // All external buffers it names, together.
  size_t max_json_depth = 64;                     // Containers inside containers (extras included).
  size_t max_nodes = 100000;
  size_t max_meshes = 10000;
  size_t max_morph_targets = 100000;  // Over every primitive of every mesh.
  size_t max_accessors = 1000000;
  // Keyframes x animated values (weights, 4 per rotation) of the new animation: 2^28 floats, 1 GiB.
  double max_animation_values = double(1 << 28);
};

struct RigOptions {
  bool binary = false;             // Write .glb (true) or .gltf with embedded buffers.
  int track = 0;                   // Which timeline track animates the rig.
  std::string head_node;           // The joint the head AUs turn, by exact name; empty: found by name.
  std::string rig_path;            // The rig file's path: its folder holds the files it names.
  std::string output_path;         // Where the result goes: external image URIs are made relative to it.
  interop::LiveLinkAngles angles;  // Radians a head AU turns at 1.0 (the Live Link export's).
  RigLimits limits;
};

// One problem or report of the rig export, to be emitted against the rig file.
struct RigMessage {
  DiagKind kind;
  std::string message;
};

struct RigResult {
  bool ok = false;                   // `bytes` holds the output; false: an error is among `messages`.
  std::string bytes;                 // The rewritten .glb or .gltf.
  std::vector<RigMessage> messages;  // Errors (then nothing is written) and warnings W0720-W0722.
  std::string head_node;             // The node the head AUs turn, "" when none.
  size_t animated_meshes = 0;        // Meshes whose weights the new animation drives.
  size_t matched_targets = 0;        // Their morph targets with an ARKit name.
};

// The ARKit shape (an index into interop::LiveLinkShapeOrder()) a morph target named `name`
// stands for, ignoring case and a prefix ending in '.', ':', '|', '_', '-' or ' ' ("jawOpen",
// "JawOpen", "ARKit_jawOpen", "blendShape1.jawOpen", "mouthSmile_L"); -1 for none.
int RigTargetShape(const std::string& name);

// Whether node name `name` names a head ("head") or neck ("neck") joint: the word itself, in any
// case, alone or after a prefix ending in ':', '_', '.', '|', '-' or ' ' ("mixamorig:Head",
// "J_Bip_C_Head").
bool RigJointNamed(const std::string& name, const char* joint);

// Reads the rig `file_bytes` (the whole .gltf or .glb file, already read within
// limits.max_file_bytes) and writes it again with one more animation, named after the timeline's
// script: per frame of `timeline`, the weights of every mesh that has morph targets with ARKit
// names (the shapes `mapping` gives the track's channels, the other targets at their rest
// weight), and the rotation of the head joint (AU51-56 by `angles`, about the scene's axes, composed
// with the joint's rest rotation). Every count is checked before the file is parsed.
RigResult AnimateRig(const Timeline& timeline, const std::string& file_bytes, const interop::ArkitMapping& mapping,
                     const RigOptions& options);

}  // namespace mien::runtime
