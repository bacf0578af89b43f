# Interchange with other tools: OpenFace, BML 1.0, ARKit / Live Link Face (docs/interop.md).
add_library(mien_interop STATIC csv_table.cpp arkit_mapping.cpp openface.cpp bml.cpp livelink.cpp diff.cpp import.cpp)
target_include_directories(mien_interop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_interop PUBLIC mien_timeline mien_diagnostics fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(mien_interop PRIVATE ${MIEN_WARNINGS})
