# mien_add_scripts(): compile (or lint) Mien scripts at build time, one custom command per script.
#
#   mien_add_scripts(<target>
#     SCRIPTS a.mien [b.mien ...]
#     [OUTPUT_DIR dir]            # default ${CMAKE_CURRENT_BINARY_DIR}
#     [FORMAT json|csv]           # default json; compile mode only
#     [INCLUDE_DIRS dir ...]      # -I folders for @import
#     [STDLIB dir]                # --stdlib (default: the one the mien executable finds)
#     [PROJECT file]              # --project (default: mien finds the nearest mien.project)
#     [TIMING_DIR dir ...]        # per-script word-timing files, matched by name (see below)
#     [OPTIONS arg ...]           # more arguments for `mien compile` / `mien lint`
#     [OUT_VAR var]               # receives the list of outputs (timelines or lint stamps)
#     [LINT])                     # lint instead of compile: a stamp file per script
#
# A script's output mirrors its path relative to ${CMAKE_CURRENT_SOURCE_DIR} (or to
# ${CMAKE_CURRENT_BINARY_DIR} for generated scripts; else only its file name is kept):
# dialogue/intro.mien -> <OUTPUT_DIR>/dialogue/intro.json (.csv; .lint for LINT).
# With TIMING_DIR, the first existing <dir>/<relative dir>/<stem><ext> for ext in .TextGrid,
# .words.json, .json, .vtt, .srt is passed as --timing; the match is made when CMake configures.
#
# Compile commands pass --depfile, so the build reruns a script when the script, its project file,
# a dictionary module it imports (local or stdlib) or its timing file changes, and no other.
# If <target> exists, the outputs are added to its sources; otherwise <target> is created as a
# custom target built by default (ALL).

include_guard(GLOBAL)

# CMP0116 OLD: Ninja reads mien's depfiles as they are. Their prerequisites are absolute and
# their target is the output as Ninja names it (relative to the build root, see below), so there
# is nothing to convert; NEW would append `cmake -E cmake_transform_depfile` to every command, a
# CMake process per script that doubled a cold lint of 1,000 scripts (docs/performance.md).
# Set here because a function records the policies in effect where it is defined.
if(POLICY CMP0116)
  cmake_policy(SET CMP0116 OLD)
endif()


