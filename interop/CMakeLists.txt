# mien_interop: timelines to and from other tools: OpenFace CSV, BML 1.0, ARKit weights and
# Live Link Face CSV, timeline diff, capture import (docs/interop.md).
mien_library(mien_interop
  SOURCES src/csv_table.cpp src/arkit_mapping.cpp src/openface.cpp src/bml.cpp src/livelink.cpp
          src/diff.cpp src/import.cpp src/formats.cpp src/smartbody.cpp
  PUBLIC mien_timeline mien_base)
