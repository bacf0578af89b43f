add_subdirectory(json)  # mien_json_sax, for the JSON readers here and in dictionary/
add_subdirectory(io)  # mien_io, atomic file writes for speech/ and tools/mien
add_subdirectory(diagnostics)
add_subdirectory(timeline)
add_subdirectory(timing)
add_subdirectory(speech)  # mien_speech, only when espeak-ng is found

# Front end: the only code that sees ANTLR.
add_library(mien_syntax STATIC syntax/parse.cpp syntax/values.cpp)
target_include_directories(mien_syntax PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_syntax PUBLIC mien_diagnostics PRIVATE mien_grammar fmt::fmt)
target_compile_options(mien_syntax PRIVATE ${MIEN_WARNINGS})

# Semantic passes, the grammar of expressions, codegen and the pipeline that runs them.
add_library(mien_compiler STATIC
  sema/settings.cpp sema/resolve.cpp sema/structure.cpp sema/instances.cpp
  rules/rules.cpp rules/exclusive.cpp rules/opposing.cpp rules/placement.cpp rules/hold.cpp
  rules/saturation.cpp rules/follows.cpp
  codegen/codegen.cpp
  driver/compile.cpp)
target_include_directories(mien_compiler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_compiler PUBLIC mien_dictionary mien_syntax mien_timing mien_timeline mien_diagnostics
  PRIVATE fmt::fmt)
target_compile_options(mien_compiler PRIVATE ${MIEN_WARNINGS})
if(TARGET mien_speech)
  target_link_libraries(mien_compiler PUBLIC mien_speech)  # brings MIEN_HAVE_ESPEAK
endif()

foreach(part interop interop_greta)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
