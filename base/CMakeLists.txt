# mien_base: source text and diagnostics (the one registry of kinds, text/JSON/SARIF renderers,
# explanations), the JSON SAX reader every JSON input goes through, and file I/O (one bounded
# read, one atomic write). It depends on nothing else of Mien's.
mien_library(mien_base
  SOURCES src/source.cpp src/diagnostic.cpp src/render.cpp src/sarif.cpp src/explain.cpp
          src/json_sax.cpp src/file_io.cpp src/uri.cpp src/path_policy.cpp src/base64.cpp
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json)
