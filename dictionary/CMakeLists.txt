# mien_dictionary: the nonverbal dictionary, its module loader, JSON form and checker.
add_library(mien_dictionary STATIC dictionary.cpp definitions.cpp loader.cpp json_io.cpp check.cpp)
target_include_directories(mien_dictionary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_dictionary PUBLIC mien_syntax mien_diagnostics mien_timeline PRIVATE mien_json_sax fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(mien_dictionary PRIVATE MIEN_SOURCE_STDLIB_DIR="${MIEN_SOURCE_STDLIB_DIR}")
target_compile_options(mien_dictionary PRIVATE ${MIEN_WARNINGS})
