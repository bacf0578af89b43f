// Language-server latency (issue 15): after an edit in a 10 KB scene, how long until the
// diagnostics are published. Two measures: the server in process (Feed the didChange, Process
// until the publishDiagnostics frame is out), and `mien lsp` as a child process over pipes, from
// the write of the edit to the read of the diagnostics (the 5 ms quiet period the server waits
// for further edits included). Run: build/bench/lsp_bench (Release, MIEN_ARCH=native).
#include <benchmark/benchmark.h>

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include <nlohmann/json.hpp>

#include "mien/lsp/server.h"

#include "bench_scene.h"

extern char** environ;

namespace {

using nlohmann::json;

using mien::bench::Scene;

std::string Frame(const json& j) {
  std::string body = j.dump();
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

const std::string kUri = "file:///tmp/mien_lsp_bench/scene.mien";

std::string Start() {
  return Frame({{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}, {"params", json::object()}}) +
         Frame({{"jsonrpc", "2.0"}, {"method", "initialized"}, {"params", json::object()}}) +
         Frame({{"jsonrpc", "2.0"},
                {"method", "textDocument/didOpen"},
                {"params", {{"textDocument", {{"uri", kUri}, {"version", 1}, {"text", Scene(10 * 1024)}}}}}});
}

// Types one character at the start of line 3: the edit a writer makes.
std::string Edit(int version) {
  json change = {{"range", {{"start", {{"line", 3}, {"character", 0}}}, {"end", {{"line", 3}, {"character", 0}}}}},
                 {"text", version % 2 ? "x" : "y"}};
  return Frame(
      {{"jsonrpc", "2.0"},
       {"method", "textDocument/didChange"},
       {"params",
        {{"textDocument", {{"uri", kUri}, {"version", version}}}, {"contentChanges", json::array({change})}}}});
}

void BM_LspDiagnosticsAfterEdit10KB_InProcess(benchmark::State& state) {
  mien::lsp::ServerOptions options;
  options.search.stdlib_dir = MIEN_BENCH_STDLIB_DIR;
  options.explain_links = false;
  mien::lsp::Server server(options);
  server.Feed(Start());
  server.Process();
  int version = 2;
  for (auto _ : state) {
    server.Feed(Edit(version++));
    std::string out = server.Process();
    if (out.find("publishDiagnostics") == std::string::npos) state.SkipWithError("no diagnostics published");
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_LspDiagnosticsAfterEdit10KB_InProcess)->Unit(benchmark::kMillisecond);

// Reads frames from `fd` until a publishDiagnostics of `version` (false on a timeout).
bool AwaitDiagnostics(int fd, std::string& buffer, int version) {
  while (true) {
    size_t header_end;
    while ((header_end = buffer.find("\r\n\r\n")) != std::string::npos) {
      size_t length = std::stoul(buffer.substr(16, header_end - 16));
      if (buffer.size() < header_end + 4 + length) break;
      json j = json::parse(buffer.substr(header_end + 4, length));
      buffer.erase(0, header_end + 4 + length);
      if (j.value("method", "") == "textDocument/publishDiagnostics" && j["params"].value("version", -1) == version)
        return true;
    }
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 10000) <= 0) return false;
    char chunk[65536];
    ssize_t n = read(fd, chunk, sizeof chunk);
    if (n <= 0) return false;
    buffer.append(chunk, static_cast<size_t>(n));
  }
}

void BM_LspDiagnosticsAfterEdit10KB_OverPipes(benchmark::State& state) {
  signal(SIGPIPE, SIG_IGN);
  int to_child[2], from_child[2];
  if (pipe(to_child) || pipe(from_child)) return state.SkipWithError("pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
  posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
  posix_spawn_file_actions_addclose(&actions, to_child[1]);
  posix_spawn_file_actions_addclose(&actions, from_child[0]);
  std::string bin = MIEN_BENCH_BINARY, stdlib = MIEN_BENCH_STDLIB_DIR;
  std::string lsp = "lsp", flag = "--stdlib";
  char* argv[] = {bin.data(), lsp.data(), flag.data(), stdlib.data(), nullptr};
  pid_t pid;
  if (posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv, environ)) return state.SkipWithError("spawn");
  close(to_child[0]);
  close(from_child[1]);
  std::string buffer, start = Start();
  (void)!write(to_child[1], start.data(), start.size());
  if (!AwaitDiagnostics(from_child[0], buffer, 1)) state.SkipWithError("no first diagnostics");
  int version = 2;
  for (auto _ : state) {
    std::string edit = Edit(version);
    (void)!write(to_child[1], edit.data(), edit.size());
    if (!AwaitDiagnostics(from_child[0], buffer, version)) {
      state.SkipWithError("no diagnostics for the edit");
      break;
    }
    ++version;
  }
  close(to_child[1]);
  close(from_child[0]);
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
}
BENCHMARK(BM_LspDiagnosticsAfterEdit10KB_OverPipes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
