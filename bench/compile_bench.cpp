// Compiler benchmarks (issue #5): a cold end-to-end compile of a typical 10 KB scene, throughput
// on a 1 MB script, and the bare ANTLR parse of the same text, so the ratio "passes and codegen /
// parse" is measured in one run. Run: build/bench/compile_bench (Release, MIEN_ARCH=native).
#include <benchmark/benchmark.h>

#include <string>

#include "compiler/driver/compile.h"
#include "compiler/syntax/parse.h"

namespace {

// A scene in the style of samples/tour.mien: two speakers, point emblems, spans, modifiers,
// raw AUs and emoticons, repeated with variations until it reaches `bytes`.
std::string Scene(size_t bytes) {
  static const char* kLines[] = {
      "ANNA: [greeting] Hello Ben, it is good to see you again after all this time!\n",
      "BEN: {happiness 60%: Likewise, Anna.} How was the trip [question_brows]?\n",
      "ANNA: Long, [thinking] but the view from the train was {interest: simply wonderful}.\n",
      "BEN: I never [doubt] take the train, it is always late [AU4 B +0.1s].\n",
      "ANNA: That is not fair :-) it was on time today, [nod] mostly.\n",
      "BEN: {skepticism: Mostly?} Well, [smile left dur=1.5s] I will believe you.\n",
      "ANNA: You should. [L12A] Shall we go, then [raise_brows]?\n",
      "BEN: [agreement] Yes, let us go before it rains [AU1+AU2 C].\n",
      "\n",
  };
  std::string text = "@fps 30\n# a benchmark scene\n";
  size_t i = 0;
  while (text.size() < bytes) text += kLines[i++ % (sizeof kLines / sizeof kLines[0])];
  return text;
}

mien::CompileOptions Options() {
  mien::CompileOptions options;
  options.search.stdlib_dir = MIEN_BENCH_STDLIB_DIR;
  options.find_project = false;
  return options;
}

// Everything a user waits for on `mien compile`: stdlib load, parse, passes, codegen, sampling.
void BM_CompileCold10KB(benchmark::State& state) {
  std::string text = Scene(10 * 1024);
  for (auto _ : state) {
    mien::SourceManager sources;
    mien::Diagnostics diagnostics(sources);
    auto result = mien::CompileText("scene.mien", text, Options(), sources, diagnostics);
    benchmark::DoNotOptimize(result.timeline.duration);
    if (diagnostics.has_errors()) state.SkipWithError("the benchmark scene has errors");
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_CompileCold10KB)->Unit(benchmark::kMillisecond);

void BM_Compile1MB(benchmark::State& state) {
  std::string text = Scene(1 << 20);
  for (auto _ : state) {
    mien::SourceManager sources;
    mien::Diagnostics diagnostics(sources);
    auto result = mien::CompileText("scene.mien", text, Options(), sources, diagnostics);
    benchmark::DoNotOptimize(result.timeline.duration);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_Compile1MB)->Unit(benchmark::kMillisecond)->Iterations(3);

// The bare ANTLR lexer and parser over the same 1 MB.
void BM_AntlrParseOnly1MB(benchmark::State& state) {
  std::string text = Scene(1 << 20);
  for (auto _ : state) benchmark::DoNotOptimize(mien::ParseTreeOnlyForBenchmark(text));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_AntlrParseOnly1MB)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
