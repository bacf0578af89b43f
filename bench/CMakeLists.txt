# Benchmarks: one executable per file. Run them from a Release / MIEN_ARCH=native build.
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE mien_runtime)
target_compile_definitions(runtime_bench PRIVATE
  MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}"
  MIEN_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
