# mien_runtime: AU model forms, fitting (Nelder-Mead, Levenberg-Marquardt), validation,
# deformation and mesh / point-cache IO. Depends on the timeline IR and diagnostics only.
find_package(ZLIB QUIET)

# The default face is written by another engineer in src/default_face*.cpp; the glob picks it up.
file(GLOB MIEN_DEFAULT_FACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/default_face*.cpp)

add_library(mien_runtime STATIC
  src/align.cpp
  src/atomic_file.cpp
  src/au_targets.cpp
  src/deform.cpp
  src/fit.cpp
  src/fit_refine.cpp
  src/forms.cpp
  src/markers.cpp
  src/mesh_io.cpp
  src/model_io.cpp
  src/nelder_mead.cpp
  src/pc2.cpp
  src/validate.cpp
  ${MIEN_DEFAULT_FACE_SOURCES}
)
target_include_directories(mien_runtime PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_runtime PUBLIC
  Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json mien_timeline mien_diagnostics PRIVATE mien_json_sax)
target_compile_options(mien_runtime PRIVATE ${MIEN_WARNINGS})
if(ZLIB_FOUND)
  # .obj.gz targets (the ICT shapes) are read directly when zlib is there.
  target_link_libraries(mien_runtime PRIVATE ZLIB::ZLIB)
  target_compile_definitions(mien_runtime PRIVATE MIEN_HAVE_ZLIB=1)
endif()
