# The preview page's npm packages (tools/preview/package.json, pinned by package-lock.json):
# three (inlined into every page by `mien preview`) and playwright-core (render_still.mjs drives
# the system Chromium with it for stills). The target mien_preview_three runs `npm ci` into the
# build tree, never the source tree; `cmake --install` puts three's two build files with its MIT
# licence under share/mien/three and the still renderer with playwright-core under
# share/mien/preview, where an installed `mien` looks for them (docs/preview-bundle.md).
set(MIEN_PREVIEW_NODE_DIR "${CMAKE_BINARY_DIR}/preview-node" CACHE PATH
    "folder into which the build npm-cis three and playwright-core (tools/preview/package-lock.json)")
find_program(MIEN_PREVIEW_NPM npm)
set(_src ${CMAKE_CURRENT_SOURCE_DIR})
set(_dir ${MIEN_PREVIEW_NODE_DIR})
if(MIEN_PREVIEW_NPM)
  # Without the registry or a filled npm cache the install fails; the build goes on (only the
  # preview needs three), says so, and tries again next time (the stamp is not written).
  add_custom_command(OUTPUT ${_dir}/mien-npm-ci.stamp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_dir}
    COMMAND ${CMAKE_COMMAND} -E copy ${_src}/package.json ${_src}/package-lock.json ${_dir}/
    COMMAND sh -c "cd '${_dir}' && if '${MIEN_PREVIEW_NPM}' ci --no-audit --no-fund --ignore-scripts >npm-ci.log 2>&1; then touch mien-npm-ci.stamp; else echo 'warning: npm ci of tools/preview failed (see ${_dir}/npm-ci.log): mien preview will not find three.js here'; fi"
    DEPENDS ${_src}/package.json ${_src}/package-lock.json
    COMMENT "npm ci of tools/preview (three, playwright-core) into ${_dir}"
    VERBATIM)
  add_custom_target(mien_preview_three ALL DEPENDS ${_dir}/mien-npm-ci.stamp)
  install(FILES ${_dir}/node_modules/three/build/three.core.js ${_dir}/node_modules/three/build/three.module.js
          DESTINATION share/mien/three/build OPTIONAL)
  install(FILES ${_dir}/node_modules/three/LICENSE ${_dir}/node_modules/three/package.json
          DESTINATION share/mien/three OPTIONAL)
  install(FILES ${_src}/render_still.mjs ${_src}/render_video.mjs ${_src}/package.json DESTINATION share/mien/preview)
  install(DIRECTORY ${_dir}/node_modules/playwright-core DESTINATION share/mien/preview/node_modules OPTIONAL)
else()
  message(STATUS "npm not found: mien preview needs three.js from --three or MIEN_THREE_DIR")
endif()
