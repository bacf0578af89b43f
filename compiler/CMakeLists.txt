add_subdirectory(diagnostics)
add_subdirectory(timeline)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/timing/CMakeLists.txt)
  add_subdirectory(timing)
endif()

# Front end: the only code that sees ANTLR.
add_library(mien_syntax STATIC syntax/parse.cpp syntax/values.cpp)
target_include_directories(mien_syntax PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_syntax PUBLIC mien_diagnostics PRIVATE mien_grammar fmt::fmt)
target_compile_options(mien_syntax PRIVATE ${MIEN_WARNINGS})
