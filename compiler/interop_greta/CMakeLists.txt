# mien_greta: Greta FaceLibrary XML -> Mien dictionary module text (docs/greta.md).
find_package(LibXml2 REQUIRED)
add_library(mien_greta STATIC greta_import.cpp)
target_include_directories(mien_greta PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_greta PUBLIC mien_dictionary mien_diagnostics PRIVATE LibXml2::LibXml2 fmt::fmt)
target_compile_options(mien_greta PRIVATE ${MIEN_WARNINGS})
