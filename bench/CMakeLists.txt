# Benchmarks: one executable per file. Run them from a Release / MIEN_ARCH=native build.
find_package(benchmark REQUIRED)

# Fitting time per AU against scipy on the same points (fit_bench.cpp, runs scipy_fit.py).
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE mien_runtime benchmark::benchmark)
target_compile_definitions(fit_bench PRIVATE
  MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}"
  MIEN_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Compiler benchmarks (compile_bench.cpp): end-to-end compile vs the bare ANTLR parse.
add_executable(compile_bench compile_bench.cpp)
target_link_libraries(compile_bench PRIVATE mien_compiler benchmark::benchmark)
target_compile_definitions(compile_bench PRIVATE MIEN_BENCH_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib")

# Deformation throughput against the copy bandwidth measured in the same run (deform_bench.cpp).
add_executable(deform_bench deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE mien_runtime benchmark::benchmark)
target_compile_definitions(deform_bench PRIVATE MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}")

# Lint corpus (bench/lint_corpus/): 1,000 generated scripts, one `mien lint` process against
# mien_add_scripts(LINT) built by Ninja -j2; `cmake --build <build> --target lint_corpus_bench`.
add_custom_target(lint_corpus_bench
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint_corpus/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lint_corpus 2
  DEPENDS mien USES_TERMINAL VERBATIM)

# Language-server latency (lsp_bench.cpp): diagnostics after an edit of a 10 KB scene, in process
# and through `mien lsp` over pipes.
add_executable(lsp_bench lsp_bench.cpp)
target_link_libraries(lsp_bench PRIVATE mien_lsp benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(lsp_bench PRIVATE MIEN_BENCH_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib"
  MIEN_BENCH_BINARY="$<TARGET_FILE:mien>")
add_dependencies(lsp_bench mien)

# Size sweep (size_sweep_bench.cpp): every reader and pass at 64 KiB to 1 MiB of generated input,
# the growth exponent per reader; exits 1 when one is above 1.3 (super-linear).
add_executable(size_sweep_bench size_sweep_bench.cpp)
target_link_libraries(size_sweep_bench PRIVATE mien_lsp fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(size_sweep_bench PRIVATE MIEN_BENCH_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib"
  MIEN_BENCH_BINARY="$<TARGET_FILE:mien>")
add_dependencies(size_sweep_bench mien)
