add_library(mien_timing STATIC
  text_util.cpp
  syllables.cpp
  text_model.cpp
  textgrid.cpp
  json_timings.cpp
  subtitles.cpp
  timing_file.cpp
  align.cpp)
target_include_directories(mien_timing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_timing
  PUBLIC mien_diagnostics mien_timeline fmt::fmt
  PRIVATE mien_json_sax nlohmann_json::nlohmann_json)
target_compile_options(mien_timing PRIVATE ${MIEN_WARNINGS})
