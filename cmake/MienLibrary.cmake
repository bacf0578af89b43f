# mien_library(NAME SOURCES... [PUBLIC deps...] [PRIVATE deps...])
# One static library of Mien: its public headers are in include/mien/<lib>/ beside its
# CMakeLists.txt, and that include/ folder is the only one it exports. A library therefore sees
# the headers of exactly the libraries it links; tools/ci/check_layers.py checks the table of
# allowed links (docs/architecture.md) on top of that.
function(mien_library name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;PUBLIC;PRIVATE")
  add_library(${name} STATIC ${ARG_SOURCES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_options(${name} PRIVATE ${MIEN_WARNINGS})
endfunction()

# mien_embed_files(SOURCE <file.cpp> FILES <DEFINE> <path> [<DEFINE> <path>...])
# <file.cpp> embeds each file with MIEN_EMBED_FILE (base/embed.h) by the quoted path it gets as
# <DEFINE>, and is compiled again when one of them changes. Their SHA-256 is a definition too:
# ccache keys on the preprocessed text, which names the files but does not hold their bytes, and
# would hand back the object of the old bytes; CMAKE_CONFIGURE_DEPENDS recomputes it on a change.
function(mien_embed_files)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "SOURCE" "FILES")
  set(definitions)
  set(files)
  set(hashes)
  while(ARG_FILES)
    list(POP_FRONT ARG_FILES define path)
    file(SHA256 "${path}" hash)
    list(APPEND definitions "${define}=\"${path}\"")
    list(APPEND files "${path}")
    string(APPEND hashes "${hash}")
  endwhile()
  string(SHA256 stamp "${hashes}")
  string(SUBSTRING "${stamp}" 0 16 stamp)
  list(APPEND definitions "MIEN_EMBED_STAMP=${stamp}")
  set_source_files_properties(${ARG_SOURCE} PROPERTIES COMPILE_DEFINITIONS "${definitions}" OBJECT_DEPENDS "${files}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${files})
endfunction()
