# mien_gltf: glTF 2.0 / GLB export of a face mesh with AU morph targets and the timeline's
# weights animation (docs/gltf.md), and the timeline as a new animation of a user's own glTF rig
# (docs/interop.md, "Animation onto your own rig"). Both go through tinygltf (Debian
# libtinygltf-dev, tools/deps.sh): reading and rewriting a user's glTF or GLB, with its skins,
# animations and extensions, needs a real glTF library, not a hand-written JSON writer.
find_path(MIEN_TINYGLTF_INCLUDE_DIR tiny_gltf.h PATH_SUFFIXES tinygltf)
if(NOT MIEN_TINYGLTF_INCLUDE_DIR)
  message(FATAL_ERROR "tiny_gltf.h not found: install Debian's libtinygltf-dev (tools/deps.sh), "
                      "or set MIEN_TINYGLTF_INCLUDE_DIR to the folder holding tinygltf 2.7's header")
endif()
mien_library(mien_gltf
  SOURCES src/gltf_export.cpp src/gltf_rig.cpp src/gltf_model.cpp src/tiny_gltf_impl.cpp
  PUBLIC mien_runtime mien_interop mien_timeline mien_base)
# The header-only library is compiled here, once (src/tiny_gltf_impl.cpp), with its JSON parser
# (nlohmann, already a dependency) and without stb_image: images are carried through unchanged,
# never decoded or re-encoded; external files are read only through our bounded callbacks.
target_include_directories(mien_gltf PRIVATE ${MIEN_TINYGLTF_INCLUDE_DIR})
target_link_libraries(mien_gltf PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(mien_gltf PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE
                                              TINYGLTF_NO_EXTERNAL_IMAGE TINYGLTF_NO_FS)
# Its anonymous-namespace helpers (a `json` alias among them) must not share a unity batch with
# our files, and its own warnings are not ours to fix.
set_source_files_properties(src/tiny_gltf_impl.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -w)