function(mien_add_scripts target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "LINT" "OUTPUT_DIR;FORMAT;STDLIB;PROJECT;OUT_VAR"
                        "SCRIPTS;INCLUDE_DIRS;TIMING_DIR;OPTIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mien_add_scripts(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(arg_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "mien_add_scripts(${target}): no value given for ${arg_KEYWORDS_MISSING_VALUES}")
  endif()
  if(NOT arg_SCRIPTS)
    message(FATAL_ERROR "mien_add_scripts(${target}): SCRIPTS lists no script")
  endif()
  if(NOT TARGET Mien::mien)
    message(FATAL_ERROR "mien_add_scripts(${target}): the target Mien::mien is missing; call find_package(Mien) first")
  endif()

  if(arg_LINT)
    if(arg_FORMAT)
      message(FATAL_ERROR "mien_add_scripts(${target}): FORMAT has no meaning with LINT")
    endif()
    set(ext ".lint")
  else()
    if(NOT arg_FORMAT)
      set(arg_FORMAT json)
    endif()
    if(NOT arg_FORMAT MATCHES "^(json|csv)$")
      message(FATAL_ERROR "mien_add_scripts(${target}): FORMAT must be json or csv, not '${arg_FORMAT}'")
    endif()
    set(ext ".${arg_FORMAT}")
  endif()

  if(NOT arg_OUTPUT_DIR)
    set(arg_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
  get_filename_component(out_root "${arg_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")

  # Arguments every script shares, with paths made absolute so they do not depend on the
  # command's working folder.
  set(common_args "")
  set(common_deps "$<TARGET_FILE:Mien::mien>")
  if(arg_STDLIB)
    get_filename_component(stdlib "${arg_STDLIB}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND common_args --stdlib "${stdlib}")
  endif()
  foreach(dir IN LISTS arg_INCLUDE_DIRS)
    get_filename_component(dir "${dir}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND common_args -I "${dir}")
  endforeach()
  if(arg_PROJECT)
    get_filename_component(project_file "${arg_PROJECT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND common_args --project "${project_file}")
    list(APPEND common_deps "${project_file}")
  endif()
  set(timing_dirs "")
  foreach(dir IN LISTS arg_TIMING_DIR)
    get_filename_component(dir "${dir}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND timing_dirs "${dir}")
  endforeach()

  # DEPFILE support: Ninja and Makefiles since 3.20, Xcode and Visual Studio since 3.21.
  set(use_depfile FALSE)
  if(CMAKE_GENERATOR MATCHES "Ninja|Makefiles" OR
     (CMAKE_GENERATOR MATCHES "Xcode|Visual Studio" AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.21))
    set(use_depfile TRUE)
  else()
    message(WARNING "mien_add_scripts(${target}): the ${CMAKE_GENERATOR} generator takes no depfile; "
                    "scripts rebuild when they change, not when a module or timing file they read does")
  endif()

  get_property(taken GLOBAL PROPERTY MIEN_SCRIPTS_OUTPUTS)
  set(outputs "")
  foreach(script IN LISTS arg_SCRIPTS)
    get_filename_component(script_abs "${script}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${script_abs}")
    if(rel MATCHES "^\\.\\./")
      file(RELATIVE_PATH rel "${CMAKE_CURRENT_BINARY_DIR}" "${script_abs}")
      if(rel MATCHES "^\\.\\./")
        get_filename_component(rel "${script_abs}" NAME)
      endif()
    endif()
    get_filename_component(rel_dir "${rel}" DIRECTORY)
    get_filename_component(stem "${rel}" NAME_WLE)
    if(rel_dir)
      set(rel_stem "${rel_dir}/${stem}")
    else()
      set(rel_stem "${stem}")
    endif()
    set(out "${out_root}/${rel_stem}${ext}")
    if(out IN_LIST taken)
      message(FATAL_ERROR "mien_add_scripts(${target}): ${script} would write ${out}, which another script already writes")
    endif()
    list(APPEND taken "${out}")

    set(args ${common_args})
    set(deps "${script_abs}" ${common_deps})
    set(timing_file "")
    foreach(dir IN LISTS timing_dirs)
      foreach(timing_ext .TextGrid .words.json .json .vtt .srt)
        if(NOT timing_file AND EXISTS "${dir}/${rel_stem}${timing_ext}")
          set(timing_file "${dir}/${rel_stem}${timing_ext}")
        endif()
      endforeach()
    endforeach()
    if(timing_file)
      list(APPEND args --timing "${timing_file}")
      list(APPEND deps "${timing_file}")
    endif()

    # The build prints this line; it names the output, since one script may have several.
    file(RELATIVE_PATH out_shown "${CMAKE_BINARY_DIR}" "${out}")
    # Ninja checks that a depfile names the edge's first output, which it spells relative to the
    # build root: with Ninja, mien runs there and is given the output in that spelling.
    set(out_arg "${out}")
    set(workdir_args "")
    if(use_depfile AND CMAKE_GENERATOR MATCHES "Ninja")
      set(out_arg "${out_shown}")
      set(workdir_args WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
    endif()
    get_filename_component(out_dir "${out}" DIRECTORY)
    file(MAKE_DIRECTORY "${out_dir}")
    if(arg_LINT)
      # `mien lint --stamp` writes the stamp on a clean run, and its depfile lists the modules
      # and timing files read, so a lint reruns exactly when a compile of the script would.
      set(depfile_args "")
      set(stamp_args --stamp "${out_arg}")
      if(use_depfile)
        set(depfile_args DEPFILE "${out}.d")
        list(APPEND stamp_args --depfile "${out_arg}.d")
      endif()
      add_custom_command(
        OUTPUT "${out}"
        COMMAND Mien::mien lint "${script_abs}" ${args} ${arg_OPTIONS} ${stamp_args}
        DEPENDS ${deps}
        ${depfile_args}
        ${workdir_args}
        COMMENT "Linting Mien script ${rel} (${out_shown})"
        VERBATIM)
    else()
      set(depfile_args "")
      if(use_depfile)
        set(depfile_args DEPFILE "${out}.d")
        list(APPEND args --depfile "${out_arg}.d")
      endif()
      add_custom_command(
        OUTPUT "${out}"
        COMMAND Mien::mien compile "${script_abs}" -o "${out_arg}" --format ${arg_FORMAT} ${args} ${arg_OPTIONS}
        DEPENDS ${deps}
        ${depfile_args}
        ${workdir_args}
        COMMENT "Compiling Mien script ${rel} to ${out_shown}"
        VERBATIM)
    endif()
    list(APPEND outputs "${out}")
  endforeach()
  set_property(GLOBAL PROPERTY MIEN_SCRIPTS_OUTPUTS "${taken}")

  if(TARGET ${target})
    target_sources(${target} PRIVATE ${outputs})
  else()
    add_custom_target(${target} ALL DEPENDS ${outputs})
  endif()
  if(arg_OUT_VAR)
    set(${arg_OUT_VAR} "${outputs}" PARENT_SCOPE)
  endif()
endfunction()
