// The preview page's own files (preview/template.html, viewer.js, style.css) compiled into the
// library (base/embed.h), as the default head is: `mien preview` then needs no data file for them
// wherever it is installed, and a page is always made from one build's files.
#include "mien/base/embed.h"
#include "mien/preview/page.h"

#if !defined(MIEN_PREVIEW_TEMPLATE) || !defined(MIEN_PREVIEW_VIEWER) || !defined(MIEN_PREVIEW_STYLE)
#error "MIEN_PREVIEW_TEMPLATE, MIEN_PREVIEW_VIEWER and MIEN_PREVIEW_STYLE must be the quoted paths of preview/'s files"
#endif

namespace mien::preview {

MIEN_EMBED_FILE(PageTemplate, MIEN_PREVIEW_TEMPLATE)
MIEN_EMBED_FILE(ViewerScript, MIEN_PREVIEW_VIEWER)
MIEN_EMBED_FILE(StyleSheet, MIEN_PREVIEW_STYLE)

}  // namespace mien::preview
