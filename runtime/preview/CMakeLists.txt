# mien_preview: the preview bundle (docs/preview-bundle.md) of a timeline on a face, computed
# through the runtime's binding (animate.h) so that the page shows what `mien render` renders,
# and the assembly of the self-contained page from preview/ and three.js.
mien_library(mien_preview
  SOURCES src/bundle.cpp src/inspect.cpp src/page.cpp src/page_embed.cpp
  PUBLIC mien_runtime mien_timeline mien_base)
# The page's own files (preview/) are assembled into the library with .incbin, like the default
# head, so that `mien` needs no data file for them wherever it is installed; OBJECT_DEPENDS
# rebuilds page_embed.cpp when one changes.
get_filename_component(_mien_preview_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../preview" ABSOLUTE)
set(_mien_preview_files
  ${_mien_preview_dir}/template.html ${_mien_preview_dir}/viewer.js ${_mien_preview_dir}/style.css)
set_source_files_properties(src/page_embed.cpp PROPERTIES
  COMPILE_DEFINITIONS "MIEN_PREVIEW_TEMPLATE=\"${_mien_preview_dir}/template.html\";MIEN_PREVIEW_VIEWER=\"${_mien_preview_dir}/viewer.js\";MIEN_PREVIEW_STYLE=\"${_mien_preview_dir}/style.css\""
  OBJECT_DEPENDS "${_mien_preview_files}")
