# Offline speech through espeak-ng (Debian libespeak-ng-dev). Built only when the library is
# found; MIEN_HAVE_ESPEAK tells the driver and the tools. Without it the text model is the default.
option(MIEN_WITH_ESPEAK "Use espeak-ng for speech timing when it is found" ON)
if(MIEN_WITH_ESPEAK)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(ESPEAK_NG QUIET IMPORTED_TARGET espeak-ng)
  endif()
  if(ESPEAK_NG_FOUND)
    set(MIEN_ESPEAK_TARGET PkgConfig::ESPEAK_NG)
  else()
    find_path(MIEN_ESPEAK_INCLUDE_DIR espeak-ng/speak_lib.h)
    find_library(MIEN_ESPEAK_LIBRARY espeak-ng)
    if(MIEN_ESPEAK_INCLUDE_DIR AND MIEN_ESPEAK_LIBRARY)
      add_library(mien_espeak_ng INTERFACE)
      target_include_directories(mien_espeak_ng INTERFACE ${MIEN_ESPEAK_INCLUDE_DIR})
      target_link_libraries(mien_espeak_ng INTERFACE ${MIEN_ESPEAK_LIBRARY})
      set(MIEN_ESPEAK_TARGET mien_espeak_ng)
    endif()
  endif()
endif()

if(NOT MIEN_ESPEAK_TARGET)
  message(STATUS "espeak-ng not found or MIEN_WITH_ESPEAK=OFF: speech timing by the text model only (install libespeak-ng-dev)")
  return()
endif()
message(STATUS "espeak-ng found: offline speech timing and WAV output")

# espeak-ng's headers only: the library itself is opened with dlopen on first use (see
# espeak_speech.cpp), by this soname unless $MIEN_ESPEAK_LIBRARY names another.
set(MIEN_ESPEAK_SONAME "libespeak-ng.so.1" CACHE STRING "The espeak-ng library mien opens at run time")
add_library(mien_speech STATIC speech_text.cpp espeak_speech.cpp wav.cpp)
target_include_directories(mien_speech PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(mien_speech PRIVATE $<TARGET_PROPERTY:${MIEN_ESPEAK_TARGET},INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(mien_speech PUBLIC mien_timing mien_diagnostics mien_timeline PRIVATE mien_io ${CMAKE_DL_LIBS} fmt::fmt)
target_compile_definitions(mien_speech PUBLIC MIEN_HAVE_ESPEAK=1 PRIVATE MIEN_ESPEAK_SONAME="${MIEN_ESPEAK_SONAME}")
target_compile_options(mien_speech PRIVATE ${MIEN_WARNINGS})

