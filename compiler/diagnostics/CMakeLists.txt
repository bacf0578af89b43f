add_library(mien_diagnostics STATIC source.cpp diagnostic.cpp render.cpp sarif.cpp explain.cpp)
target_include_directories(mien_diagnostics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_diagnostics PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(mien_diagnostics PRIVATE ${MIEN_WARNINGS})
