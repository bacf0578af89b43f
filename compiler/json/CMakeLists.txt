# mien_json_sax: the one SAX builder of nlohmann::json documents the JSON readers share.
add_library(mien_json_sax STATIC sax_dom.cpp)
target_include_directories(mien_json_sax PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_json_sax PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
target_compile_options(mien_json_sax PRIVATE ${MIEN_WARNINGS})
