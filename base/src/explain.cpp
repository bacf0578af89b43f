#include "mien/base/explain.h"

#include <fmt/format.h>

namespace mien {
namespace {

struct Explanation {
  DiagKind kind;
  const char* rationale;
  const char* example;  // A script that triggers it.
  const char* remedy;
};

// Every rule of the grammar of expressions has an entry; other kinds fall back to their summary.
const Explanation kExplanations[] = {
    {DiagKind::VisemeTableError,
     "The mouth follows the speech through two tables in the stdlib folder: visemes.csv (each viseme's "
     "mouth AUs, ARKit weights and coarticulation parameters) and viseme_phones.csv (which viseme each "
     "phone of espeak-ng, ARPAbet or IPA shows). The compiler reads them whenever visemes are on, so a "
     "copy of the stdlib with a broken row stops the compile rather than giving a wrong mouth "
     "(docs/visemes.md).",
     "(a stdlib copy whose visemes.csv has 'aa,1,0.06,x,0,...': 'x' is not a number)",
     "Fix the row the message names, or compile with --no-visemes (or @set speech.visemes off) when "
     "the mouth is driven elsewhere."},
    {DiagKind::ExclusiveAus,
     "Some Action Units cannot be shown at the same moment because they are opposite states of the same "
     "body part: the jaw cannot be both dropped (AU26) and stretched open (AU27), the lids cannot be "
     "closed (AU43) while raised (AU5), the head cannot turn left (AU51) and right (AU52). The FACS "
     "catalogue (stdlib/facs.mien, field 'excludes') lists these pairs; when two instances on one track "
     "drive an excluded pair that the writer held together, the face cannot show the script.",
     "{AU26: Open wide [AU27] now.}",
     "Expressions written one after the other are a sequence, not a conflict: the later one takes the "
     "channel over (docs/language.md, Sequences). The error is for AUs asked for together: one emblem "
     "naming both, a point inside the other's span, two points before one word. Move one emblem by the "
     "time the message gives (or out of the span), shorten one with dur=, or pick an expression without "
     "the conflicting AU."},
    {DiagKind::OpposingNearby,
     "Expressions of opposite meaning (the dictionary relation 'opposes': happiness vs sadness, "
     "agreement vs disagreement) read as a contradiction or a glitch when they follow each other too "
     "closely. The distance is measured between the instances' starts, in seconds and in words; it "
     "warns when both are closer than the limits (@set opposing.seconds, default 2s; @set "
     "opposing.words, default 4).",
     "I was [listening] but then [boredom] crept in.",
     "Put more text between them, or remove one; if the switch is intended (a sudden change of mood), "
     "silence the line with '# mien: ignore opposing-nearby'."},
    {DiagKind::Misplaced,
     "Some expressions belong to a position in the sentence or the turn (field 'placement'): question "
     "brows at the end of a question, a greeting at the start of a turn, a farewell at its end. Placed "
     "elsewhere they say something else (raised brows mid-sentence read as emphasis or surprise). "
     "'question-end' means at the last word of a sentence ending in '?' (or right after it); "
     "'sentence-end' and 'turn-end' at the last word; 'sentence-start' and 'turn-start' at the first "
     "word. '@set placement.words N' widens the window to N words.",
     "Is this [question_brows] the way to the station?",
     "Move the emblem to where the dictionary says it belongs, or use an expression with placement any."},
    {DiagKind::SplitsWord,
     "An emblem written inside a word (no space on either side) splits the word for the speech timing "
     "and is almost always a typo. A point emblem aligns to the next word.",
     "Nice to se[smile]e you.", "Put a space before the emblem, or move it before the word."},
    {DiagKind::HeldTooLong,
     "Spontaneous expressions rarely stay at their apex for long: most last 0.5 to 4 seconds in all; "
     "a held smile or frown past that reads as posed or frozen. The limit is the entry's 'max-hold' or "
     "its category's default (emotion 4s, conversational 2s, micro 0.5s, manipulator 1s, head and gaze "
     "3s, emblem 2s, blend 4s).",
     "{smile: This is a very long sentence that goes on and on and on, with no end in sight at all.}",
     "Cover fewer words, give hold= or dur= explicitly shorter, or split into two instances."},
    {DiagKind::AuSaturation,
     "When instances overlap, their intensities for a shared AU would sum past 1.0. With the default "
     "blend rule (per-AU maximum, as in Greta) the weaker instance is hidden while the stronger lasts; "
     "with '@set blend sum' the sum is clipped at 1.0. Either way the result differs from what the "
     "script seems to ask for.",
     "{happiness: What a [happiness_strong] day.}",
     "Lower one intensity (e.g. [happiness_strong 40%]) or let the instances not overlap."},
    {DiagKind::LipsClosedOverSpeech,
     "Nobody speaks through pressed, tightened or sucked-in lips (AU24, AU23, AU28): the lips must part "
     "and close for the words. While the face speaks the visemes own the mouth AUs they drive (AU24, "
     "AU28: docs/visemes.md), so such an expression held over two or more words (at a third of its "
     "intensity or more at each word's middle) shows only in the pauses; one the speech does not drive "
     "(AU23) stays on and fights the visemes.",
     "{AU24: Please do not say that.}",
     "Press the lips before or after the words (a point emblem in a pause), or compile with "
     "--no-visemes when the mouth is driven elsewhere."},
    {DiagKind::MouthOpenOverBilabial,
     "An expression that holds the mouth wide open (AU27 mouth stretch at 0.3 or more, or AU26 jaw drop at "
     "0.9 or more) over a /p b m/ cannot keep it open there: the lips close for the bilabial "
     "(docs/visemes.md, the closure rule), so the open mouth snaps shut and opens again. Parted lips "
     "(AU25) and a smaller jaw drop, as in laughing or smiling speech, are not flagged.",
     "{AU27: Mama made a map.}",
     "Let the open mouth end before the bilabial or start after it, open it with a smaller intensity, or "
     "compile with --no-visemes when the mouth is driven elsewhere."},
    {DiagKind::UsuallyFollows,
     "The dictionary records co-occurrence habits ('follows'): relief usually follows fear or surprise, "
     "for example. When an instance appears without its usual predecessor on the same track within the "
     "last few seconds, this note points it out; it is advice, not an error.",
     "[relief] Finally home.", "Consider adding the preceding expression, or ignore the note."},
    {DiagKind::AntagonisticAus,
     "Antagonistic AUs (field 'antagonist' in the catalogue, e.g. AU12 lip corner puller vs AU15 "
     "depressor) can be combined, but together they partly cancel and the result is often a masked or "
     "ambiguous expression.",
     "[smile] Really [sadness] now?", "Intended masking is fine; otherwise drop one of the two."},
    {DiagKind::UnknownEmblem,
     "Every emblem must name an entry of the nonverbal dictionary: its name, one of its emblems, or an "
     "alias, compared case-insensitively. The compiler suggests the closest names by edit distance.",
     "Hello [smlie] there.",
     "Fix the spelling, import the module that defines it (@import), or define it with @expression."},
    {DiagKind::UnknownEmoticon,
     "Text that looks like an emoticon is looked up among the dictionary's aliases. When none matches it "
     "stays plain text, which is usually not what the writer meant.",
     "Fine by me =/",
     "Use a declared alias (mien dict search), declare it with 'alias' in your own @expression, or escape "
     "it with a backslash."},
    {DiagKind::SpeakerLookalike,
     "A speaker tag is one word in capitals with a colon, first on a line (ANNA:, NPC_2:, A:). Screenplay "
     "habits such as 'Anna:' for a speaker who is ANNA elsewhere, or 'MARY JANE:', are not tags: their "
     "words are spoken and the line stays on the previous speaker's track.",
     "ANNA: Hi.\nAnna: Hello.", "Write the tag in capitals as one word (the fix does: ANNA:, MARY_JANE:)."},
    {DiagKind::StageDirection,
     "A parenthesis of words first on a line or right after a speaker tag, '(sighs)', is a stage "
     "direction in a screenplay, but a Mien script speaks every word of its dialogue, so the direction "
     "is spoken and timed as words.",
     "BEN: (sighs) Fine.",
     "Write the expression as an emblem ('mien dict search sighs' finds one, e.g. [relief]) or put the "
     "direction in a comment (# sighs)."},
    {DiagKind::PauseIgnored,
     "A silent beat ([pause 2s]) lengthens the silence before the next word. Words timed by a timing "
     "file come from a recording, which a beat cannot lengthen, so the beat is ignored.",
     "@timing \"line1.TextGrid\"\nWell [pause 2s] no.", "Remove the beat, or leave the silence in the recording."},
    {DiagKind::PhonesByLetters,
     "A timing file that times words only (a TextGrid without a phones tier, Gentle, a JSON word "
     "list) gets its phones from espeak-ng, which says the script and whose phonemes are fitted into "
     "the file's words. Saying it costs about 0.35 ms a word, so by default espeak-ng does this for at "
     "most 4,000 words (about 25 minutes of speech, 1.4 s); --speech espeak raises that to the 10,000 "
     "words espeak-ng says in one take. Past the limit the letter rules place the phones.",
     "@timing \"interview.TextGrid\"\n(a script of 5,000 words)",
     "Nothing, if the letter rules' phones are good enough; otherwise give a file with phones (a "
     "TextGrid phones tier), pass --speech espeak, or split the script."},
    {DiagKind::GretaAuOutsideFacs,
     "Greta's face libraries use AU numbers that FACS does not define as face actions: 3 (a number FACS "
     "skips), 40 and 50 (FACS gross-behaviour codes), 47-49, and the eye-position codes 65-68, which are "
     "beyond the 64 AUs Greta animates. mien import-greta writes such entries as they are and names each "
     "number once, with what it is in Greta; mien dict check then reports them on the module (E0202).",
     "mien import-greta facelibrary.xml -o greta.mien",
     "Edit the imported entries: replace the AU with the FACS action meant, or delete the entry."},
    {DiagKind::PathNotAllowed,
     "A script's @import and @timing may name files only inside its project (the folder of its mien.project, "
     "else its own folder), the stdlib and the -I folders, with `..` and symbolic links resolved first. "
     "Scripts travel: a shared scene, or a file a language server opens, must not make Mien read "
     "/etc/shadow or /proc/self/environ, nor echo a line of them in a diagnostic. Paths given on the "
     "command line are the user's own and are not confined.",
     "@import \"../../etc/passwd\"",
     "Move the file into the project, add its folder with -I, or allow the folder with --allow-path DIR."},
    {DiagKind::ExportChannelDropped,
     "Each export format carries a fixed set of channels: OpenFace its 17 intensity AUs, AU28 and the "
     "head and gaze angles; ARKit the AUs of stdlib/arkit_mapping.csv; Live Link those plus the head "
     "and eye angles; glTF the AUs the face model has. A channel outside that set would vanish from the "
     "file without a trace, so every export names the channels it leaves out.",
     "mien export talk.json --format arkit -o w.csv   # a track with [turn_left] (AU51)",
     "Choose a format that carries the channel, add a mapping row (--mapping), or pass --strict to make "
     "a dropped channel an error."},
    {DiagKind::RigUnreadable,
     "`mien export --rig FILE` reads the user's glTF 2.0 (.gltf) or GLB (.glb) file with tinygltf and "
     "writes it back with one more animation. A file tinygltf cannot parse, or whose indices point "
     "nowhere (a node's mesh, a child, a morph target accessor, a buffer view past its buffer), would "
     "give an animation of the wrong objects or none, so it is refused with the reader's reason.",
     "mien export talk.json --format glb --rig avatar.glb -o animated.glb   # avatar.glb truncated",
     "Check the file with the Khronos glTF validator and export it again from the modelling tool."},
    {DiagKind::RigTooLarge,
     "Every count of the --rig file is bounded (docs/limits.md, 'glTF rigs'): its bytes before it is "
     "parsed, then its nodes, meshes, morph targets and accessors before any of them is used, and the "
     "new animation's keyframes x targets before any is made, so a hostile or runaway file costs "
     "bounded time and memory.",
     "mien export talk.json --format glb --rig city.glb -o animated.glb   # a 600 MB scene",
     "Export only the avatar (the face and head meshes and their skeleton) from the modelling tool."},
    {DiagKind::RigNothingToAnimate,
     "The --rig export animates the file's own morph targets that carry ARKit blendshape names "
     "(jawOpen, mouthSmileLeft, ...; any case, with a prefix such as 'ARKit_' or 'blendShape1.') "
     "through stdlib/arkit_mapping.csv, and the head joint for the head AUs 51-56. When no channel of "
     "the track reaches either, the animation would be empty.",
     "mien export talk.json --format glb --rig robot.glb -o animated.glb   # targets named Key 1, Key 2",
     "Rename the morph targets to ARKit names in the modelling tool (or in mesh.extras.targetNames), "
     "or add mapping rows to your own --mapping file."},
    {DiagKind::RigHeadNotFound,
     "--rig-head NODE names the joint the head AUs 51-56 turn; it must be a node of the file, matched "
     "by its exact name, and one that an animation can rotate (a node given by a matrix with shear "
     "cannot be written as translation, rotation and scale).",
     "mien export talk.json --format glb --rig avatar.glb --rig-head Skull -o animated.glb",
     "Give the node's exact name (the warning W0720 lists the head AUs that found no joint), or leave "
     "--rig-head out to use the node named head or neck."},
    {DiagKind::RigUnsupported,
     "The --rig export keeps everything in the file but adds an animation. The glTF library it writes "
     "with (tinygltf 2.7) does not keep extensions on accessors, buffer views, buffers, samplers, "
     "skins or animation samplers (EXT_meshopt_compression is one), and images are carried as the "
     "bytes they are, which needs a data URI of a type it knows. Rather than write a file that lost "
     "them, the export refuses it and names the object.",
     "mien export talk.json --format glb --rig avatar_meshopt.glb -o animated.glb",
     "Decompress the file first (gltf-transform copy in.glb out.glb, or export it again without "
     "meshopt compression), then export onto it."},
    {DiagKind::RigChannelsUnmatched,
     "A channel reaches the rig when a mapping row takes its AU to an ARKit shape the file has as a "
     "morph target, or when it is a head AU (51-56) and the file has a head joint. The others would "
     "vanish from the animation without a trace, so the export names them with the shapes they "
     "lacked. AU57/58 (head forward and back) are translations, which a rotation cannot show.",
     "mien export talk.json --format glb --rig avatar.glb -o animated.glb   # avatar lacks mouthSmileLeft",
     "Add the missing morph targets to the avatar, or pass --strict to make a missing channel an error."},
    {DiagKind::RigTargetsUnmatched,
     "Avatars often carry morph targets beyond ARKit's 52 (visemes, corrective shapes, clothing). "
     "The export leaves them at their rest weight; it names them so that a target whose name only "
     "looks different (a typo, an unknown prefix) can be renamed and animated.",
     "mien export talk.json --format glb --rig avatar.glb -o animated.glb   # targets viseme_aa, Blink",
     "Rename the target to its ARKit name if it is one, or pass --strict to make it an error."},
    {DiagKind::RigHeadAmbiguous,
     "Without --rig-head, the head AUs turn the node named head (or, failing that, neck), ignoring "
     "case and any prefix ending in ':', '_', '.', '|', '-' or a space (mixamorig:Head, J_Bip_C_Head). "
     "When several nodes fit, the first in the file's node order is used, which may be the wrong one.",
     "mien export talk.json --format glb --rig two_avatars.glb -o animated.glb",
     "Name the joint with --rig-head NODE."},
    {DiagKind::OutputClobbersInput,
     "Every output is written to a temporary file and renamed over its target, so an output that is "
     "also an input of the same run (mien compile s.mien -o s.mien, a --wav or --depfile equal to -o) "
     "would silently replace the file the run read or the other output. Mien compares the files "
     "themselves (through symbolic and hard links) before writing anything and refuses the run.",
     "mien compile scene.mien -o scene.mien",
     "Give each output its own file name, different from every file the run reads."},
    {DiagKind::OutputTooLarge,
     "A small input can ask for a huge output (a high frame rate over a long duration, millions of "
     "frames of a dense mesh). Every output has a documented limit (docs/limits.md) that is checked "
     "before any work is done, so the run stops at once instead of filling the disk or the memory.",
     "@fps 1000\n@set timing.turn-pause 600s\nA: Hello [smile].\nB: Hi [smile].",
     "Lower the frame rate or the duration, render a part of the timeline, or use a coarser mesh."},
    {DiagKind::PreviewThreeMissing,
     "The preview page is one offline file: three.js (npm three, the version pinned by "
     "tools/preview/package-lock.json) is inlined into it, so `mien preview` must find its build files "
     "three.core.js and three.module.js. It looks at --three DIR, then $MIEN_THREE_DIR, then the "
     "copy the build installed (share/mien/three beside the binary, or the build tree's npm ci).",
     "mien preview hello.mien -o page.html --three /no/such/folder",
     "Build the target mien_preview_three (npm ci of tools/preview), install mien, or name the "
     "package folder (node_modules/three) with --three or MIEN_THREE_DIR."},
    {DiagKind::PreviewPartInvalid,
     "Each file of the page is inlined into a <script> or <style> element, whose content ends at "
     "the first </script or </style and is parsed differently after <!--. A file containing one of "
     "them cannot be inlined without breaking the page (docs/preview-bundle.md, Assembling the page).",
     "mien preview hello.mien -o page.html --three DIR  # DIR/build/three.core.js contains </script>",
     "Use the unmodified three.js of the pinned version."},
    {DiagKind::PreviewBrowserMissing,
     "Stills and contact sheets are drawn by the preview page itself in headless Chromium (Debian "
     "package chromium) driven by Node and playwright-core (tools/preview/render_still.mjs), so that "
     "the stills and the page in a browser are one renderer. Without them there is no picture to make.",
     "mien preview hello.mien --still 0.5 -o still.png --chromium /no/such/chromium",
     "apt-get install chromium nodejs, build mien_preview_three (which installs playwright-core), or "
     "name them with --chromium and --node."},
    {DiagKind::PreviewRenderFailed,
     "The headless browser ran but gave no image: the page logged an error, requested a URL, "
     "rejected its bundle, or never signalled that it was ready (render_still.mjs says which).",
     "mien preview hello.mien --still 0.5 -o still.png",
     "Read the browser's message below the error; a stall under heavy load is retried, so a "
     "persistent one points at Chromium or the machine."},
    {DiagKind::PreviewBadTime,
     "A still is the face at one time of the timeline: the time must be a number of seconds in "
     "[0, duration], and a list of times is separated by commas.",
     "mien preview hello.mien --still 99 -o still.png",
     "Give a time within the timeline (mien compile prints its duration)."},
    {DiagKind::PreviewServeFailed,
     "`mien preview --serve` listens on 127.0.0.1 only, on --port. Another program may hold the port.",
     "mien preview hello.mien --serve --port 8080", "Choose another --port, or stop the program that holds it."},
    {DiagKind::UnitNotFitted,
     "mien fit checks every fitted unit before it writes the model: every parameter finite, B positive "
     "definite, the centre and peak within their bounds (docs/runtime.md, Fitting). A unit whose "
     "measurements cannot give such parameters (coordinates or movements so large that their squares "
     "overflow, or fewer than one moving point) is left out by name, and the other units are still "
     "written, so validate and render can use them.",
     "mien fit --neutral face.obj --target 1=brow.obj:L --target 12=huge.csv -o model.json",
     "Check the named target's units and values (a marker file in metres read as millimetres, a "
     "corrupted shape); rescale the measurements or remove the target."},
    {DiagKind::FitAtBound,
     "A fitted Gaussian may not leave the measured points: its centre m is kept inside their bounding "
     "box grown by a quarter of its diagonal, its peak eta at most three times the largest measured "
     "movement, and its standard deviation along any direction between 1e-4 and 10 bounding-box "
     "diagonals. A fit that reaches a bound (or comes within 2% of it) is held there and named, "
     "because the unit's shape then differs from the measurement more than its error suggests (a "
     "movement that is not localised, such as every point moving the same way, or one measured on "
     "too few points).",
     "mien fit --target 1=uniform_markers.csv:L -o model.json   # every marker moves 2 mm up",
     "Measure more points around the movement (--points), choose the form that fits the movement "
     "(--form rotation for a jaw), or accept the bounded unit after looking at it with mien validate."},
};

}  // namespace

std::string ExplainText(DiagKind kind) {
  const DiagKindInfo& info = InfoOf(kind);
  std::string text = fmt::format("{} ({}): {}\nDefault severity: {}.\n", info.code, info.slug, info.summary,
                                 SeverityName(info.default_severity));
  for (const Explanation& e : kExplanations) {
    if (e.kind != kind) continue;
    text += fmt::format("\nWhy:\n  {}\n\nExample:\n  {}\n\nWhat to do:\n  {}\n", e.rationale, e.example, e.remedy);
    break;
  }
  // Input errors cannot be relaxed (@rule refuses, and so does '# mien: ignore'): saying how to
  // turn them off would send the writer to a line the compiler rejects.
  if (IsRelaxable(info)) {
    text += fmt::format(
        "\nConfigure it in a script header or project file with '@rule {} off|note|warning|error'; silence it on "
        "one line with '# mien: ignore {}'.\n",
        info.slug, info.slug);
  } else {
    text +=
        "\nIt is an input error: '@rule' cannot relax it and '# mien: ignore' cannot silence it, because the "
        "output would silently lack what the input asks for. Fix the input.\n";
  }
  return text;
}

std::string DiagnosticsMarkdownTable() {
  std::string out = "| code | name | severity | summary |\n|---|---|---|---|\n";
  for (const DiagKindInfo& info : AllDiagKinds())
    out += fmt::format("| {} | `{}` | {} | {} |\n", info.code, info.slug, SeverityName(info.default_severity),
                       info.summary);
  return out;
}

}  // namespace mien
