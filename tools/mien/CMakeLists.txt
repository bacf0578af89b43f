# The `mien` command: one small class per subcommand, all over the shared libraries.
add_executable(mien main.cpp cli_common.cpp compile_command.cpp lint_command.cpp dict_command.cpp explain_command.cpp
  export_command.cpp diff_command.cpp
  fmt_command.cpp lsp_command.cpp)
target_link_libraries(mien PRIVATE mien_lsp mien_format mien_compiler mien_interop mien_dictionary mien_timing mien_syntax mien_timeline mien_base
  CLI11::CLI11 fmt::fmt)
target_compile_options(mien PRIVATE ${MIEN_WARNINGS})
target_compile_definitions(mien PRIVATE MIEN_VERSION="${PROJECT_VERSION}")  # --version, SARIF's tool version
if(MIEN_BUILD_RUNTIME)
  target_sources(mien PRIVATE fit_command.cpp validate_command.cpp truth_options.cpp render_command.cpp
    preview_command.cpp preview_support.cpp preview_server.cpp)
  target_link_libraries(mien PRIVATE mien_runtime mien_gltf mien_preview)
  # Where `mien preview` finds three.js and playwright-core in a build tree that was not
  # installed (the npm ci of tools/preview/CMakeLists.txt), and render_still.mjs in the sources.
  target_compile_definitions(mien PRIVATE MIEN_PREVIEW_BUILD_NODE_DIR="${MIEN_PREVIEW_NODE_DIR}"
    MIEN_PREVIEW_SOURCE_TOOLS="${PROJECT_SOURCE_DIR}/tools/preview")
  target_compile_definitions(mien PRIVATE MIEN_WITH_RUNTIME=1)
  # The page needs three.js at run time: building mien (all that quickstart.sh builds) installs it.
  if(TARGET mien_preview_three)
    add_dependencies(mien mien_preview_three)
  endif()
endif()
if(MIEN_WITH_GRETA)
  target_sources(mien PRIVATE greta_command.cpp)
  target_link_libraries(mien PRIVATE mien_greta)
  target_compile_definitions(mien PRIVATE MIEN_WITH_GRETA=1)
endif()
# `cmake --install`: bin/mien, exported as Mien::mien (the package block is in the top-level CMakeLists.txt).
install(TARGETS mien EXPORT MienTargets RUNTIME DESTINATION bin)
