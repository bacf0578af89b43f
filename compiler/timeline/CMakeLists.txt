add_library(mien_timeline STATIC timeline.cpp timeline_json.cpp)
target_include_directories(mien_timeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_timeline PUBLIC fmt::fmt PRIVATE mien_json_sax nlohmann_json::nlohmann_json)
target_compile_options(mien_timeline PRIVATE ${MIEN_WARNINGS})
