# Generates the ANTLR4 lexer and parser into the build tree at build time.
# Debian's antlr4_generate() helper runs `java -jar` on a jar that does not start that way, so we
# call /usr/bin/antlr4 ourselves; -Werror turns grammar warnings into build failures.
find_program(MIEN_ANTLR4 antlr4 PATHS /usr/bin REQUIRED)
find_package(antlr4-runtime REQUIRED)

set(MIEN_GRAMMAR_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(MIEN_GRAMMAR_SOURCES
  ${MIEN_GRAMMAR_OUT}/MienLexer.cpp ${MIEN_GRAMMAR_OUT}/MienParser.cpp)
set(MIEN_GRAMMAR_HEADERS
  ${MIEN_GRAMMAR_OUT}/MienLexer.h ${MIEN_GRAMMAR_OUT}/MienParser.h)
add_custom_command(
  OUTPUT ${MIEN_GRAMMAR_SOURCES} ${MIEN_GRAMMAR_HEADERS}
  COMMAND ${MIEN_ANTLR4} -Werror -Dlanguage=Cpp -no-listener -no-visitor -package mien::grammar
          -o ${MIEN_GRAMMAR_OUT} -Xexact-output-dir
          ${CMAKE_CURRENT_SOURCE_DIR}/MienLexer.g4 ${CMAKE_CURRENT_SOURCE_DIR}/MienParser.g4
  # The ATNs are deserialised on first construction, not in static initialisers that every
  # process would pay for (antlr_lazy_init.cmake; it fails the build if the template changes).
  COMMAND ${CMAKE_COMMAND} -DFILE=${MIEN_GRAMMAR_OUT}/MienLexer.cpp -DCLASS=MienLexer
          -P ${CMAKE_CURRENT_SOURCE_DIR}/antlr_lazy_init.cmake
  COMMAND ${CMAKE_COMMAND} -DFILE=${MIEN_GRAMMAR_OUT}/MienParser.cpp -DCLASS=MienParser
          -P ${CMAKE_CURRENT_SOURCE_DIR}/antlr_lazy_init.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/MienLexer.g4 ${CMAKE_CURRENT_SOURCE_DIR}/MienParser.g4
          ${CMAKE_CURRENT_SOURCE_DIR}/antlr_lazy_init.cmake
  COMMENT "Generating the Mien lexer and parser with ANTLR4 (ATNs deserialised on first use)"
  VERBATIM)

add_library(mien_grammar STATIC ${MIEN_GRAMMAR_SOURCES})
target_include_directories(mien_grammar SYSTEM PUBLIC ${MIEN_GRAMMAR_OUT} ${ANTLR4_INCLUDE_DIR})
# Static by default: a `mien` process then skips relocating the runtime's symbols at start (about
# 3 ms of the 30 ms a one-script `mien lint` costs; docs/performance.md). The sanitizer build links
# it shared, so LeakSanitizer can tell the runtime's own leak apart (tests/limits/antlr_oom.supp).
option(MIEN_ANTLR_STATIC "Link the ANTLR4 C++ runtime statically" ON)
if(MIEN_ANTLR_STATIC)
  target_link_libraries(mien_grammar PUBLIC antlr4_static)
else()
  target_link_libraries(mien_grammar PUBLIC antlr4_shared)
endif()
# Generated code: silence its warnings; it must stay C++17 (C++20 breaks on its u8 literals).
target_compile_options(mien_grammar PRIVATE -w)
set_target_properties(mien_grammar PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
add_subdirectory(syntax)
add_subdirectory(format)  # mien_format: the formatter (uses mien_syntax)
