# mien_preview: the preview bundle (docs/preview-bundle.md) of a timeline on a face, computed
# through the runtime's binding (animate.h) so that the page shows what `mien render` renders,
# and the assembly of the self-contained page from preview/ and three.js.
mien_library(mien_preview
  SOURCES src/bundle.cpp src/inspect.cpp src/page.cpp src/page_embed.cpp
  PUBLIC mien_runtime mien_timeline mien_base)
# The page's own files (preview/) are assembled into the library like the default head, so that
# `mien` needs no data file for them wherever it is installed.
get_filename_component(_mien_preview_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../preview" ABSOLUTE)
mien_embed_files(SOURCE src/page_embed.cpp FILES
  MIEN_PREVIEW_TEMPLATE ${_mien_preview_dir}/template.html
  MIEN_PREVIEW_VIEWER ${_mien_preview_dir}/viewer.js
  MIEN_PREVIEW_STYLE ${_mien_preview_dir}/style.css)
