# mien_runtime: AU model forms, fitting (Nelder-Mead, Levenberg-Marquardt), validation,
# deformation, the default face and mesh / point-cache IO. Depends on the timeline and base only,
# never on the compiler.
# zlib inflates the built-in head (stored packed, runtime/head/README.md) and reads .obj.gz targets.
find_package(ZLIB REQUIRED)
mien_library(mien_runtime
  SOURCES
    src/align.cpp src/animate.cpp src/au_targets.cpp src/deform.cpp src/fit.cpp
    src/fit_refine.cpp src/forms.cpp src/markers.cpp src/mesh_io.cpp src/model_io.cpp
    src/inspect.cpp src/nelder_mead.cpp src/pc2.cpp src/validate.cpp
    src/default_face.cpp src/head.cpp src/head_embed.cpp src/head_model.cpp src/head_pack.cpp
  PUBLIC Eigen3::Eigen mien_timeline mien_base)
# The default head (runtime/head/, ICT-FaceKit, MIT) is assembled into the library.
mien_embed_files(SOURCE src/head_embed.cpp FILES
  MIEN_HEAD_ASSET ${CMAKE_CURRENT_SOURCE_DIR}/head/ict_head.mhead
  MIEN_HEAD_AU_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/head/au_shapes.csv)
target_link_libraries(mien_runtime PRIVATE ZLIB::ZLIB)
target_compile_definitions(mien_runtime PRIVATE MIEN_HAVE_ZLIB=1)
add_subdirectory(gltf)
add_subdirectory(preview)  # mien_preview: the preview bundle and page (docs/preview-bundle.md)
